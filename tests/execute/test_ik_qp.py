"""One differential-IK QP step against the same problem written as stacked rows and solved by OSQP."""

import math

import numpy as np
import pinocchio as pin
import pytest
import qpsolvers
import scipy.sparse

from execute.ik_qp import DiffIK, StepBounds
from execute.strategies import BY_NAME, FREE
from robots.arms import load_arm


@pytest.fixture(scope="module")
def ik():
    return DiffIK(load_arm("panda"))


def _stacked_step(ik, q, strategy, target_p, target, q_post, dq_low, dq_high):
    """The docstring's QP: tolerance-scaled rows, posture, barrier, damping; OSQP."""
    arm = ik.arm
    data = ik.model.createData()
    pin.framesForwardKinematics(ik.model, data, q)
    J = pin.computeFrameJacobian(ik.model, data, q, ik.frame_id, pin.LOCAL_WORLD_ALIGNED)
    R, p = data.oMf[ik.frame_id].rotation, data.oMf[ik.frame_id].translation
    s_p, s_o = 1 / 2e-3, 1 / math.radians(1.0)
    s_still = math.sqrt(0.05) * s_o
    rows, errors = [s_p * J[:3]], [s_p * (target_p - p)]
    if strategy == "rigid":
        rows.append(s_o * J[3:])
        errors.append(s_o * pin.log3(target @ R.T))
    elif strategy == "slip":
        a = R @ arm.tool_slip_axis
        angle = math.acos(np.clip(a @ target, -1, 1))
        axis = np.cross(a, target) / np.linalg.norm(np.cross(a, target))
        sqrt_W = s_o * (np.eye(3) - np.outer(a, a)) + s_still * np.outer(a, a)
        rows.append(sqrt_W @ J[3:])
        errors.append(s_o * angle * axis)
    else:
        rows.append(s_still * J[3:])
        errors.append(np.zeros(3))
    A, b = np.vstack(rows), np.concatenate(errors)
    joint_range = np.minimum(arm.upper_limits - arm.lower_limits, 2 * math.pi)
    posture = 1e-3 * (math.pi / joint_range) ** 2
    H = A.T @ A + np.diag(posture + 1e-6)
    f = -A.T @ b + posture * 0.05 * (q - q_post)
    zone = np.minimum(0.1 * joint_range, 0.3)
    q_min, q_max = arm.lower_limits + 1e-4, arm.upper_limits - 1e-4
    push = np.maximum(zone - (q - q_min), 0) - np.maximum(zone - (q_max - q), 0)
    near = push != 0
    H += np.diag(0.1 * near)
    f -= 0.1 * near * 0.2 * push
    return qpsolvers.solve_qp(scipy.sparse.csc_matrix(H), f, lb=dq_low, ub=dq_high, solver="osqp",
                              eps_abs=1e-10, eps_rel=1e-10, max_iter=200000, polishing=True)


@pytest.mark.parametrize("strategy", ["rigid", "slip", "free"])
def test_step_matches_the_stacked_least_squares_qp(ik, strategy):
    arm = ik.arm
    rng = np.random.default_rng({"rigid": 1, "slip": 2, "free": 3}[strategy])
    for _ in range(6):
        q = rng.uniform(arm.lower_limits + 0.02, arm.upper_limits - 0.02)
        p, R = ik.tool_pose(q)
        target_p = p + rng.normal(scale=0.01, size=3)
        target = R @ pin.exp3(rng.normal(scale=0.05, size=3)) if strategy == "rigid" else \
            np.array([0.0, 0.6, 0.8]) if strategy == "slip" else None
        step = np.full(arm.nq, 0.05)
        dq_low = np.maximum(ik.q_min - q, -step)
        dq_high = np.minimum(ik.q_max - q, step)
        dq, J, X = ik.step(q, BY_NAME[strategy], target_p, target, q, StepBounds(dq_low, dq_high))
        expected = _stacked_step(ik, q, strategy, target_p, target, q, dq_low, dq_high)
        assert np.allclose(dq, expected, atol=1e-6)
        assert np.allclose(X[:3, 3], p) and np.allclose(X[:3, :3], R)


def test_pose_ik_reaches_a_reachable_pose_within_limits(ik):
    arm = ik.arm
    q_goal = np.array([0.3, -0.4, 0.2, -2.0, 0.1, 1.8, 0.5])
    p, R = ik.tool_pose(q_goal)
    q, converged = ik.solve_pose(arm.q_reference, p, R)
    assert converged
    p_found, R_found = ik.tool_pose(q)
    assert np.linalg.norm(p_found - p) < 0.2 * 2e-3
    assert np.linalg.norm(pin.log3(R.T @ R_found)) < 0.2 * math.radians(1)
    assert np.all(q >= arm.lower_limits) and np.all(q <= arm.upper_limits)


def test_track_keeps_steps_within_the_velocity_bound(ik):
    arm = ik.arm
    q0 = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.8])
    p0, R0 = ik.tool_pose(q0)
    positions = p0 + np.linspace(0, 1, 21)[:, None] * np.array([0.0, 0.3, 0.0])
    dt = np.full(20, 0.01)  # far too fast: the bound must hold the steps back
    tracked = ik.track(q0, FREE, positions, None, dt, max_time_scale=0.5)
    steps = np.abs(np.diff(tracked.Q, axis=0))
    assert np.all(steps <= arm.velocity_limits * 0.5 * 0.01 + 1e-12)
    assert tracked.limited[1:].any() and not tracked.limited[0]
    # Jacobians and poses belong to the rows they are stored with.
    data = arm.model.createData()
    pin.framesForwardKinematics(arm.model, data, tracked.Q[7])
    assert np.allclose(tracked.poses[7], data.oMf[arm.tool_frame_id].homogeneous)
    J = pin.computeFrameJacobian(arm.model, data, tracked.Q[-1], arm.tool_frame_id,
                                 pin.LOCAL_WORLD_ALIGNED)
    assert np.allclose(tracked.jacobians[-1], J)
