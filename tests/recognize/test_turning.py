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
