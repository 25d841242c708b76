"""Tests of recognize.turning: the tongs' turn and the lag alignment it shares."""

import numpy as np
from scipy.spatial.transform import Rotation

from recognize import turning
from recognize.samples import Samples


def _samples(n=200, rate_hz=100.0):
    t = np.arange(n) / rate_hz
    quaternion = Rotation.from_rotvec(np.outer(np.radians(40.0) * t / t[-1], [0.0, 0.0, 1.0])).as_quat()
    position = np.column_stack([np.cos(t), np.sin(t), np.zeros(n)])
    return Samples.build(t, position, Rotation.from_quat(quaternion).as_matrix(), None, None, quaternion)


def test_aligned_is_the_orientation_advanced_by_the_lag_and_given_again_for_the_same_samples():
    samples = _samples()
    first = turning.aligned(samples, {"lag_s": 0.05})
    np.testing.assert_allclose(first.world_R_tong, samples.orientation_advanced(0.05).world_R_tong, atol=0)
    assert turning.aligned(samples, {"lag_s": 0.05}) is first
    other_lag = turning.aligned(samples, {"lag_s": -0.03})
    np.testing.assert_allclose(other_lag.world_R_tong, samples.orientation_advanced(-0.03).world_R_tong, atol=0)
    equal_samples = _samples()  # another object: not taken for the kept one
    assert turning.aligned(equal_samples, {"lag_s": 0.05}) is not first


def test_a_lag_below_a_quarter_of_the_row_spacing_changes_nothing():
    samples = _samples()
    assert turning.aligned(samples, {"lag_s": 0.002}) is samples
    assert turning.aligned(samples, {"lag_s": 0.0}) is samples


def test_turn_is_twice_the_98th_percentile_from_the_mean():
    samples = _samples()
    # A uniform 40 deg sweep about one axis: the mean is at 20 deg, the 98th percentile ~19.6 deg from it.
    assert abs(np.degrees(turning.turn(samples)) - 2 * 0.98 * 20.0) < 0.3


def _door_poses(rng, *, wobble_m, drift_deg=0.0, scale=1.0, pads=True, noise_deg=0.0, n=600):
    """Poses of tongs held rigidly on a door (hinge z through (0.6, 0.4, 0.9), radius 0.4 m,
    45 deg swing): positions with a slow wobble of ``wobble_m`` (two sinusoids per axis),
    orientations turned with the door, scaled by ``scale`` (a camera's error) and drifting in
    the hand about the tong axis (1, 1, 1) by up to ``drift_deg`` (linearly in time), with white
    noise of ``noise_deg`` per axis; (samples, true centre, true radius)."""
    t = np.linspace(0.0, 5.0, n)
    theta = np.radians(45.0) * 0.5 * (1.0 - np.cos(np.pi * t / 5.0))
    centre, radius = np.array([0.6, 0.4, 0.9]), 0.4
    position = centre + radius * np.column_stack([np.cos(theta), np.sin(theta), np.zeros(n)])
    position += wobble_m * np.sin(2 * np.pi * np.outer(t, [0.15, 0.23, 0.31]) + rng.uniform(0, 6, 3))
    start = Rotation.from_euler("y", 90, degrees=True)
    drift = Rotation.from_rotvec(np.outer(np.radians(drift_deg) * t / t[-1], [1.0, 1.0, 1.0]) / np.sqrt(3.0))
    noise = Rotation.from_rotvec(np.radians(noise_deg) * rng.normal(size=(n, 3)))
    world_R_tong = (noise * Rotation.from_rotvec(np.outer(scale * theta, [0, 0, 1])) * start * drift).as_matrix()
    force = np.zeros((n, 3)) if pads else None
    samples = Samples.build(t, position, world_R_tong, force, force, Rotation.from_matrix(world_R_tong).as_quat())
    return samples, centre, radius


def _hinges(samples):
    from recognize import fitting

    r, weights = samples.position, np.ones(len(samples.t))
    pivot, _, _ = fitting.fit_rigid_axial(r, samples.world_R_tong, weights, 1e-3, 0.01, 10)
    arc, _, _ = fitting.fit_arc(r, weights, 1e-4, 10)
    return turning.rigid_hinge(pivot, arc, samples, weights), fitting.arc_about(r, weights, pivot.arc.axis)


