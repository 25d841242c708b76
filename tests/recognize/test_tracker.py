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
from recognize.tracker import corrected, measure, turn_about, turn_probabilities, within_tolerance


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


def test_only_a_scale_near_one_is_a_trackers_error():
    settings = Settings(tracker_scale_tolerance=0.15)
    assert within_tolerance({"scale": 0.9}, settings)
    assert not within_tolerance({"scale": 0.6}, settings)  # the hand turning less: slip's business
    assert not within_tolerance({"scale": None}, settings)


def test_correction_takes_the_scale_error_out():
    """A door turning 80 deg reported 12 % short comes back as the door's own turn."""
    axis = np.array([0.0, 1.0, 0.0])
    theta = np.linspace(0.0, np.radians(80.0), 60)
    start = Rotation.from_rotvec([0.2, -0.1, 0.4]).as_matrix()
    reported = Rotation.from_rotvec(np.outer(0.88 * theta, axis)).as_matrix() @ start
    np.testing.assert_allclose(turn_about(corrected(reported, theta, axis, 0.88), axis), theta, atol=1e-9)


def _measured(scale, residual_deg=0.5, turn_deg=80.0):
    return {"scale": scale, "residual_rad": np.radians(residual_deg), "door_turn_rad": np.radians(turn_deg)}


def test_the_turn_decides_rigid_against_slip_by_likelihood():
    settings = Settings()
    # Uniform densities: rigid 1/0.3 inside its range, slip 1/1.35, free 1/3.
    rigid = turn_probabilities(_measured(0.95), settings)
    assert rigid["rigid"] / rigid["free"] == pytest.approx(10.0, rel=0.01)
    assert rigid["rigid"] / rigid["slip"] > 1e3
    slip = turn_probabilities(_measured(0.3), settings)
    assert slip["slip"] / slip["free"] == pytest.approx(3.0 / 1.35, rel=0.01)
    assert slip["rigid"] < 1e-6
    # At the edge of the tracker's range the two are even.
    edge = turn_probabilities(_measured(0.85), settings)
    assert edge["rigid"] / edge["slip"] == pytest.approx(1.35 / 0.3, rel=0.05)
    # Too small a turn, or a turn that is no scaled copy of the door's, says nothing.
    assert turn_probabilities(_measured(1.0, turn_deg=3.0), settings) is None
    assert turn_probabilities(_measured(1.0, residual_deg=25.0), settings) is None


def _camera_door(seed, lag, scale, interaction="rigid", **changes):
    scenario = random_scenario("axial", interaction, np.random.default_rng(seed))
    scenario = dataclasses.replace(scenario, columns="pose_only", rate_hz=30.0, grasp_point_m=(0.0, 0.0, 0.0),
                                   orientation_lag_s=lag, orientation_scale=scale, rigid_drift_deg=0.0,
                                   swing_deg=70.0, noise=Noise(position_m=0.3e-3, orientation_deg=0.3), **changes)
    demo = simulate(scenario, seed=seed)
    return recording_from_columns(demo.columns, geometry_from_dict(demo.geometry, "camera"))


@pytest.mark.parametrize("seed", [1, 2])
def test_recognizer_reports_the_lag_of_a_camera_tracked_door(seed):
    result = recognize(_camera_door(seed, 0.08, 1.0)).result.to_dict()
    tracker = result["evidence"]["tracker"]
    assert tracker["lag_s"] == pytest.approx(0.08, abs=0.015)
    assert tracker["scale"] == pytest.approx(1.0, abs=0.03)
    assert tracker["orientation_noise_rad"] > 0
    assert (result["base"], result["interaction"]) == ("axial", "rigid")


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_scaled_tracker_on_a_rigid_door_is_rigid_but_slip_stays_slip(seed):
    """Rotation reported 12 % short: the rigid door stays rigid (the tracker's
    error is allowed for); a hand that turns 40 % less than the door is slip."""
    rigid = recognize(_camera_door(seed, 0.0, 0.88)).result.to_dict()
    assert rigid["interaction"] == "rigid"
    # Decided by the turn's likelihood with a clear margin, not by a tie.
    assert rigid["confidence"]["interaction_margin"] > 0.5
    assert rigid["evidence"]["tracker"]["probabilities"]["rigid"] > 0.8
    slipping = recognize(_camera_door(seed, 0.0, 1.0, interaction="slip", slip_deg=28.0)).result.to_dict()
    assert slipping["interaction"] == "slip"
    assert slipping["evidence"]["tracker"]["scale"] < 0.75


def test_the_lag_fit_from_moments_is_least_squares_at_every_lag():
    """Scale, bias and residual from the moments against numpy's polyfit at the
    chosen lag, and that lag's residual the least of all lags', by direct residuals."""
    rng = np.random.default_rng(31)
    t = np.sort(rng.uniform(0, 5, 300))
    theta = np.radians(70) * (1 - np.cos(np.pi * t / 5)) / 2
    axis = np.array([0.0, 0.0, 1.0])
    reported = 0.95 * np.interp(t - 0.05, t, theta) + rng.normal(scale=np.radians(0.5), size=len(t))
    R = Rotation.from_rotvec(np.outer(reported, axis)).as_matrix()
    measured = measure(t, theta, R, axis, Settings())
    phi = turn_about(R, axis)
    step = min(np.median(np.diff(t)), 0.005)
    reach = np.floor(min(Settings().tracker_max_lag_s, 0.25 * (t[-1] - t[0])) / step)
    lags = step * np.arange(-reach, reach + 1)
    common = (t >= t[0] + lags[-1]) & (t <= t[-1] + lags[0])

    def fit(lag):  # (the door's angle since the first row, as measure takes it)
        x = np.interp(t[common] - lag, t, theta - theta[0])
        slope, intercept = np.polyfit(x, phi[common], 1)
        return slope, intercept, np.sqrt(np.mean((phi[common] - slope * x - intercept) ** 2))

    slope, intercept, rms = fit(measured["lag_s"])
    assert measured["scale"] == pytest.approx(slope, rel=1e-9)
    assert measured["bias_rad"] == pytest.approx(intercept, abs=1e-9)
    assert measured["residual_rad"] == pytest.approx(rms, rel=1e-7)
    assert rms <= min(fit(lag)[2] for lag in lags) * (1 + 1e-9)
