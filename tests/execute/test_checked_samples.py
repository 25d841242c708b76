"""The windowed search for the samples to check against the whole-rest comparison it replaces."""

import numpy as np
import pytest

from execute.checked_samples import FIRST_WINDOW, checked_samples


def whole_rest(Q, resolution, moving=(), step_m=0.01):
    """The samples to check, each found by comparing the whole rest of the path (the old walk)."""
    indices = [0]
    while indices[-1] < len(Q) - 1:
        c = indices[-1]
        far = np.abs(Q[c + 1:] - Q[c]).max(axis=1) >= resolution
        for positions in moving:
            far |= np.linalg.norm(positions[c + 1:] - positions[c], axis=1) >= step_m
        indices.append(c + 1 + int(np.argmax(far)) if far.any() else len(Q) - 1)
    return indices


@pytest.mark.parametrize("seed", range(20))
def test_same_samples_as_the_whole_rest_on_random_walks(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 400))
    # slow stretches (many samples between checks, past the first window) and fast ones
    speed = rng.choice([1e-4, 2e-3, 0.02, 0.08], size=(n, 1))
    Q = np.cumsum(rng.normal(size=(n, 6)) * speed, axis=0)
    moving = [np.cumsum(rng.normal(size=(n, 3)) * 1e-3, axis=0)] if seed % 2 else []
    assert checked_samples(Q, 0.05, moving, 0.01) == whole_rest(Q, 0.05, moving, 0.01)


def test_a_joint_moving_exactly_the_resolution_is_checked():
    # steps of 1/64 rad, exact in binary: the 4th sample on has moved exactly 1/16 rad
    Q = np.zeros((200, 2))
    Q[:, 1] = np.arange(200) / 64.0
    expected = list(range(0, 200, 4)) + [199]
    assert checked_samples(Q, 1 / 16) == expected == whole_rest(Q, 1 / 16)


def test_a_still_arm_is_checked_at_its_ends_and_where_the_obstacle_moved():
    n = 5 * FIRST_WINDOW
    Q = np.zeros((n, 6))
    leaf = np.zeros((n, 3))
    leaf[3 * FIRST_WINDOW + 1:, 0] = 0.01     # the leaf steps 1 cm, far past the first window
    assert checked_samples(Q, 0.05) == [0, n - 1]
    assert checked_samples(Q, 0.05, [leaf], 0.01) == [0, 3 * FIRST_WINDOW + 1, n - 1] == whole_rest(Q, 0.05, [leaf])


def test_one_sample_is_checked_once():
    assert checked_samples(np.zeros((1, 6)), 0.05) == [0]
