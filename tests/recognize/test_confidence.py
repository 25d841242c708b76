"""Tests of recognize.confidence: runner-ups and margins from known decisions and
probabilities, and which results are ambiguous."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from recognize import recognize, recording_from_columns
from recognize.base_tests import BaseDecision
from recognize.confidence import confidence
from recognize.readers.tongs import DEFAULT_TONGS
from recognize.settings import Settings
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate

SETTINGS = Settings(ambiguous_margin=0.3)
CLEAR_BASE = BaseDecision("axial", "prismatic", 1.2, {})


def test_interaction_margin_is_the_log_odds_against_the_runner_up():
    c = confidence(CLEAR_BASE, "slip", {"rigid": 0.2, "slip": 0.7, "free": 0.1}, SETTINGS)
    assert c["interaction_runner_up"] == "rigid"
    assert c["interaction_margin"] == pytest.approx(np.log10(0.7 / 0.2))
    assert c["base_runner_up"] == "prismatic" and c["base_margin"] == 1.2
    assert c["ambiguous"] is False


def test_close_odds_against_a_simpler_model_are_ambiguous():
    c = confidence(CLEAR_BASE, "slip", {"rigid": 0.4, "slip": 0.5, "free": 0.1}, SETTINGS)
    assert c["interaction_margin"] == pytest.approx(np.log10(0.5 / 0.4)) and c["ambiguous"] is True


def test_a_tie_with_a_more_general_model_is_not_ambiguous():
    """Slip explains whatever rigid explains: rigid chosen on a tie is the
    preference for the simpler model, with runner-up slip at margin 0."""
    c = confidence(CLEAR_BASE, "rigid", {"rigid": 1 / 3, "slip": 1 / 3, "free": 1 / 3}, SETTINGS)
    assert c["interaction_runner_up"] == "slip" and c["interaction_margin"] == pytest.approx(0.0)
    assert c["ambiguous"] is False


def test_a_small_base_margin_is_ambiguous_and_no_orientation_has_no_interaction_margin():
    c = confidence(BaseDecision("axial", "prismatic", 0.1, {}), None, None, SETTINGS)
    assert c == {"ambiguous": True, "base_runner_up": "prismatic", "interaction_runner_up": None,
                 "base_margin": 0.1, "interaction_margin": None}


def _door(seed, swing_deg):
    scenario = dataclasses.replace(random_scenario("axial", "rigid", np.random.default_rng(seed)),
                                   swing_deg=swing_deg, columns="position_only")
    return recognize(recording_from_columns(simulate(scenario, seed=seed).columns, DEFAULT_TONGS)).result


@pytest.mark.parametrize("seed", [1, 2])
def test_a_door_turned_near_the_minimum_angle_is_ambiguous_and_a_wide_one_is_not(seed):
    near = _door(seed, 13.0)  # the arc test needs 12 deg of turn
    wide = _door(seed, 80.0)
    assert near["confidence"]["ambiguous"] is True
    assert near["confidence"]["base_margin"] < 0.3
    assert wide["base"] == "axial" and wide["confidence"]["ambiguous"] is False
    assert wide["confidence"]["base_margin"] > near["confidence"]["base_margin"]
