"""Tests of slipkit.core.rotations against scipy.spatial.transform.Rotation and numpy."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from slipkit.core.rotations import (
    align_rotations,
    angle_between,
    chordal_mean,
    cross,
    matrices_from_quaternions,
    nearest_rotation,
    orthonormal_basis,
    orthonormal_frame,
    rotate_rows,
    rotations_about_axis,
    skew,
    turned_about_axis,
    unit,
    unwrapped,
)


def test_cross_matches_numpy_with_broadcasting():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(7, 3)), rng.normal(size=(7, 3))
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), atol=1e-15)
    np.testing.assert_allclose(cross(a, b[0]), np.cross(a, b[0]), atol=1e-15)
    c, d = rng.normal(size=(4, 5, 3)), rng.normal(size=(5, 3))
    np.testing.assert_allclose(cross(c, d), np.cross(c, d), atol=1e-15)


def test_skew_is_the_cross_product_matrix():
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=3), rng.normal(size=3)
    np.testing.assert_allclose(skew(a) @ b, np.cross(a, b), atol=1e-15)
    np.testing.assert_allclose(skew(a), -skew(a).T)


def test_matrices_from_quaternions_scalar_last():
    q = np.array([[0.0, 0.0, np.sin(0.25), np.cos(0.25)]])  # 0.5 rad about z
    np.testing.assert_allclose(matrices_from_quaternions(q)[0], Rotation.from_rotvec([0, 0, 0.5]).as_matrix(),
                               atol=1e-15)


@pytest.mark.parametrize("magnitude", [1e-9, 1e-5, 0.01, 1.0, 3.0, np.pi - 1e-6])
def test_angle_between_matches_scipy(magnitude):
    rng = np.random.default_rng(2)
    A = Rotation.random(20, random_state=3)
    axes = np.stack([unit(v) for v in rng.normal(size=(20, 3))])
    B = Rotation.from_rotvec(magnitude * axes) * A
    got = angle_between(A.as_matrix(), B.as_matrix())
    np.testing.assert_allclose(got, np.full(20, magnitude), rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(got, (A.inv() * B).magnitude(), rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(angle_between(B.as_matrix(), A.as_matrix()), got, rtol=1e-12)


def test_rotations_about_axis_match_scipy():
    axis = unit(np.array([0.3, -0.4, 0.85]))
    angles = np.linspace(-4, 4, 17)
    np.testing.assert_allclose(rotations_about_axis(axis, angles),
                               Rotation.from_rotvec(np.outer(angles, axis)).as_matrix(), atol=1e-14)


@pytest.mark.parametrize("axis", [[0, 0, 1], [1, 0, 0], [0, -1, 0], [0.6, 0.0, 0.8], [1, 1, 1]])
def test_orthonormal_basis_is_right_handed(axis):
    axis = unit(np.array(axis, float))
    e1, e2 = orthonormal_basis(axis)
    frame = np.stack([e1, e2, axis], axis=1)
    np.testing.assert_allclose(frame.T @ frame, np.eye(3), atol=1e-15)
    assert np.linalg.det(frame) == pytest.approx(1.0)
    np.testing.assert_allclose(np.cross(e1, e2), axis, atol=1e-15)


def test_align_rotations_smallest_turn():
    rng = np.random.default_rng(4)
    to = unit(rng.normal(size=3))
    source = np.stack([unit(v) for v in rng.normal(size=(30, 3))])
    R = align_rotations(source, to)
    np.testing.assert_allclose(R @ source[:, :, None], np.tile(to, (30, 1))[:, :, None], atol=1e-12)
    for s, r in zip(source, R):
        reference = Rotation.align_vectors([to], [s])[0]  # scipy's smallest rotation
        np.testing.assert_allclose(r, reference.as_matrix(), atol=1e-9)
        assert Rotation.from_matrix(r).magnitude() == pytest.approx(np.arccos(np.clip(s @ to, -1, 1)), abs=1e-9)


def test_align_rotations_parallel_and_antiparallel():
    to = unit(np.array([0.2, -0.5, 0.7]))
    R = align_rotations(np.stack([to, -to]), to)
    np.testing.assert_allclose(R[0], np.eye(3), atol=1e-15)
    np.testing.assert_allclose(R[1] @ -to, to, atol=1e-12)
    np.testing.assert_allclose(R[1].T @ R[1], np.eye(3), atol=1e-12)
    assert np.linalg.det(R[1]) == pytest.approx(1.0)
    rotvec = Rotation.from_matrix(R[1]).as_rotvec()
    assert np.linalg.norm(rotvec) == pytest.approx(np.pi)
    assert abs(rotvec @ to) < 1e-9  # a half turn about an axis ⊥ the target


def test_chordal_mean_matches_scipy_mean():
    rng = np.random.default_rng(5)
    centre = Rotation.random(random_state=6)
    samples = Rotation.from_rotvec(rng.normal(scale=0.4, size=(50, 3))) * centre
    weights = rng.uniform(0, 2, 50)
    got = chordal_mean(samples.as_matrix(), weights)
    np.testing.assert_allclose(got, samples.mean(weights=weights).as_matrix(), atol=1e-10)
    # It is the rotation closest in Frobenius norm to the weighted sum: no nearby rotation is closer.
    total = np.einsum("n,nij->ij", weights, samples.as_matrix())
    best = np.linalg.norm(got - total)
    for delta in Rotation.from_rotvec(rng.normal(scale=1e-3, size=(20, 3))):
        assert np.linalg.norm(delta.as_matrix() @ got - total) >= best
    np.testing.assert_allclose(got.T @ got, np.eye(3), atol=1e-12)
    assert np.linalg.det(got) == pytest.approx(1.0)


def test_chordal_mean_of_a_spread_whose_sum_is_a_reflection():
    """Widely spread samples whose weighted sum has a negative determinant: the mean is still a rotation."""
    samples = Rotation.from_rotvec([[np.pi, 0, 0], [0, np.pi, 0], [0, 0, 0]])
    weights = np.array([1.0, 1.0, 0.3])
    total = np.einsum("n,nij->ij", weights, samples.as_matrix())
    assert np.linalg.det(total) < 0
    got = chordal_mean(samples.as_matrix(), weights)
    assert np.linalg.det(got) == pytest.approx(1.0)
    reference = samples.mean(weights=weights).as_matrix()
    # The closest rotation to the sum (scipy's chordal mean); compare by Frobenius distance to the sum.
    assert np.linalg.norm(got - total) == pytest.approx(np.linalg.norm(reference - total), rel=1e-9)


def test_cross_of_rows_with_one_vector_and_of_two_vectors_match_numpy():
    rng = np.random.default_rng(8)
    rows, a, b = rng.normal(size=(20, 3)), rng.normal(size=3), rng.normal(size=3)
    np.testing.assert_allclose(cross(rows, b), np.cross(rows, b), atol=1e-15)
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), atol=1e-15)


def test_align_rotations_by_algebra_and_by_angle_agree_on_every_turn():
    """Turns from 0 to 180 deg (the algebraic form below 170 deg, axis and angle above)
    against scipy's align_vectors: a rotation that takes each row onto the target."""
    rng = np.random.default_rng(9)
    to = unit(rng.normal(size=3))
    angles = np.radians(np.r_[0.0, 1e-6, np.linspace(1, 179.9, 60), 169.9, 170.1, 180.0])
    side = unit(np.cross(to, rng.normal(size=3)))
    source = np.cos(angles)[:, None] * to + np.sin(angles)[:, None] * side
    R = align_rotations(source, to)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", R, source), np.broadcast_to(to, source.shape), atol=1e-12)
    np.testing.assert_allclose(R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape), atol=1e-12)
    for rotation, a, angle in zip(R[:-1], source[:-1], angles[:-1]):  # the half turn's axis is any ⊥ one
        expected = Rotation.align_vectors([to], [a])[0]
        np.testing.assert_allclose(rotation, expected.as_matrix(), atol=1e-9 if angle < np.radians(179) else 1e-6)


