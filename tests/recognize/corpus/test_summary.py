"""The text ``slipkit recognize`` prints says what the figures mean: the tracker line reads a
slip recording's small turn as slip and a lag's sign as behind or ahead, and a tie with a
more general model is said to be one."""

import copy
from pathlib import Path

import pytest

from recognize.corpus.summary import summary
from recognize.readers.recording import read_recording, recording_from_columns
from recognize.recognizer import recognize
from recognize.simulation.scenario import toaster_door_slip
from recognize.simulation.simulate import simulate

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def slip_result():
    demonstration = simulate(toaster_door_slip(), 0)
    return recognize(recording_from_columns(demonstration.columns, demonstration.geometry)).result.to_dict()


@pytest.fixture(scope="module")
def kitchen_result():
    return recognize(read_recording(str(ROOT / "demos" / "data" / "kitchen-M2U00389.csv"))).result.to_dict()


def _line(result, start: str) -> str:
    return next(line.strip() for line in summary("rec.csv", result).splitlines() if line.strip().startswith(start))


def test_a_slip_recordings_small_turn_is_read_as_slip(slip_result):
    scale = slip_result["evidence"]["tracker"]["scale"]
    assert slip_result["interaction"] == "slip" and scale < 0.5
    line = _line(slip_result, "tracker:")
    assert f"turned {scale:.3f} times the door's angle, less than the door" in line and "(slip)" in line


def test_a_firm_grasps_turn_is_read_as_the_trackers_scale_error(kitchen_result):
    scale = kitchen_result["evidence"]["tracker"]["scale"]
    assert abs(scale - 1) <= 0.15
    assert "as a firmly held handle does, within 0.15 of 1" in _line(kitchen_result, "tracker:")


@pytest.mark.parametrize("lag_s, words", [(-0.035, "35 ms ahead of the positions"),
                                          (0.020, "20 ms behind the positions"),
                                          (0.0004, "in step with the positions")])
def test_the_lags_sign_is_said_in_words(slip_result, lag_s, words):
    result = copy.deepcopy(slip_result)
    result["evidence"]["tracker"]["lag_s"] = lag_s
    line = _line(result, "tracker:")
    assert words in line and "-" not in line.split(";")[1]


def test_a_tie_is_said_to_be_one(kitchen_result):
    tied = copy.deepcopy(kitchen_result)
    tied["confidence"].update(tie=True, ambiguous=True)
    line = _line(tied, "confidence:")
    assert line.startswith("confidence: AMBIGUOUS") and "decided by a tie" in line


def test_a_clear_answer_states_its_probability_and_no_tie(kitchen_result):
    confidence = kitchen_result["confidence"]
    assert kitchen_result["interaction"] == "rigid" and not confidence["ambiguous"] and not confidence["tie"]
    line = _line(kitchen_result, "confidence:")
    assert line.startswith("confidence: clear") and f"P(right) {confidence['probability']:.2f}" in line
    assert "decided by a tie" not in line


def test_a_door_opened_and_closed_again_is_said_to_turn_back(kitchen_result, slip_result):
    import numpy as np

    angles = np.degrees(kitchen_result["demonstration"]["coordinate"])
    line = _line(kitchen_result, "demonstrated:")
    # Opened to about -76 deg and closed again: the range alone (-75.6 to +0.3) would read as one way.
    assert f"by way of {angles.min():+.1f}" in line and f"to {angles[-1]:+.1f} deg" in line
    assert f"({np.abs(np.diff(angles)).sum():.1f} deg travelled)" in line
    toaster = _line(slip_result, "demonstrated:")
    assert "by way of" not in toaster and toaster.startswith("demonstrated: from +0.0 to +80.0 deg")


def test_a_coordinate_that_rounds_to_zero_is_shown_without_a_minus():
    from recognize.corpus.summary import _signed

    assert _signed(-1e-17, ".1f") == "+0.0" and _signed(-0.0, ".3f") == "+0.000"
    assert _signed(-0.06, ".1f") == "-0.1" and _signed(0.04, ".1f") == "+0.0" and _signed(12.0, ".1f") == "+12.0"