def test_the_rigid_hinge_from_the_tongs_pose_pins_a_wobbling_short_arc_better_than_its_positions():
    # 45 deg of a 0.4 m door with 3 mm of slow wobble: the sagitta (31 mm) bends under the wobble,
    # the chords between poses whose angles the tongs measure do not.
    rng = np.random.default_rng(5)
    samples, centre, radius = _door_poses(rng, wobble_m=3e-3)
    hinge, from_positions = _hinges(samples)
    assert np.linalg.norm(hinge.center - centre) < 0.5 * np.linalg.norm(from_positions.center - centre)
    assert abs(hinge.radius - radius) < 0.5 * abs(from_positions.radius - radius)


def test_the_rigid_hinge_leaves_a_camera_s_or_a_noisy_rotation_to_the_positions():
    # A camera's marker turning 8 % too far (no pads: a tracker's scale), and tongs whose rotation
    # leaves one axis by 0.5 deg RMS (noise and a 3 deg creep): the pivot's radius would follow the
    # angle's error, so the hinge is the circle of the positions.
    rng = np.random.default_rng(6)
    for kind in ({"scale": 1.08, "pads": False}, {"noise_deg": 0.5, "drift_deg": 3.0}):
        samples, _, _ = _door_poses(rng, wobble_m=3e-3, **kind)
        hinge, from_positions = _hinges(samples)
        np.testing.assert_allclose(hinge.center, from_positions.center, atol=1e-12)
        assert hinge.radius == from_positions.radius


def test_off_axis_rms_is_the_rms_angle_of_a_known_tilt():
    # Tongs whose rotation axis leans off the door's by exactly 0.3 deg at every sample.
    from recognize.models import Arc, RigidAxial

    n = 100
    lean = Rotation.from_rotvec(np.radians(0.3) * np.column_stack([np.cos(np.arange(n)), np.sin(np.arange(n)),
                                                                    np.zeros(n)]))
    world_R_tong = (Rotation.from_rotvec(np.outer(np.linspace(0, 1, n), [0, 0, 1])) * lean).as_matrix()
    samples = Samples.build(np.arange(n) * 0.01, np.zeros((n, 3)), world_R_tong, None, None,
                            Rotation.from_matrix(world_R_tong).as_quat())
    arc = Arc(center=np.zeros(3), axis=np.array([0.0, 0.0, 1.0]), radius=0.3, zero_direction=np.array([1.0, 0, 0]))
    door = RigidAxial(arc, np.eye(3), 1e-3, 0.01)
    assert abs(np.degrees(turning.off_axis_rms(samples, door)) - 0.3) < 1e-9


def test_the_slip_hinge_is_about_the_axis_the_handle_slips_about_where_the_tongs_turn():
    # A door turning 60 deg while the handle slips 30 deg in the grasp: the tongs turn 30 deg about
    # the hinge; the path wobbles by 3 mm. The slip axis gives the hinge's direction, not the arc's
    # tilted plane; where the hand stays still (slip = the door's turn) the axis says nothing.
    from recognize import fitting
    from recognize.models import SlipAxis

    rng = np.random.default_rng(7)
    n, hinge = 600, np.array([0.0, 0.0, 1.0])
    t = np.linspace(0.0, 5.0, n)
    theta = np.radians(60.0) * 0.5 * (1.0 - np.cos(np.pi * t / 5.0))
    position = np.array([0.6, 0.4, 0.9]) + 0.4 * np.column_stack([np.cos(theta), np.sin(theta), np.zeros(n)])
    position += 3e-3 * np.sin(2 * np.pi * np.outer(t, [0.15, 0.23, 0.31]) + rng.uniform(0, 6, 3))
    weights = np.ones(n)
    arc, _, _ = fitting.fit_arc(position, weights, 1e-4, 10)
    for hand_turn, about_slip_axis in ((0.5, True), (0.0, False)):
        world_R_tong = Rotation.from_rotvec(np.outer(hand_turn * theta, hinge)).as_matrix()
        samples = Samples.build(t, position, world_R_tong, None, None, Rotation.from_matrix(world_R_tong).as_quat())
        got = turning.slip_hinge(SlipAxis(tong_axis=hinge, world_axis=-hinge), arc, samples, weights)
        if about_slip_axis:
            assert abs(got.axis @ hinge) > 1.0 - 1e-12 and got.axis @ arc.axis > 0
            assert np.arccos(abs(arc.axis @ hinge)) > 1e-3  # the arc's own plane is tilted by the wobble
            np.testing.assert_allclose(got.center[:2], fitting.arc_about(position, weights, got.axis).center[:2])
        else:
            assert got is arc