def test_rotate_rows_and_turned_about_axis_are_the_batched_products():
    rng = np.random.default_rng(10)
    A = Rotation.random(25, random_state=11).as_matrix()
    v, V, R = rng.normal(size=3), rng.normal(size=(3, 2)), Rotation.random(random_state=12).as_matrix()
    np.testing.assert_allclose(rotate_rows(A, v), A @ v, atol=1e-15)
    np.testing.assert_allclose(rotate_rows(A, V), A @ V, atol=1e-15)
    axis, angles = unit(rng.normal(size=3)), rng.uniform(-3, 3, 25)
    np.testing.assert_allclose(turned_about_axis(axis, angles, R), rotations_about_axis(axis, angles) @ R, atol=1e-14)


@pytest.mark.parametrize("axis", [[0, 0, 1.0], [1.0, 0, 0], [0.6, -0.8, 0], [0.3, 0.2, -0.93]])
def test_orthonormal_frame_is_the_basis_and_the_axis(axis):
    axis = unit(axis)
    frame = orthonormal_frame(axis)
    np.testing.assert_allclose(frame @ frame.T, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(frame[:2], np.stack(orthonormal_basis(axis)), atol=0)
    np.testing.assert_allclose(frame[2], axis, atol=0)
    assert np.linalg.det(frame) == pytest.approx(1.0)


def test_nearest_rotation_is_the_closest_rotation_to_a_matrix():
    rng = np.random.default_rng(13)
    M = rng.normal(size=(3, 3))
    got = nearest_rotation(M)
    assert np.linalg.det(got) == pytest.approx(1.0)
    for delta in Rotation.from_rotvec(rng.normal(scale=1e-2, size=(50, 3))).as_matrix():
        assert np.linalg.norm(delta @ got - M) >= np.linalg.norm(got - M)


def test_unwrapped_is_numpys_unwrap():
    rng = np.random.default_rng(14)
    angles = np.angle(np.exp(1j * np.cumsum(rng.normal(scale=1.5, size=500))))
    angles[[10, 11]] = [np.pi, -np.pi]  # a step of exactly -2π: numpy's tie rule
    np.testing.assert_array_equal(unwrapped(angles), np.unwrap(angles))
    np.testing.assert_array_equal(unwrapped(angles[:1]), angles[:1])
    fine = np.angle(np.exp(1j * np.cumsum(rng.normal(scale=0.3, size=500))))  # every step below π but the wraps
    np.testing.assert_array_equal(unwrapped(fine), np.unwrap(fine))
    smooth = np.cumsum(rng.normal(scale=0.3, size=500))  # nothing to unwrap: the angles themselves
    np.testing.assert_array_equal(unwrapped(smooth), np.unwrap(smooth))
    assert not np.shares_memory(unwrapped(smooth), smooth)
