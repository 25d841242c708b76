"""Tests of recognize.runner_up: the runner-up's result takes its fit's
parameters, and a runner-up base replays the same demonstrated points
projected onto its own constraint (checked against the chosen constraint's
points, an independent computation from the result's numbers)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from recognize import recognize, recording_from_columns
from recognize.exceptions import RecognizeError
from recognize.readers.tongs import DEFAULT_TONGS
from recognize.runner_up import runner_up_result
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate


def _result(base, interaction, seed=4, **changes):
    scenario = dataclasses.replace(random_scenario(base, interaction, np.random.default_rng(seed)), **changes)
    return recognize(recording_from_columns(simulate(scenario, seed=seed).columns, DEFAULT_TONGS)).result.to_dict()


def test_a_runner_up_base_replays_the_demonstration_on_its_own_constraint():
    result = _result("axial", "rigid", swing_deg=12.0, radius_m=0.6, columns="position_only")
    result["confidence"] = {**result["confidence"], "base_runner_up": "prismatic", "base_runner_up_probability": 0.4,
                            "interaction_runner_up": None, "interaction_runner_up_probability": None}
    runner = runner_up_result(result)
    assert (runner["base"], runner["runner_up_of"]) == ("prismatic", f"axial/{result['interaction']}")
    line = runner["parameters"]
    assert line == {k: v for k, v in result["fits"]["prismatic/free"]["parameters"].items()}
    # Points replayed on the line against the demonstrated points on the arc.
    arc = result["parameters"]
    angle = np.asarray(result["demonstration"]["coordinate"])
    e1 = np.cross(arc["axis"], arc["zero_direction"])
    on_arc = np.asarray(arc["center"]) + arc["radius"] * (np.outer(np.cos(angle), arc["zero_direction"])
                                                          + np.outer(np.sin(angle), e1))
    on_line = np.asarray(line["origin"]) + np.outer(runner["demonstration"]["coordinate"], line["direction"])
    assert runner["demonstration"]["coordinate_kind"] == "travel_m"
    assert np.max(np.linalg.norm(on_arc - on_line, axis=1)) < 0.01  # a 12 deg arc of 0.6 m: 3.3 mm sagitta


def test_a_runner_up_interaction_keeps_the_base_and_the_demonstration():
    result = _result("axial", "slip", columns="pose_only")
    result["confidence"] = {**result["confidence"], "interaction_runner_up": "rigid",
                            "interaction_runner_up_probability": 0.3, "base_runner_up_probability": 0.01}
    runner = runner_up_result(result)
    assert (runner["base"], runner["interaction"]) == ("axial", "rigid")
    assert runner["demonstration"] == result["demonstration"]
    assert "slip_axis" not in runner["parameters"]
    assert runner["parameters"]["door_quaternion_tong"] == result["fits"]["axial/rigid"]["parameters"][
        "door_quaternion_tong"]


def test_a_result_without_fits_has_no_runner_up():
    with pytest.raises(RecognizeError, match="no fit of the runner-up"):
        runner_up_result({"base": "axial", "interaction": "rigid", "parameters": {},
                          "confidence": {"base_runner_up": "prismatic", "base_runner_up_probability": 0.3}})
