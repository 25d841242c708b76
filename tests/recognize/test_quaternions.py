"""Tests of recognize.quaternions against scipy's Rotation (the independent reference)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from recognize.quaternions import quaternions_from_matrices, rotation_vectors


def _rotations(angles, seed):
    """Rotations by ``angles`` (rad) about random axes."""
    axes = np.random.default_rng(seed).normal(size=(len(angles), 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    return Rotation.from_rotvec(axes * np.asarray(angles)[:, None])


@pytest.mark.parametrize("angles", [
    np.random.default_rng(0).uniform(0.0, np.pi, 400),      # every case of the largest component
    np.full(50, 1e-7), np.full(50, 2e-3),                  # the series and just above it
    np.full(50, np.pi * (1.0 - 1e-9)),                     # half a turn: w near zero
    np.tile([1e-7, 5e-4, 2e-3, 1.0, 3.0], 10),             # the series and the division in one stack
], ids=["any", "tiny", "small", "half-turn", "mixed"])
def test_quaternions_and_rotation_vectors_are_scipys(angles):
    rotation = _rotations(angles, seed=len(angles))
    matrices = rotation.as_matrix()
    # The same sign as scipy's too: the result's fixed and door quaternions keep their values.
    np.testing.assert_allclose(quaternions_from_matrices(matrices), Rotation.from_matrix(matrices).as_quat(),
                               atol=1e-15)
    np.testing.assert_allclose(rotation_vectors(matrices), Rotation.from_matrix(matrices).as_rotvec(),
                               rtol=1e-12, atol=1e-15)
    for matrix in matrices[:60]:  # one matrix at a time: the plain-float path
        np.testing.assert_allclose(quaternions_from_matrices(matrix), Rotation.from_matrix(matrix).as_quat(),
                                   atol=1e-15)


def test_the_rotation_vector_turns_back_into_the_matrix():
    rotation = _rotations(np.linspace(0.0, 3.1, 200), seed=3)
    again = Rotation.from_rotvec(rotation_vectors(rotation.as_matrix())).as_matrix()
    np.testing.assert_allclose(again, rotation.as_matrix(), atol=1e-13)
    np.testing.assert_allclose(np.linalg.norm(rotation_vectors(rotation.as_matrix()), axis=1),
                               np.linspace(0.0, 3.1, 200), atol=1e-12)


def test_shapes_follow_the_leading_axes():
    matrices = _rotations(np.linspace(0.1, 2.0, 6), seed=5).as_matrix()
    assert quaternions_from_matrices(matrices[0]).shape == (4,)
    stacked = matrices.reshape(2, 3, 3, 3)
    np.testing.assert_allclose(quaternions_from_matrices(stacked).reshape(6, 4), quaternions_from_matrices(matrices))
    assert rotation_vectors(stacked).shape == (2, 3, 3)
    np.testing.assert_allclose(quaternions_from_matrices(np.eye(3)), [0.0, 0.0, 0.0, 1.0])


def test_small_turns_alone_and_among_large_ones_give_the_same_quaternions():
    """Every row a turn below 90 degrees (one formula for all) and the same rows among
    half turns (a formula per row): the same quaternions, to the last bit."""
    small = _rotations(np.random.default_rng(7).uniform(0.0, 1.5, 40), seed=7).as_matrix()
    large = _rotations(np.full(5, 3.0), seed=8).as_matrix()
    mixed = quaternions_from_matrices(np.concatenate([small, large]))
    np.testing.assert_array_equal(quaternions_from_matrices(small), mixed[:40])
    np.testing.assert_allclose(mixed[40:], Rotation.from_matrix(large).as_quat(), atol=1e-15)
