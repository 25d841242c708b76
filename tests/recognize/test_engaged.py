"""Tests of recognize.engaged: the engaged part found from grip and from motion,
against the simulator's truth (approach and release along the tongs' axis), and
given by hand."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from recognize import RecognizeError, recognize, recording_from_columns
from recognize.engaged import Engaged, given, longest_run
from recognize.readers.tongs import DEFAULT_TONGS
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate


def _realistic(key, seed, **changes):
    base, interaction = key.split("/")
    scenario = random_scenario(base, interaction, np.random.default_rng(seed), realistic=True)
    demo = simulate(dataclasses.replace(scenario, **changes), seed=seed)
    return demo, recording_from_columns(demo.columns, DEFAULT_TONGS)


def _error_s(found, truth):
    return max(abs(found["t_start"] - truth["t_start"]), abs(found["t_end"] - truth["t_end"]))


@pytest.mark.parametrize("key", ["axial/slip", "prismatic/rigid", "planar/free"])
def test_grip_finds_the_engaged_part_to_a_sample(key):
    demo, recording = _realistic(key, seed=3)
    result = recognize(recording).result.to_dict()
    assert result["engaged"]["method"] == "grip"
    assert _error_s(result["engaged"], demo.truth["engaged"]) <= 0.02  # a few samples at 200 Hz


def test_motion_finds_the_engaged_part_of_position_only_logs():
    """10 Hz end-effector positions, approach and release of 3-8 cm: the
    engaged part is within 0.3 s at both ends in most recordings, and the
    demonstration handed to the planner covers only it."""
    errors = []
    for k, key in enumerate(["axial/rigid", "prismatic/rigid", "planar/rigid"] * 4):
        demo, recording = _realistic(key, seed=20 + k, columns="position_only", rate_hz=10.0)
        result = recognize(recording).result.to_dict()
        assert result["engaged"]["method"] in ("motion", "whole")
        errors.append(_error_s(result["engaged"], demo.truth["engaged"]))
        t = np.asarray(result["demonstration"]["t"])
        assert t.min() >= result["engaged"]["t_start"] and t.max() <= result["engaged"]["t_end"]
    assert np.median(errors) <= 0.25
    # Without the engaged part the approach would be in the demonstration: the error
    # of taking the whole recording is the approach's and release's duration.
    assert np.median(errors) < 0.5 * np.median([0.5, 1.2])


def test_a_recording_without_approach_is_engaged_whole():
    demo, recording = _realistic("axial/rigid", seed=5, columns="position_only", approach_m=0.0,
                                 release_m=0.0, wobble_m=0.0)
    result = recognize(recording).result.to_dict()
    assert _error_s(result["engaged"], demo.truth["engaged"]) <= 0.35


def test_given_interval_is_used_and_checked():
    demo, recording = _realistic("axial/slip", seed=4)
    truth = demo.truth["engaged"]
    result = recognize(recording, engaged=(truth["t_start"] + 0.5, truth["t_end"] - 0.5)).result.to_dict()
    assert result["engaged"] == {"t_start": truth["t_start"] + 0.5, "t_end": truth["t_end"] - 0.5,
                                 "method": "given"}
    t = np.asarray(result["demonstration"]["t"])
    assert t.min() >= truth["t_start"] + 0.5 and t.max() <= truth["t_end"] - 0.5
    with pytest.raises(RecognizeError, match="START must be less than END"):
        recognize(recording, engaged=(3.0, 2.0))
    with pytest.raises(RecognizeError, match="fewer than 10 samples"):
        recognize(recording, engaged=(100.0, 101.0))


def test_longest_run_bridges_short_gaps_only():
    t = np.arange(20) * 0.1
    inside = np.ones(20, dtype=bool)
    inside[[3, 10, 11, 12, 13]] = False
    # The single-sample gap at 0.3 s is bridged (0.2 s < 0.25 s), the 0.5 s gap is not.
    assert longest_run(t, inside, 0.25) == (0, 9)
    assert longest_run(t, inside, 0.6) == (0, 19)
    assert longest_run(t, np.zeros(20, dtype=bool), 0.25) is None
    assert longest_run(t, (t > 0.15) & (t < 0.75), 0.25) == (2, 7)  # one run, not from the first sample


def test_engaged_rows_and_dictionary():
    part = given(np.linspace(0, 5, 101), 1.0, 2.0, "x.csv")
    assert part == Engaged(1.0, 2.0, "given")
    assert part.rows(np.array([0.5, 1.0, 1.5, 2.0, 2.5])).tolist() == [False, True, True, True, False]
    assert part.to_dict() == {"t_start": 1.0, "t_end": 2.0, "method": "given"}


def test_a_grip_too_brief_to_recognize_falls_back_to_the_whole_recording():
    """Pads that squeeze only for a moment while the hand rests (the rest of the
    grip lost to the sensor, say) leave nothing moving to recognize: the whole
    recording is used rather than failing with "nothing moved"."""
    demo, _ = _realistic("axial/rigid", seed=6, approach_m=0.0, release_m=0.0)
    columns = dict(demo.columns)
    t = columns["t"]
    for name in [c for c in columns if c.startswith(("left_", "right_"))]:
        columns[name] = np.where(t < 0.12, columns[name], 0.0)  # pads read only in the first 0.12 s
    result = recognize(recording_from_columns(columns, DEFAULT_TONGS)).result.to_dict()
    assert result["engaged"]["method"] == "whole"
    assert result["base"] == "axial"
