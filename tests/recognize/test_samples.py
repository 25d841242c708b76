"""Tests of recognize.samples: which rows each kind of evidence can use, the
orientation advanced by a tracker's lag, and the preparation before the four
steps (noise, smoothing, the engaged part), against values computed here."""

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from recognize.exceptions import RecognizeError
from recognize.readers.recording import recording_from_columns
from recognize.readers.tongs import DEFAULT_TONGS
from recognize.samples import Samples, prepare
from recognize.settings import Settings
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate


def _turning_samples(n=40, rate_rad_s=0.5, dt=0.01):
    t = np.arange(n) * dt
    rotation = Rotation.from_rotvec(np.outer(rate_rad_s * t, [0.0, 0.0, 1.0]))
    position = np.column_stack([t, np.zeros(n), np.zeros(n)])
    return t, position, rotation


def test_each_kind_of_evidence_uses_only_rows_it_has_whole():
    t, position, rotation = _turning_samples(8)
    world_R_tong = rotation.as_matrix()
    force, moment = np.ones((8, 3)), np.ones((8, 3))
    position[1] = np.nan
    world_R_tong[2, 0, 0] = np.nan
    force[3, 2] = np.nan
    moment[4, 1] = np.nan
    samples = Samples.build(t, position, world_R_tong, force, moment, rotation.as_quat())
    np.testing.assert_array_equal(samples.has_position, [1, 0, 1, 1, 1, 1, 1, 1])
    np.testing.assert_array_equal(samples.has_pose, [1, 0, 0, 1, 1, 1, 1, 1])
    np.testing.assert_array_equal(samples.has_force, [1, 0, 1, 0, 1, 1, 1, 1])
    np.testing.assert_array_equal(samples.has_wrench, [1, 0, 0, 0, 0, 1, 1, 1])
    without = Samples.build(t, position, None, None, None, None)
    assert not without.has_pose.any() and not without.has_force.any() and not without.has_wrench.any()
    picked = samples.subset(np.arange(8) >= 3)
    np.testing.assert_array_equal(picked.t, t[3:])
    np.testing.assert_array_equal(picked.has_wrench, [0, 0, 1, 1, 1])


def test_another_orientation_marks_the_rows_a_fresh_build_marks():
    t, position, rotation = _turning_samples(8)
    force, moment = np.ones((8, 3)), np.ones((8, 3))
    position[1], force[3, 2], moment[4, 1] = np.nan, np.nan, np.nan
    samples = Samples.build(t, position, rotation.as_matrix(), force, moment, rotation.as_quat())
    same_rows = rotation.as_matrix() @ rotation[0].inv().as_matrix()  # finite wherever the old one was
    fewer_rows = rotation.as_matrix()
    fewer_rows[5, 1, 1], fewer_rows[6, 0, 2] = np.nan, np.inf
    for world_R_tong in (same_rows, fewer_rows):
        changed = samples.with_orientation(world_R_tong, rotation.as_quat())
        rebuilt = Samples.build(t, position, world_R_tong, force, moment, rotation.as_quat())
        for mask in ("has_position", "has_pose", "has_force", "has_wrench"):
            np.testing.assert_array_equal(getattr(changed, mask), getattr(rebuilt, mask))
        assert changed.world_R_tong is world_R_tong
    np.testing.assert_array_equal(changed.has_wrench, [1, 0, 1, 0, 0, 0, 0, 1])


def test_a_lagging_orientation_is_advanced_to_the_positions_clock():
    t, position, rotation = _turning_samples()
    lag = 0.03  # three rows
    samples = Samples.build(t, position, rotation.as_matrix(), None, None, rotation.as_quat())
    advanced = samples.orientation_advanced(lag)
    inside = t + lag <= t[-1]
    expected = Rotation.from_rotvec(np.outer(0.5 * (t[inside] + lag), [0.0, 0.0, 1.0])).as_matrix()
    np.testing.assert_allclose(advanced.world_R_tong[inside], expected, atol=1e-9)
    held = advanced.world_R_tong[~inside]  # past the last row: held at the last orientation
    assert 3 <= len(held) <= 4
    np.testing.assert_allclose(held, np.broadcast_to(rotation[-1].as_matrix(), held.shape), atol=1e-9)
    np.testing.assert_array_equal(advanced.position, position)


def _realistic_recording(seed=4):
    scenario = random_scenario("axial", "rigid", np.random.default_rng(seed), realistic=True)
    demo = simulate(scenario, seed=seed)
    return demo, demo.to_recording()


def test_prepare_keeps_the_engaged_part_and_smooths_the_noise_away():
    demo, recording = _realistic_recording()
    prepared = prepare(recording, Settings())
    truth = demo.truth["engaged"]
    assert prepared.part.method == "grip"
    assert prepared.part.t_start == pytest.approx(truth["t_start"], abs=0.1)
    assert prepared.part.t_end == pytest.approx(truth["t_end"], abs=0.1)
    t = prepared.samples.t
    assert prepared.part.t_start <= t.min() and t.max() <= prepared.part.t_end
    assert len(prepared.raw.t) == len(recording.t)
    assert prepared.noise.position_m < prepared.raw_noise.position_m  # smoothing averages noise down
    # The grasp point's noise per axis: the tracked point's, and the orientation's
    # times the 0.2 m lever on the two axes across it (2/3 of the three, on average).
    noise = demo.truth["scenario"]["noise"]
    lever_m = np.linalg.norm(demo.geometry["grasp_point"])
    expected = np.hypot(noise["position_m"], np.sqrt(2.0 / 3.0) * lever_m * np.radians(noise["orientation_deg"]))
    assert prepared.raw_noise.position_m == pytest.approx(expected, rel=0.2)
    r = demo.signals["grasp_position"][demo.truth["engaged"]["t_start"] <= demo.signals["t"]]
    assert prepared.extent == pytest.approx(np.linalg.norm(np.ptp(r, axis=0)), rel=0.35)


def test_prepare_takes_a_given_interval_and_refuses_too_few_positions():
    _, recording = _realistic_recording()
    prepared = prepare(recording, Settings(), engaged=(1.0, 3.0))
    assert (prepared.part.t_start, prepared.part.t_end, prepared.part.method) == (1.0, 3.0, "given")
    assert prepared.samples.t.min() >= 1.0 and prepared.samples.t.max() <= 3.0
    position = np.full_like(recording.position, np.nan)
    position[:9] = recording.position[:9]
    sparse = dataclasses.replace(recording, position=position)
    with pytest.raises(RecognizeError, match="fewer than 10 samples with a grasp-point position"):
        prepare(sparse, Settings())


def test_a_recording_that_does_not_move_is_refused():
    n = 200
    columns = {"t": np.arange(n) / 100.0, "x": np.full(n, 0.5), "y": np.zeros(n), "z": np.full(n, 0.9)}
    columns["x"] = columns["x"] + np.random.default_rng(0).normal(0.0, 1e-4, n)
    still = recording_from_columns(columns, DEFAULT_TONGS, path="still.csv")
    with pytest.raises(RecognizeError, match="still.csv: nothing moved"):
        prepare(still, Settings())
