"""Posture: its Hessian diagonal and gradient are those of ``1/2 ||dq - g (q_post - q)||_P^2`` (finite
differences), P normalised by each joint's range (closed form)."""

import math

import numpy as np
import pytest

from execute.qp.posture import Posture
from robots.arms import load_arm


def _cost(P, gain, q, q_post, dq):
    return 0.5 * np.sum(P * (dq - gain * (q_post - q)) ** 2)


def test_gradient_and_hessian_match_finite_differences(panda):
    term = Posture(panda, weight=1e-3, gain=0.05)
    rng = np.random.default_rng(0)
    q, q_post = rng.uniform(panda.lower_limits, panda.upper_limits, (2, panda.nq))
    h, n = 1e-4, panda.nq
    gradient = [(_cost(term.diagonal, 0.05, q, q_post, h * e) - _cost(term.diagonal, 0.05, q, q_post, -h * e))
                / (2 * h) for e in np.eye(n)]
    assert np.allclose(term.gradient(q, q_post), gradient, rtol=1e-7, atol=1e-12)
    curvature = [(_cost(term.diagonal, 0.05, q, q_post, h * e) - 2 * _cost(term.diagonal, 0.05, q, q_post, 0 * e)
                  + _cost(term.diagonal, 0.05, q, q_post, -h * e)) / h ** 2 for e in np.eye(n)]
    assert np.allclose(term.diagonal, curvature, rtol=1e-5)


@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_the_weight_is_normalised_by_the_joint_range_at_most_two_pi(name):
    arm = load_arm(name)
    term = Posture(arm, weight=2.0, gain=0.05)
    joint_range = np.minimum(arm.upper_limits - arm.lower_limits, 2 * math.pi)
    assert np.allclose(term.diagonal * joint_range ** 2, 2.0 * math.pi ** 2)
    assert np.all(term.gradient(arm.q_reference, arm.q_reference) == 0.0)   # at the posture: no pull
