"""Tests of recognize.readers.pads: eq. kinetic1 and the net wrench at the grasp point."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from recognize.readers.pads import (
    grip_and_friction_forces,
    net_wrench_at_grasp,
    opposite_component,
    pads_wrench_map,
)
from recognize.readers.tongs import DEFAULT_TONGS, PadGeometry, TongGeometry

HALF_GAP = 0.025  # m, pads at +-0.025 in tong y (DEFAULT_TONGS)


def tong_R_sensor(pad: PadGeometry) -> Rotation:
    return Rotation.from_quat(pad.quaternion)


def pad_wrenches(tong_force, tong_moment, squeeze, friction, geometry=DEFAULT_TONGS):
    """Pad wrenches (sensor frames) for a given external load and internal forces.

    The external force and moment (tong frame, at the grasp point) are shared equally;
    the left pad (+y) pushes the object towards -y with ``squeeze`` and drags it along
    +x with ``friction``; the right pad does the opposite.
    """
    n = len(squeeze)
    zeros = np.zeros(n)
    internal = np.stack([friction, -squeeze, zeros], axis=1)
    wrenches = []
    for pad, sign in ((geometry.left, 1.0), (geometry.right, -1.0)):
        force = tong_force / 2 + sign * internal
        to_sensor = tong_R_sensor(pad).inv()
        wrenches.append(np.hstack([to_sensor.apply(force), to_sensor.apply(tong_moment / 2)]))
    return wrenches


def test_pure_squeeze_and_friction_couple():
    rng = np.random.default_rng(0)
    n = 40
    squeeze = rng.uniform(1, 20, n)
    friction = rng.uniform(0, 10, n)
    world_R_tong = Rotation.random(n, random_state=1)
    # External load with no component along the grip (y) and friction (x) axes.
    tong_force = np.stack([np.zeros(n), np.zeros(n), rng.normal(0, 5, n)], axis=1)
    tong_moment = rng.normal(0, 0.5, (n, 3))
    left, right = pad_wrenches(tong_force, tong_moment, squeeze, friction)

    grip_force, friction_force = grip_and_friction_forces(left, right, DEFAULT_TONGS)
    np.testing.assert_allclose(grip_force, squeeze, rtol=1e-12)
    np.testing.assert_allclose(friction_force, friction, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(friction_force / grip_force, friction / squeeze, rtol=1e-12)

    force, moment = net_wrench_at_grasp(world_R_tong.as_matrix(), left, right, DEFAULT_TONGS)
    np.testing.assert_allclose(force, world_R_tong.apply(tong_force), atol=1e-12)
    # Opposite friction forces 2 * HALF_GAP apart: a couple of 2 r f about -z (tong frame).
    couple = np.stack([np.zeros(n), np.zeros(n), -2 * HALF_GAP * friction], axis=1)
    np.testing.assert_allclose(moment, world_R_tong.apply(tong_moment + couple), atol=1e-12)


def test_external_load_along_an_axis_reduces_the_estimate():
    # Eq. kinetic1 gives min(|a|, |b|) for opposite signs: N - |e|/2 while |e| < 2N.
    squeeze = np.array([10.0, 10.0, 10.0, 10.0])
    friction = np.array([3.0, 3.0, 3.0, 3.0])
    along_grip = np.array([4.0, -4.0, 25.0, 0.0])
    along_friction = np.array([-2.0, 2.0, 0.0, 8.0])
    tong_force = np.stack([along_friction, along_grip, np.zeros(4)], axis=1)
    left, right = pad_wrenches(tong_force, np.zeros((4, 3)), squeeze, friction)
    grip_force, friction_force = grip_and_friction_forces(left, right, DEFAULT_TONGS)
    np.testing.assert_allclose(grip_force, [8.0, 8.0, 0.0, 10.0], atol=1e-12)
    np.testing.assert_allclose(friction_force, [2.0, 2.0, 3.0, 0.0], atol=1e-12)


def test_opposite_component_is_min_magnitude_of_opposite_projections():
    rng = np.random.default_rng(2)
    left_force = rng.normal(size=(200, 3))
    right_force = rng.normal(size=(200, 3))
    left_axis = np.array([0.0, 0.6, 0.8])
    right_axis = np.array([1.0, 0.0, 0.0])
    a = left_force @ left_axis
    b = right_force @ right_axis
    expected = np.where(a * b < 0, np.minimum(np.abs(a), np.abs(b)), 0.0)
    np.testing.assert_allclose(opposite_component(left_force, right_force, left_axis, right_axis), expected, atol=1e-15)


def rotated_sensor_geometry(seed: int) -> TongGeometry:
    """Sensors in arbitrary orientations, axes chosen so they point along tong +y and +x."""
    rotations = Rotation.random(2, random_state=seed)
    pads = []
    for rotation, y in zip(rotations, (HALF_GAP, -HALF_GAP)):
        pads.append(
            PadGeometry(
                position=[0.2, y, 0.0],
                quaternion=rotation.as_quat(),
                grip_axis=rotation.inv().apply([0, 1, 0]),
                friction_axis=rotation.inv().apply([1, 0, 0]),
            )
        )
    return TongGeometry(grasp_point=[0.2, 0.0, 0.0], left=pads[0], right=pads[1])


def test_estimates_do_not_depend_on_how_sensors_are_mounted():
    rng = np.random.default_rng(4)
    n = 30
    squeeze = rng.uniform(1, 20, n)
    friction = rng.uniform(0, 10, n)
    tong_force = rng.normal(0, 3, (n, 3))
    tong_moment = rng.normal(0, 0.3, (n, 3))
    world_R_tong = Rotation.random(n, random_state=5).as_matrix()
    reference = pad_wrenches(tong_force, tong_moment, squeeze, friction, DEFAULT_TONGS)
    expected_forces = grip_and_friction_forces(*reference, DEFAULT_TONGS)
    expected_wrench = net_wrench_at_grasp(world_R_tong, *reference, DEFAULT_TONGS)
    for seed in range(3):
        geometry = rotated_sensor_geometry(seed)
        wrenches = pad_wrenches(tong_force, tong_moment, squeeze, friction, geometry)
        for got, want in zip(grip_and_friction_forces(*wrenches, geometry), expected_forces):
            np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-12)
        for got, want in zip(net_wrench_at_grasp(world_R_tong, *wrenches, geometry), expected_wrench):
            np.testing.assert_allclose(got, want, atol=1e-12)


def test_net_wrench_transports_like_a_wrench():
    """Moment about the world origin two ways: from the pads, and from the grasp-point wrench."""
    rng = np.random.default_rng(6)
    n = 25
    geometry = TongGeometry(
        grasp_point=[0.18, 0.01, -0.02],
        left=rotated_sensor_geometry(7).left,
        right=rotated_sensor_geometry(8).right,
    )
    left = rng.normal(size=(n, 6))
    right = rng.normal(size=(n, 6))
    world_rotation = Rotation.random(n, random_state=9)
    world_p_tong = rng.normal(size=(n, 3))
    force, moment = net_wrench_at_grasp(world_rotation.as_matrix(), left, right, geometry)

    total_force = np.zeros((n, 3))
    moment_about_origin = np.zeros((n, 3))
    for pad, wrench in ((geometry.left, left), (geometry.right, right)):
        world_rotation_sensor = world_rotation * tong_R_sensor(pad)
        pad_force = world_rotation_sensor.apply(wrench[:, :3])
        sensor_origin = world_p_tong + world_rotation.apply(pad.position)
        total_force += pad_force
        moment_about_origin += world_rotation_sensor.apply(wrench[:, 3:]) + np.cross(sensor_origin, pad_force)
    grasp = world_p_tong + world_rotation.apply(geometry.grasp_point)
    np.testing.assert_allclose(force, total_force, atol=1e-12)
    np.testing.assert_allclose(moment + np.cross(grasp, force), moment_about_origin, atol=1e-12)


def test_the_kept_wrench_map_is_each_geometrys_own():
    """Geometries in turn (a batch with two tongs): each net wrench as with that geometry alone."""
    rng = np.random.default_rng(16)
    left, right = rng.normal(size=(10, 6)), rng.normal(size=(10, 6))
    world_R_tong = Rotation.random(10, random_state=17).as_matrix()
    other = TongGeometry(grasp_point=[0.18, 0.01, -0.02], left=rotated_sensor_geometry(7).left,
                         right=rotated_sensor_geometry(8).right)
    first = net_wrench_at_grasp(world_R_tong, left, right, DEFAULT_TONGS)
    second = net_wrench_at_grasp(world_R_tong, left, right, other)
    assert not np.allclose(first[1], second[1])
    for geometry, expected in ((DEFAULT_TONGS, first), (other, second), (DEFAULT_TONGS, first)):
        np.testing.assert_array_equal(np.hstack(net_wrench_at_grasp(world_R_tong, left, right, geometry)),
                                      np.hstack(expected))
    with pytest.raises(ValueError):
        pads_wrench_map(DEFAULT_TONGS)[0, 0] = 1.0


def test_missing_samples_stay_local():
    rng = np.random.default_rng(10)
    left = rng.normal(size=(5, 6))
    right = rng.normal(size=(5, 6))
    left[2, 1] = np.nan
    world_R_tong = Rotation.random(5, random_state=11).as_matrix()
    world_R_tong[4] = np.nan
    grip_force, friction_force = grip_and_friction_forces(left, right, DEFAULT_TONGS)
    force, moment = net_wrench_at_grasp(world_R_tong, left, right, DEFAULT_TONGS)
    for values in (grip_force, friction_force):
        assert np.isnan(values[2]) and np.isfinite(np.delete(values, 2)).all()
    assert np.isnan(force[[2, 4]]).all() and np.isfinite(force[[0, 1, 3]]).all()
    assert np.isnan(moment[[2, 4]]).all() and np.isfinite(moment[[0, 1, 3]]).all()


@pytest.mark.parametrize("squeeze", [0.0, 5.0])
def test_estimates_are_never_negative(squeeze):
    rng = np.random.default_rng(12)
    left = rng.normal(size=(100, 6)) * 10
    right = rng.normal(size=(100, 6)) * 10
    left[:, 1] -= squeeze
    for values in grip_and_friction_forces(left, right, DEFAULT_TONGS):
        assert (values >= 0).all()
