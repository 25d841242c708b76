"""Tests of recognize.settings: every setting has a default and a stated reason,
``--set KEY=VALUE`` text is parsed and checked, and a changed setting changes
what recognition computes as the closed forms here say it must."""

import ast
import dataclasses
import inspect
import math

import numpy as np
import pytest
from scipy.stats import norm

from recognize import recognize
from recognize.exceptions import RecognizeError
from recognize.noise import ErrorLevels, NoiseLevels
from recognize.selection import friction_probabilities
from recognize.settings import Settings
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate
from slipkit.cli.recognize import parse_settings
from slipkit.core.vocabulary import MU_K_MEAN

FIELDS = {f.name: f for f in dataclasses.fields(Settings)}


def _field_lines_and_comments():
    """({field: its line}, {line: comment text}) of the Settings class source."""
    source, _ = inspect.getsourcelines(Settings)
    tree = ast.parse("".join(source))
    body = tree.body[0].body
    lines = {node.target.id: node.lineno for node in body if isinstance(node, ast.AnnAssign)}
    comments = {number: text.strip()[1:].strip() for number, text in enumerate(source, start=1)
                if text.strip().startswith("#")}
    return lines, comments


def test_every_setting_has_a_default_of_its_own_type():
    assert len(FIELDS) >= 40
    defaults = Settings()
    for name, f in FIELDS.items():
        assert f.default is not dataclasses.MISSING, name
        value = getattr(defaults, name)
        assert type(value) is (int if f.type in (int, "int") else float), name
        assert math.isfinite(value) and value >= 0, name


def test_every_setting_sits_under_a_comment_that_gives_its_reason():
    lines, comments = _field_lines_and_comments()
    for name, line in lines.items():
        above = line - 1
        while above in lines.values():  # fields of one group share the comment above them
            above -= 1
        assert above in comments, f"{name}: no comment above its group"
        block = []
        while above in comments:
            block.insert(0, comments[above])
            above -= 1
        assert len(" ".join(block).split()) >= 4, f"{name}: the comment {block} gives no reason"


def test_the_defaults_that_other_parts_of_slipkit_rely_on():
    defaults = Settings()
    assert defaults.mu_k == MU_K_MEAN  # the contract's mean kinetic friction
    assert defaults.mu_k_sigma == pytest.approx(MU_K_MEAN / 6.0)  # the paper's spread
    assert defaults.prior_slip == defaults.prior_free == 1.0 > defaults.prior_rigid
    assert defaults.to_dict() == {name: getattr(defaults, name) for name in FIELDS}


def test_set_text_is_parsed_by_the_field_type():
    changed = parse_settings(["position_sigmas=4", " irls_iterations = 12 ", "mu_k=0.4"])
    assert changed.position_sigmas == 4.0 and type(changed.position_sigmas) is float
    assert changed.irls_iterations == 12 and type(changed.irls_iterations) is int
    assert changed.mu_k == 0.4 and changed.mu_k_sigma == pytest.approx(0.4 / 6.0)
    unchanged = {name for name in FIELDS if getattr(changed, name) == getattr(Settings(), name)}
    assert unchanged == set(FIELDS) - {"position_sigmas", "irls_iterations", "mu_k"}
    assert parse_settings(["mu_k=0.4", "mu_k=0.3"]).mu_k == 0.3  # the last one wins
    assert parse_settings([]) == Settings()


@pytest.mark.parametrize("assignments, message", [
    (["position_sigma=4"], "unknown setting 'position_sigma' (known: position_sigmas, "),
    (["irls_iterations=1.5"], "setting 'irls_iterations': not a whole number: '1.5'"),
    (["mu_k=abc"], "setting 'mu_k': not a number: 'abc'"),
    (["mu_k"], "--set 'mu_k': expected KEY=VALUE"),
    (["mu_k=0"], "setting 'mu_k': must be a finite number in (0, 10], got 0.0"),
    (["glitch_sigmas=-1"], "setting 'glitch_sigmas': must be a finite number in (0, 1000], got -1.0"),
    (["force_ratio=inf"], "setting 'force_ratio': must be a finite number in [0, 10], got inf"),
    # Issue 19 (10): a ZeroDivisionError, or a door called prismatic.
    (["arc_test_alpha=1"], "setting 'arc_test_alpha': must be a finite number in (0, 0.5], got 1.0"),
    (["arc_test_alpha=0"], "setting 'arc_test_alpha': must be a finite number in (0, 0.5], got 0.0"),
    (["arc_test_alpha=2"], "setting 'arc_test_alpha': must be a finite number in (0, 0.5], got 2.0"),
    (["outlier_fraction=2"], "setting 'outlier_fraction': must be a finite number in [0, 1), got 2.0"),
    (["irls_iterations=0"], "setting 'irls_iterations': must be a finite number in [1, 1000], got 0"),
    (["engaged_stroke_min_m=0.5"], "the shortest stroke 0.5 m is longer than the longest 0.1 m"),
    (["prior_rigid=0", "prior_slip=0", "prior_free=0"], "at least one must be positive"),
    (["moment_sigmas=0", "moment_tolerance_Nm=0"], "all zero make the moment error level zero"),
])
def test_a_bad_set_is_refused_in_one_line_naming_the_setting(assignments, message):
    """Every refusal names the setting and its range."""
    with pytest.raises(RecognizeError) as caught:
        parse_settings(assignments)
    assert message in str(caught.value) and "\n" not in str(caught.value)


