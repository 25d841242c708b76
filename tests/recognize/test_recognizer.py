"""End-to-end recognition on simulated demonstrations (known truth) and on the
real recordings of tests/data/real (labelled by others)."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from recognize import (
    RecognizeError,
    Settings,
    read_recording,
    recognize,
    recording_from_columns,
)
from recognize.models import MODEL_KEYS
from recognize.readers.tongs import DEFAULT_TONGS
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate

REAL = Path(__file__).resolve().parents[1] / "data" / "real"


def _angle_deg(a, b):
    return np.degrees(np.arccos(min(1.0, abs(float(np.dot(a, b))))))


def _simulated(key, seed, **changes):
    base, interaction = key.split("/")
    scenario = random_scenario(base, interaction, np.random.default_rng(seed))
    demo = simulate(dataclasses.replace(scenario, **changes), seed=seed)
    return demo, recording_from_columns(demo.columns, DEFAULT_TONGS)


@pytest.mark.parametrize("key", MODEL_KEYS)
def test_each_model_is_recognized_with_its_parameters(key):
    demo, recording = _simulated(key, seed=11)
    result = recognize(recording).result.to_dict()
    truth, p = {**demo.truth, **demo.truth["parameters"]}, result["parameters"]
    assert f"{result['base']}/{result['interaction']}" == key
    assert sum(result["probabilities"].values()) == pytest.approx(1.0)
    assert max(result["probabilities"], key=result["probabilities"].get) == truth["interaction"]
    if truth["base"] == "axial":
        assert _angle_deg(truth["axis"], p["axis"]) < 3.0
        assert np.linalg.norm(np.subtract(truth["center"], p["center"])) < 0.02
        assert p["radius"] == pytest.approx(truth["radius"], abs=0.02)
    elif truth["base"] == "prismatic":
        assert _angle_deg(truth["direction"], p["direction"]) < 3.0
    else:
        assert _angle_deg(truth["normal"], p["normal"]) < 3.0
    if truth["interaction"] == "slip":
        assert _angle_deg(truth["slip_axis"], p["slip_axis"]) < 5.0


@pytest.mark.parametrize("key", ["axial/slip", "prismatic/rigid", "planar/free"])
def test_faults_do_not_change_the_answer(key):
    demo, recording = _simulated(key, seed=5, dropout_fraction=0.05, glitches=4)
    result = recognize(recording).result.to_dict()
    assert f"{result['base']}/{result['interaction']}" == key


def test_demonstration_on_the_door_spans_its_swing():
    demo, recording = _simulated("axial/slip", seed=3)
    demonstration = recognize(recording).result.to_dict()["demonstration"]
    angles = np.asarray(demonstration["coordinate"])
    assert demonstration["coordinate_kind"] == "angle_rad"
    swing = np.radians(abs(demo.truth["scenario"]["swing_deg"]))
    assert np.ptp(angles) == pytest.approx(swing, rel=0.05)
    assert angles[-1] > angles[0]  # the axis is signed so the door opens positively


def test_position_only_recording_says_only_the_base():
    demo, _ = _simulated("axial/rigid", seed=2)
    columns = {k: v for k, v in demo.columns.items() if k in ("t", "x", "y", "z")}
    result = recognize(recording_from_columns(columns, DEFAULT_TONGS)).result.to_dict()
    assert result["base"] == "axial" and result["interaction"] is None
    assert "probabilities" not in result
    assert set(result["evidence"]["missing"]) == {"orientation", "force", "moment", "pads"}


def test_net_wrench_recording_has_no_friction_evidence():
    demo, _ = _simulated("prismatic/slip", seed=4, columns="net_wrench")
    result = recognize(recording_from_columns(demo.columns, DEFAULT_TONGS)).result.to_dict()
    assert result["probabilities_friction"] is None
    assert "pads" in result["evidence"]["missing"]
    assert result["base"] == "prismatic"


def test_a_recording_where_nothing_moved_is_an_error():
    t = np.arange(0, 3, 0.01)
    rng = np.random.default_rng(0)
    columns = {"t": t, **{c: 0.5 + rng.normal(0, 2e-4, len(t)) for c in "xyz"}}
    with pytest.raises(RecognizeError, match="nothing moved"):
        recognize(recording_from_columns(columns, DEFAULT_TONGS, path="still.csv"))


def test_settings_change_the_error_levels():
    _, recording = _simulated("planar/rigid", seed=8)
    loose = recognize(recording, Settings().replaced({"position_tolerance_fraction": "0.2"})).result.to_dict()
    tight = recognize(recording).result.to_dict()
    assert loose["evidence"]["thresholds"]["position_m"] > 5 * tight["evidence"]["thresholds"]["position_m"]


@pytest.mark.parametrize("bad, message", [({"nonsense": "1"}, "unknown setting"),
                                          ({"mu_k": "abc"}, "not a number"),
                                          ({"mu_k": "-1"}, ">= 0")])
def test_bad_settings_are_refused(bad, message):
    with pytest.raises(RecognizeError, match=message):
        Settings().replaced(bad)


def test_real_recordings_get_their_base_articulation_right():
    truth = json.loads((REAL / "truth.json").read_text())
    wrong = []
    for stem, label in truth.items():
        result = recognize(read_recording(REAL / f"{stem}.csv")).result.to_dict()
        if result["base"] != label["base"]:
            wrong.append(stem)
        if label["interaction"] is None:
            assert result["interaction"] is None
    assert wrong == []


def _envelope(key, seed, **changes):
    base, interaction = key.split("/")
    scenario = random_scenario(base, interaction, np.random.default_rng(seed), envelope=True)
    demo = simulate(dataclasses.replace(scenario, **changes), seed=seed)
    return recognize(recording_from_columns(demo.columns, DEFAULT_TONGS)).result.to_dict()


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_subtle_slip_on_a_small_door_is_slip(seed):
    """15 deg of handle rotation in the grasp on a 30 deg swing: a rigid grasp
    would need an imaginary, larger door (see _rigid_door_is_the_base_door)."""
    result = _envelope("axial/slip", seed, swing_deg=30.0, slip_deg=15.0)
    assert (result["base"], result["interaction"]) == ("axial", "slip")


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_drifting_rigid_grasp_on_a_small_door_is_rigid(seed):
    result = _envelope("axial/rigid", seed, swing_deg=30.0, rigid_drift_deg=3.0)
    assert (result["base"], result["interaction"]) == ("axial", "rigid")


POSITION = ("x", "y", "z")
QUATERNION = ("qx", "qy", "qz", "qw")


@pytest.fixture(scope="module")
def door_demo():
    """An axial/slip door at 200 Hz, the same door at 100 Hz."""
    scenario = random_scenario("axial", "slip", np.random.default_rng(3))
    return {rate: simulate(dataclasses.replace(scenario, rate_hz=rate), seed=3) for rate in (200.0, 100.0)}


@pytest.mark.parametrize("rate, names, every, value", [
    (200.0, POSITION, 10, np.nan),   # on the evaluation grid (a quarter window = 10 rows)
    (100.0, POSITION, 5, np.nan),    # the same at 100 Hz
    (200.0, QUATERNION, 2, np.nan),  # dense: every other orientation missing
    (200.0, QUATERNION, 3, np.nan),  # no four consecutive rows with orientation
    (200.0, QUATERNION, 5, np.nan),
    (200.0, QUATERNION, 2, 0.0),     # zero quaternions are missing samples too
    (200.0, QUATERNION, 3, 0.0),
    (200.0, QUATERNION, 5, 0.0),
])
def test_regular_and_dense_gaps_are_recognized(door_demo, with_gaps, rate, names, every, value):
    demo = door_demo[rate]
    columns = with_gaps(demo.columns, names, every, value=value)
    result = recognize(recording_from_columns(columns, DEFAULT_TONGS)).result.to_dict()
    assert (result["base"], result["interaction"]) == ("axial", "slip")
    assert _angle_deg(result["parameters"]["axis"], demo.truth["parameters"]["axis"]) < 3.0
    assert result["evidence"]["noise"]["orientation_rad"] > 0  # measured across the gaps


def test_too_few_poses_left_is_refused_in_one_line(door_demo, with_gaps):
    columns = with_gaps(door_demo[200.0].columns, POSITION, 1)
    keep = np.arange(0, len(columns["t"]), 150)[:9]  # nine rows keep their position
    for name in POSITION:
        columns[name][keep] = door_demo[200.0].columns[name][keep]
    with pytest.raises(RecognizeError, match=r"^door: only \d rows with a complete pose .*at least 10") as caught:
        recognize(recording_from_columns(columns, DEFAULT_TONGS, path="door"))
    assert "\n" not in str(caught.value)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(names=st.sampled_from([POSITION, QUATERNION, POSITION + QUATERNION]),
       every=st.integers(1, 12), offset=st.integers(0, 11), zero=st.booleans(),
       rate=st.sampled_from([200.0, 100.0]))
def test_any_gap_pattern_is_recognized_or_refused_in_one_line(door_demo, with_gaps, names, every, offset,
                                                               zero, rate):
    """The mangler: every regular pattern of blanks (or zero quaternions) in any group."""
    value = 0.0 if zero and names == QUATERNION else np.nan
    columns = with_gaps(door_demo[rate].columns, names, every, offset % every, value)
    try:
        result = recognize(recording_from_columns(columns, DEFAULT_TONGS)).result.to_dict()
    except RecognizeError as error:
        assert "\n" not in str(error) and every == 1, str(error)  # only when nothing is left
        return
    assert result["base"] in ("axial", "prismatic", "planar")
    assert result["parameters"] and all(np.isfinite(v).all() for v in map(np.asarray, result["parameters"].values()))


def test_a_wrong_argument_is_the_projects_own_error():
    with pytest.raises(RecognizeError, match="recognize\\(\\) takes a Recording .* got str 'a.csv'"):
        recognize("a.csv")
    with pytest.raises(RecognizeError, match="settings must be a recognize.settings.Settings"):
        recognize(recording_from_columns(_simulated("axial/slip", 1)[0].columns, DEFAULT_TONGS), {"mu_k": 1})
