"""Tests of recognize.confidence: runner-ups, margins and the probabilities
they give (closed forms of the logistic curve), which results are ambiguous,
and that recognition flags a door turned too little to tell from a drawer."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from recognize import confidence as confidence_module
from recognize import recognize, recording_from_columns
from recognize.base_tests import BaseDecision
from recognize.confidence import base_runner_up_risk, confidence, runner_up_probability
from recognize.readers.tongs import DEFAULT_TONGS
from recognize.settings import Settings
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate

SETTINGS = Settings(ambiguous_probability=0.1)
TURN = confidence_module.INTERACTION_CURVES["turn"]


def _decision(base, arc_score, deciding, plane_score):
    statistics = {"line_vs_arc": {"score": arc_score, "deciding": deciding},
                  "path_vs_plane": {"score": plane_score}}
    margin = abs(plane_score) if base == "planar" else min(abs(arc_score), abs(plane_score))
    return BaseDecision(base, "prismatic", margin, statistics)


CLEAR_BASE = _decision("axial", 1.2, "significance", -1.5)


def test_runner_up_probability_is_the_logistic_curve_of_the_margin():
    assert runner_up_probability(0.0, (0.0, 3.0)) == pytest.approx(0.5)
    assert runner_up_probability(1.0, (0.0, 3.0)) == pytest.approx(1 / 1001)
    assert runner_up_probability(0.5, (-1.0, 4.0)) == pytest.approx(1 / 11)
    assert runner_up_probability(50.0, (0.0, 30.0)) == pytest.approx(0.0, abs=1e-300)  # no overflow


def test_a_line_or_an_arc_is_wrong_when_either_base_test_is():
    arc_curve = confidence_module.ARC_CURVES["hinge"]
    decision = _decision("prismatic", -0.4, "hinge", -0.2)
    risk, runner_up = base_runner_up_risk(decision)
    arc_risk, plane_risk = runner_up_probability(0.4, arc_curve), runner_up_probability(0.2,
                                                                                          confidence_module.PLANE_CURVE)
    assert risk == pytest.approx(1 - (1 - arc_risk) * (1 - plane_risk))
    assert runner_up == ("axial" if arc_risk >= plane_risk else "planar")
    planar = _decision("planar", -0.4, "hinge", 0.2)
    assert base_runner_up_risk(planar)[0] == pytest.approx(plane_risk)  # only the plane test decides a plane


def test_interaction_margin_is_the_log_odds_against_the_runner_up_and_probabilities_multiply():
    c = confidence(CLEAR_BASE, "slip", {"rigid": 0.2, "slip": 0.7, "free": 0.1}, SETTINGS, "turn")
    assert c["interaction_runner_up"] == "rigid"
    assert c["interaction_margin"] == pytest.approx(np.log10(0.7 / 0.2))
    assert c["interaction_runner_up_probability"] == pytest.approx(runner_up_probability(np.log10(3.5), TURN))
    base_risk = base_runner_up_risk(CLEAR_BASE)[0]
    assert c["base_runner_up_probability"] == pytest.approx(base_risk)
    assert c["probability"] == pytest.approx((1 - base_risk) * (1 - c["interaction_runner_up_probability"]))
    assert c["tie"] is False and c["interaction_evidence"] == "turn"


def test_a_runner_up_above_the_stated_probability_is_ambiguous():
    probabilities = {"rigid": 0.35, "slip": 0.55, "free": 0.1}
    c = confidence(CLEAR_BASE, "slip", probabilities, SETTINGS, "turn")
    assert c["interaction_runner_up_probability"] > 0.1 and c["ambiguous"] is True
    relaxed = confidence(CLEAR_BASE, "slip", probabilities, dataclasses.replace(SETTINGS, ambiguous_probability=0.9),
                         "turn")
    assert relaxed["ambiguous"] is False


def test_a_tie_is_always_ambiguous():
    """Rigid chosen on a tie is the tie-break's answer, whatever the preference for the simpler model."""
    c = confidence(CLEAR_BASE, "rigid", {"rigid": 1 / 3, "slip": 1 / 3, "free": 1 / 3},
                   dataclasses.replace(SETTINGS, ambiguous_probability=0.99))
    assert c["interaction_runner_up"] == "slip" and c["interaction_margin"] == pytest.approx(0.0)
    assert c["tie"] is True and c["ambiguous"] is True


def test_no_orientation_has_no_interaction_probability():
    c = confidence(_decision("axial", 0.1, "shape", -1.0), None, None, SETTINGS)
    assert c["interaction_runner_up"] is None and c["interaction_runner_up_probability"] is None
    assert c["probability"] == pytest.approx(1 - c["base_runner_up_probability"])
    assert c["ambiguous"] is True  # an arc whose sagitta is a factor 1.3 beyond the wobble


def _door(seed, swing_deg, wobble_m):
    scenario = dataclasses.replace(random_scenario("axial", "rigid", np.random.default_rng(seed)),
                                   swing_deg=swing_deg, radius_m=0.5, wobble_m=wobble_m, columns="position_only")
    return recognize(recording_from_columns(simulate(scenario, seed=seed).columns, DEFAULT_TONGS)).result.to_dict()


@pytest.mark.parametrize("seed", [1, 2])
def test_a_door_turned_a_few_degrees_under_wobble_is_ambiguous_and_a_wide_one_is_clear(seed):
    """4 deg of a 0.5 m door is a 0.3 mm sagitta: under 2 mm of slow wobble no
    position tells it from a drawer, whichever answer comes out."""
    near = _door(seed, 4.0, 2e-3)
    wide = _door(seed, 80.0, 2e-3)
    assert near["confidence"]["ambiguous"] is True
    assert wide["base"] == "axial" and wide["confidence"]["ambiguous"] is False
    assert wide["confidence"]["probability"] > 0.9 > near["confidence"]["probability"]