def test_error_levels_follow_their_settings_in_closed_form():
    noise = NoiseLevels(position_m=1e-3, orientation_rad=0.01, force_N=0.2, moment_Nm=0.004)
    extent, turn = 0.5, 1.2
    for changes in ({}, {"position_sigmas": "1", "position_floor_m": "0.03"}, {"position_tolerance_fraction": "0.1"},
                    {"orientation_tolerance_deg": "10", "orientation_sigmas": "0"}, {"moment_tolerance_Nm": "0.2"},
                    {"force_sigmas": "7", "force_ratio": "0.3"}):
        s = Settings().replaced(changes)
        levels = ErrorLevels.from_noise(noise, extent, turn, s)
        position_tolerance = max(s.position_floor_m, s.position_tolerance_fraction * extent)
        assert levels.position_m == pytest.approx(math.hypot(s.position_sigmas * 1e-3, position_tolerance))
        turn_tolerance = max(math.radians(s.orientation_tolerance_deg), s.orientation_tolerance_fraction * turn)
        assert levels.orientation_rad == pytest.approx(math.hypot(s.orientation_sigmas * 0.01, turn_tolerance))
        assert levels.moment_Nm == pytest.approx(math.hypot(s.moment_sigmas * 0.004, s.moment_tolerance_Nm))
        assert levels.force_N == pytest.approx(s.force_sigmas * 0.2) and levels.force_ratio == s.force_ratio
    wide = ErrorLevels.from_noise(noise, extent, turn, Settings().replaced({"position_floor_m": "0.03"}))
    assert wide.position_m > ErrorLevels.from_noise(noise, extent, turn, Settings()).position_m


def test_priors_and_mu_k_weigh_the_friction_evidence_as_the_paper_says():
    mu_k = np.random.default_rng(0).normal(0.5, 0.05, 200)
    for changes in ({}, {"prior_rigid": "2"}, {"mu_k": "0.5"}, {"prior_free": "0", "prior_slip": "3"}):
        s = Settings().replaced(changes)
        sigma = s.mu_k / 6.0
        score = {"slip": norm.pdf(mu_k, s.mu_k, sigma).sum() * s.prior_slip,
                 "free": norm.pdf(mu_k, 0.0, sigma).sum() * s.prior_free,
                 "rigid": len(mu_k) * s.prior_rigid}
        total = sum(score.values())
        p = friction_probabilities(mu_k, s)
        for m in score:
            assert p[m] == pytest.approx(score[m] / total, rel=1e-9)
    nearer = friction_probabilities(mu_k, Settings().replaced({"mu_k": "0.5"}))
    assert nearer["slip"] > friction_probabilities(mu_k, Settings())["slip"]


def test_a_change_reaches_the_result():
    scenario = random_scenario("prismatic", "rigid", np.random.default_rng(3))
    recording = simulate(scenario, seed=3).to_recording()
    default = recognize(recording).result
    floor = 0.05  # far above this recording's noise and 2 % of its travel
    changed = recognize(recording, Settings().replaced({"position_floor_m": str(floor)})).result
    assert changed.settings["position_floor_m"] == floor and default.settings == Settings().to_dict()
    assert default.evidence["thresholds"]["position_m"] < floor
    assert changed.evidence["thresholds"]["position_m"] >= floor
    assert changed.evidence["thresholds"]["position_m"] < math.hypot(floor, 3.5 * 5e-3)
    assert (changed.evidence["thresholds"]["orientation_rad"]
            == pytest.approx(default.evidence["thresholds"]["orientation_rad"]))


def test_every_setting_has_a_range_holding_its_default():
    """Issue 19 (10): a range for each setting, stated in RANGES, that its default is in."""
    from recognize.settings import RANGES

    assert set(FIELDS) <= set(RANGES), sorted(set(FIELDS) - set(RANGES))
    for name in FIELDS:
        assert RANGES[name].holds(getattr(Settings(), name)), name


def test_to_dict_is_every_field_in_order():
    for settings in (Settings(), Settings().replaced({"irls_iterations": "3", "force_ratio": "0.2"})):
        assert list(settings.to_dict().items()) == list(dataclasses.asdict(settings).items())
        settings.to_dict()["force_ratio"] = -1.0  # a fresh dictionary each time
        assert settings.to_dict()["force_ratio"] >= 0.0
