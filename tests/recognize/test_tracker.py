"""Tests of recognize.tracker: a known injected lag and scale are measured back,
and a camera tracker's error on a rigid door is not called slip."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from recognize import recognize, recording_from_columns
from recognize.readers.tongs import geometry_from_dict
from recognize.settings import Settings
from recognize.simulation.scenario import Noise, random_scenario
from recognize.simulation.simulate import simulate
from recognize.tracker import measure, scale_allowance, turn_about


def test_turn_about_an_axis_is_the_rotation_angle():
    axis = np.array([0.0, 0.0, 1.0])
    angles = np.linspace(0, 3.0 * np.pi, 50)  # past a full turn: unwrapped
    R = Rotation.from_rotvec(np.outer(angles, axis)).as_matrix() @ Rotation.from_rotvec([0.3, 0.2, 0]).as_matrix()
    np.testing.assert_allclose(turn_about(R, axis), angles, atol=1e-9)


@pytest.mark.parametrize("lag, scale", [(0.07, 1.0), (0.04, 0.92), (0.0, 1.06)])
def test_injected_lag_and_scale_are_measured(lag, scale):
    t = np.linspace(0, 4, 401)
    theta = np.radians(80) * (1 - np.cos(np.pi * t / 4)) / 2
    axis = np.array([0.0, 1.0, 0.0])
    reported = scale * np.interp(t - lag, t, theta) + 0.01
    R = Rotation.from_rotvec(np.outer(reported, axis)).as_matrix()
    measured = measure(t, theta, R, axis, Settings())
    assert measured["lag_s"] == pytest.approx(lag, abs=0.006)
    assert measured["scale"] == pytest.approx(scale, abs=0.01)
    assert measured["residual_rad"] < np.radians(0.2)
    # Before the fit the scale error shows as departure: |s - 1| of the turn, about its median.
    assert measured["departure_p95_rad"] > 0.4 * abs(scale - 1) * np.radians(80)


def test_allowance_only_for_a_scale_near_one():
    settings = Settings(tracker_scale_tolerance=0.15)
    assert scale_allowance({"scale": 0.9}, 1.0, settings) == pytest.approx(0.1)
    assert scale_allowance({"scale": 0.6}, 1.0, settings) == 0.0  # the hand turning less: slip's business
    assert scale_allowance({"scale": None}, 1.0, settings) == 0.0


def _camera_door(seed, lag, scale, interaction="rigid", **changes):
    scenario = random_scenario("axial", interaction, np.random.default_rng(seed))
    scenario = dataclasses.replace(scenario, columns="pose_only", rate_hz=30.0, grasp_point_m=(0.0, 0.0, 0.0),
                                   orientation_lag_s=lag, orientation_scale=scale, rigid_drift_deg=0.0,
                                   swing_deg=70.0, noise=Noise(position_m=0.3e-3, orientation_deg=0.3), **changes)
    demo = simulate(scenario, seed=seed)
    return recording_from_columns(demo.columns, geometry_from_dict(demo.geometry, "camera"))


@pytest.mark.parametrize("seed", [1, 2])
def test_recognizer_reports_the_lag_of_a_camera_tracked_door(seed):
    result = recognize(_camera_door(seed, 0.08, 1.0)).result
    tracker = result["evidence"]["tracker"]
    assert tracker["lag_s"] == pytest.approx(0.08, abs=0.015)
    assert tracker["scale"] == pytest.approx(1.0, abs=0.03)
    assert tracker["orientation_noise_rad"] > 0
    assert (result["base"], result["interaction"]) == ("axial", "rigid")


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_scaled_tracker_on_a_rigid_door_is_rigid_but_slip_stays_slip(seed):
    """Rotation reported 12 % short: the rigid door stays rigid (the tracker's
    error is allowed for); a hand that turns 40 % less than the door is slip."""
    assert recognize(_camera_door(seed, 0.0, 0.88)).result["interaction"] == "rigid"
    slipping = recognize(_camera_door(seed, 0.0, 1.0, interaction="slip", slip_deg=28.0)).result
    assert slipping["interaction"] == "slip"
    assert slipping["evidence"]["tracker"]["scale"] < 0.75
