"""Tests of recognize.confidence: runner-ups, margins and the probabilities
they give (closed forms of the logistic curve), which results are ambiguous,
and that recognition flags a door turned too little to tell from a drawer."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from recognize import recognize, recording_from_columns
from recognize.base_tests import BaseDecision
from recognize.confidence import confidence, runner_up_probability
from recognize.readers.tongs import DEFAULT_TONGS
from recognize.settings import Settings
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate

SETTINGS = Settings(ambiguous_probability=0.1, confidence_base_slope=3.0, confidence_interaction_slope=2.0)
CLEAR_BASE = BaseDecision("axial", "prismatic", 1.2, {})


def test_runner_up_probability_is_the_logistic_curve_of_the_margin():
    assert runner_up_probability(0.0, 3.0) == pytest.approx(0.5)
    assert runner_up_probability(1.0, 3.0) == pytest.approx(1 / 1001)
    assert runner_up_probability(0.5, 2.0) == pytest.approx(1 / 11)
    assert runner_up_probability(50.0, 60.0) == pytest.approx(0.0, abs=1e-300)  # no overflow


def test_interaction_margin_is_the_log_odds_against_the_runner_up_and_probabilities_multiply():
    c = confidence(CLEAR_BASE, "slip", {"rigid": 0.2, "slip": 0.7, "free": 0.1}, SETTINGS)
    assert c["interaction_runner_up"] == "rigid"
    assert c["interaction_margin"] == pytest.approx(np.log10(0.7 / 0.2))
    # odds^slope: (0.7 / 0.2)^2 = 12.25 against the runner-up
    assert c["interaction_runner_up_probability"] == pytest.approx(1 / (1 + 3.5**2))
    assert c["base_runner_up_probability"] == pytest.approx(1 / (1 + 10 ** 3.6))
    assert c["probability"] == pytest.approx((1 - 1 / (1 + 10 ** 3.6)) * (1 - 1 / 13.25))
    assert c["ambiguous"] is False and c["tie"] is False


def test_a_runner_up_above_the_stated_probability_is_ambiguous():
    c = confidence(CLEAR_BASE, "slip", {"rigid": 0.35, "slip": 0.55, "free": 0.1}, SETTINGS)
    assert c["interaction_runner_up_probability"] > 0.1 and c["ambiguous"] is True
    relaxed = confidence(CLEAR_BASE, "slip", {"rigid": 0.35, "slip": 0.55, "free": 0.1},
                         dataclasses.replace(SETTINGS, ambiguous_probability=0.3))
    assert relaxed["ambiguous"] is False


def test_a_tie_is_always_ambiguous():
    """Rigid chosen on a tie is the tie-break's answer, whatever the preference for the simpler model."""
    c = confidence(CLEAR_BASE, "rigid", {"rigid": 1 / 3, "slip": 1 / 3, "free": 1 / 3},
                   dataclasses.replace(SETTINGS, ambiguous_probability=0.9))
    assert c["interaction_runner_up"] == "slip" and c["interaction_margin"] == pytest.approx(0.0)
    assert c["tie"] is True and c["ambiguous"] is True


def test_no_orientation_has_no_interaction_probability():
    c = confidence(BaseDecision("axial", "prismatic", 0.1, {}), None, None, SETTINGS)
    assert c["interaction_runner_up"] is None and c["interaction_runner_up_probability"] is None
    assert c["base_runner_up_probability"] == pytest.approx(1 / (1 + 10**0.3))
    assert c["probability"] == pytest.approx(1 - 1 / (1 + 10**0.3)) and c["ambiguous"] is True


def _door(seed, swing_deg):
    scenario = dataclasses.replace(random_scenario("axial", "rigid", np.random.default_rng(seed)),
                                   swing_deg=swing_deg, radius_m=0.5, columns="position_only")
    return recognize(recording_from_columns(simulate(scenario, seed=seed).columns, DEFAULT_TONGS)).result


@pytest.mark.parametrize("seed", [1, 2])
def test_a_door_turned_a_few_degrees_is_ambiguous_and_a_wide_one_is_clear(seed):
    """4 deg of a 0.5 m door is a 0.3 mm sagitta: no position can tell it from a drawer."""
    near = _door(seed, 4.0)
    wide = _door(seed, 80.0)
    assert near["confidence"]["ambiguous"] is True
    assert wide["base"] == "axial" and wide["confidence"]["ambiguous"] is False
    assert wide["confidence"]["probability"] > 0.9 > near["confidence"]["probability"]
