"""Tests of recognize.simulation.phases through the simulator: approach and release
along the tongs' own axis, slow wobble, and a tracker's orientation lag and scale,
each checked against geometry computed here."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from recognize.readers.pads import grip_and_friction_forces
from recognize.readers.tongs import DEFAULT_TONGS
from recognize.simulation.scenario import Noise, random_scenario
from recognize.simulation.simulate import simulate

QUIET = Noise(position_m=0.0, orientation_deg=0.0, force_N=0.0, moment_Nm=0.0)
GRASP_IN_TONG = np.array([0.2, 0.0, 0.0])


def _scenario(base, interaction, seed, **changes):
    scenario = random_scenario(base, interaction, np.random.default_rng(seed))
    return dataclasses.replace(scenario, noise=QUIET, quaternion_flip_fraction=0.0,
                               quaternion_nonunit_fraction=0.0, **changes)


def _rotations(columns):
    q = np.column_stack([columns[k] for k in ("qx", "qy", "qz", "qw")])
    return Rotation.from_quat(q / np.linalg.norm(q, axis=1, keepdims=True))


def _grasp(columns):
    return np.column_stack([columns[k] for k in "xyz"]) + _rotations(columns).apply(GRASP_IN_TONG)


@pytest.mark.parametrize("base,interaction", [("axial", "rigid"), ("prismatic", "slip"), ("planar", "free")])
def test_approach_and_release_run_along_the_tongs_axis_without_contact(base, interaction):
    demo = simulate(_scenario(base, interaction, 4, approach_m=0.06, approach_s=0.8,
                              release_m=0.04, release_s=0.6), seed=4)
    t, engaged = demo.columns["t"], demo.truth["engaged"]
    assert engaged["t_start"] == pytest.approx(0.8, abs=1e-9)
    before, after = t < engaged["t_start"], t > engaged["t_end"]
    assert before.sum() == round(0.8 * 200) and after.sum() == round(0.6 * 200)
    grasp, R = _grasp(demo.columns), _rotations(demo.columns).as_matrix()
    first, last = np.flatnonzero(~before)[0], np.flatnonzero(~after)[-1]
    # The approach starts 6 cm behind the first grasp, back along the tongs' x axis.
    approach = grasp[before] - grasp[first]
    axis = R[first][:, 0]
    np.testing.assert_allclose(approach, np.outer(approach @ axis, axis), atol=1e-9)
    assert approach[0] @ axis == pytest.approx(-0.06, abs=1e-9)
    release = grasp[after] - grasp[last]
    axis = R[last][:, 0]
    np.testing.assert_allclose(release, np.outer(release @ axis, axis), atol=1e-9)
    assert release[-1] @ axis == pytest.approx(-0.04, abs=1e-9)
    # No squeeze before or after (the pads touch nothing), a squeeze while engaged.
    left = np.column_stack([demo.columns[f"left_{k}"] for k in ("fx", "fy", "fz", "mx", "my", "mz")])
    right = np.column_stack([demo.columns[f"right_{k}"] for k in ("fx", "fy", "fz", "mx", "my", "mz")])
    grip, _ = grip_and_friction_forces(left, right, DEFAULT_TONGS)
    assert np.abs(grip[before | after]).max() < 1e-9
    assert np.median(grip[~before & ~after]) > 2.0


def _distance_off_line(points, direction, origin):
    offset = points - origin
    return np.linalg.norm(offset - np.outer(offset @ direction, direction), axis=1)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_wobble_is_slow_and_of_the_asked_size(seed):
    demo = simulate(_scenario("prismatic", "rigid", seed, wobble_m=2e-3, duration_s=10.0), seed=seed)
    p = demo.truth["parameters"]
    distance = _distance_off_line(_grasp(demo.columns), np.array(p["direction"]), np.array(p["origin"]))
    assert 1e-3 < np.sqrt(np.mean(distance**2)) < 3.5e-3
    # Slow: at 200 Hz one sample to the next barely changes it (white noise would not correlate).
    off = distance - distance.mean()
    assert np.corrcoef(off[1:], off[:-1])[0, 1] > 0.99


def test_without_wobble_the_grasp_stays_on_the_line():
    demo = simulate(_scenario("prismatic", "rigid", 1), seed=1)
    p = demo.truth["parameters"]
    distance = _distance_off_line(_grasp(demo.columns), np.array(p["direction"]), np.array(p["origin"]))
    assert distance.max() < 1e-9


def test_tracker_lag_delays_the_reported_orientation():
    lag = 0.07
    demo = simulate(_scenario("axial", "rigid", 5, orientation_lag_s=lag), seed=5)
    t, true = demo.columns["t"], Rotation.from_matrix(demo.signals["world_R_tong"])
    reported = _rotations(demo.columns)
    shift = round(lag * 200)
    error = (reported[shift:] * true[:-shift].inv()).magnitude()
    assert error.max() < 1e-6
    assert (reported[shift:] * true[shift:].inv()).magnitude().max() > np.radians(0.5)
    # The position of the tongs stays true: the grasp point of true pose and columns agree
    # only when the true orientation is used.
    tong = np.column_stack([demo.columns[k] for k in "xyz"])
    np.testing.assert_allclose(tong + true.apply(GRASP_IN_TONG), demo.signals["grasp_position"], atol=1e-9)
    assert len(t) == len(demo.signals["grasp_position"])


def test_tracker_scale_scales_the_reported_turn():
    demo = simulate(_scenario("axial", "rigid", 6, orientation_scale=1.08, swing_deg=80.0), seed=6)
    true = Rotation.from_matrix(demo.signals["world_R_tong"])
    reported = _rotations(demo.columns)
    true_turn = (true * true[0].inv()).magnitude()
    reported_turn = (reported * reported[0].inv()).magnitude()
    moving = true_turn > np.radians(5)
    np.testing.assert_allclose(reported_turn[moving] / true_turn[moving], 1.08, rtol=1e-6)


def test_realistic_scenarios_have_every_phenomenon_in_range():
    rng = np.random.default_rng(3)
    for _ in range(20):
        s = random_scenario("axial", "slip", rng, realistic=True)
        assert 0.03 <= s.approach_m <= 0.08 and 0.03 <= s.release_m <= 0.08
        assert 1e-3 <= s.wobble_m <= 3e-3
        assert s.orientation_lag_s == 0.0 and s.orientation_scale == 1.0
