"""Differential inverse kinematics as one small QP per sample (Pinocchio + daqp).

At each sample k the joint step ``dq`` solves

    minimize   || S (J dq - e_k) ||^2 + w_post || dq - g (q_post - q) ||^2 + lambda || dq ||^2
    subject to max(q_min - q, -v_max dt_max) <= dq <= min(q_max - q, v_max dt_max)

where ``J`` is the tool frame's Jacobian (LOCAL_WORLD_ALIGNED: linear rows are
the tool point's velocity in the world, angular rows the angular velocity in
the world), ``e_k`` the pose error to sample k (so the step corrects drift as
well as following the path), and ``S`` scales rows by the task tolerances so
that 2 mm and 1 deg cost alike. The orientation rows depend on the strategy:

- ``rigid``: the full orientation error ``log3(R_k R^T)``;
- ``slip``: the error that aligns the tool's slip axis ``a = R a_tool`` with
  the world slip axis ``s`` (``a x s``, scaled to the angle), and a light
  "keep the wrist still" row on rotation about ``a``;
- ``free``: only the light "keep the wrist still" rows.

Within 10 % of its range (at most 0.3 rad) of a limit, a joint is also pulled
away from it by a soft barrier term, which the tolerance-scaled task rows
outweigh, so it acts in the task's null space.

Bounds make joint position limits hard at every sample; the step bound
``v_max dt_max`` (``dt_max`` = the sample interval times the largest time scale
allowed) keeps the joint path one that time scaling can make meet the velocity
limits. The QP has box constraints only, and daqp (a dual active-set solver) is
called directly: about 13 us per solve for 7 joints (../shared/STACK.md).
"""

from __future__ import annotations

import math

import daqp
import numpy as np
import pinocchio as pin

#: Strategies this module tracks.
STRATEGIES = ("rigid", "slip", "free")

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class DiffIK:
    """Per-arm workspace for differential-IK steps; not thread safe (one ``data``)."""

    def __init__(self, arm, position_tol: float = 2e-3, orientation_tol: float = math.radians(1.0),
                 still_weight: float = 0.05, posture_weight: float = 1e-3,
                 posture_gain: float = 0.05, damping: float = 1e-6, limit_guard: float = 1e-4):
        self.arm = arm
        self.model = arm.model
        self.data = arm.model.createData()
        self.frame_id = arm.tool_frame_id
        self.tool_slip_axis = np.asarray(arm.tool_slip_axis, dtype=float)
        self.n = arm.model.nq
        self.q_min = arm.lower_limits + limit_guard
        self.q_max = arm.upper_limits - limit_guard
        self.v_max = arm.velocity_limits.copy()
        self.position_scale = 1.0 / position_tol
        self.orientation_scale = 1.0 / orientation_tol
        self.still_scale = math.sqrt(still_weight) * self.orientation_scale
        self.posture_weight = posture_weight
        self.posture_gain = posture_gain
        # Posture weight per joint: normalised by the joint range so that
        # clearing a narrow joint's limits weighs as much as a wide one's.
        joint_range = np.minimum(arm.upper_limits - arm.lower_limits, 2 * math.pi)
        self.posture_diag = posture_weight * (math.pi / joint_range) ** 2
        self.regularization = np.diag(self.posture_diag + damping)
        # Barrier zone: 10 % of a joint's range (at most 0.3 rad) from each limit.
        self.limit_zone = np.minimum(0.1 * joint_range, 0.3)
        self.barrier_weight = 0.1
        self.barrier_gain = 0.2
        self.posture_pull = self.posture_diag * posture_gain
        self.rigid_scale = np.r_[[self.position_scale] * 3, [self.orientation_scale] * 3][:, None]
        self.free_scale = np.r_[[self.position_scale] * 3, [self.still_scale] * 3][:, None]
        self.orientation_eye = self.orientation_scale * np.eye(3)
        self.still_minus_orientation = self.still_scale - self.orientation_scale
        self.zero3 = np.zeros(3)
        self.no_constraints = np.zeros((0, self.n))
        self.sense = np.zeros(self.n, dtype=np.int32)

    # -- pose and errors -------------------------------------------------

    def tool_pose(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(world_p_tool (3,), world_R_tool (3, 3)) at ``q``."""
        pin.forwardKinematics(self.model, self.data, q)
        placement = pin.updateFramePlacement(self.model, self.data, self.frame_id)
        return placement.translation.copy(), placement.rotation.copy()

    def _rows(self, q, strategy, target_p, target, clamp=False):
        """Scaled task matrix A (6 x n) and vector b (6,) at ``q``.

        ``clamp`` caps the error at 5 cm and 0.3 rad: a trust region for IK
        from far away, where the linearisation is poor.
        """
        J = pin.computeFrameJacobian(self.model, self.data, q, self.frame_id, _LWA)
        placement = self.data.oMf[self.frame_id]
        R = placement.rotation
        e_p = self.position_scale * (target_p - placement.translation)
        if strategy == "rigid":
            A = self.rigid_scale * J
            e_w = self.orientation_scale * pin.log3(target @ R.T)
        elif strategy == "slip":
            a = R @ self.tool_slip_axis
            sqrt_W = self.orientation_eye + self.still_minus_orientation * np.outer(a, a)
            A = np.vstack((self.position_scale * J[:3], sqrt_W @ J[3:]))
            e_w = self.orientation_scale * _align_error(a, target)
        else:
            A = self.free_scale * J
            e_w = self.zero3
        if clamp:
            e_p = e_p * min(1.0, 0.05 * self.position_scale / (np.linalg.norm(e_p) + 1e-300))
            e_w = e_w * min(1.0, 0.3 * self.orientation_scale / (np.linalg.norm(e_w) + 1e-300))
        return A, np.concatenate((e_p, e_w)), J

    def step(self, q, strategy, target_p, target, q_post, q_low, q_high, clamp=False):
        """One QP step towards the target, keeping q + dq in [q_low, q_high].

        Returns (dq, scaled task error before the step: 1 = one tolerance)."""
        A, b, J = self._rows(q, strategy, target_p, target, clamp)
        H = A.T @ A + self.regularization
        f = self.posture_pull * (q - q_post) - b @ A
        # Soft barrier: within limit_zone of a limit, pull away (null space mostly).
        push = np.maximum(self.limit_zone - (q - self.q_min), 0.0) \
            - np.maximum(self.limit_zone - (self.q_max - q), 0.0)
        if push.any():
            weight = self.barrier_weight * (push != 0.0)
            H = H + np.diag(weight)
            f = f - weight * (self.barrier_gain * push)
        upper = q_high - q
        lower = q_low - q
        dq, _, exitflag, _ = daqp.solve(H, f, self.no_constraints, upper, lower, self.sense)
        if exitflag < 1:  # bounds cross only if q lies outside them already
            dq = np.clip(np.zeros(self.n), lower, upper)
        return dq, float(b @ b)

    # -- whole problems --------------------------------------------------

    def solve_pose(self, q_seed, target_p, target_R, iterations: int = 40,
                   step_max: float = 0.25, tol: float = 1e-5):
        """Full-pose IK by repeated QP steps; returns (q, converged)."""
        q = np.clip(np.array(q_seed, dtype=float), self.q_min, self.q_max)
        for _ in range(iterations):
            dq, error = self.step(q, "rigid", target_p, target_R, q_seed,
                              np.maximum(self.q_min, q - step_max), np.minimum(self.q_max, q + step_max),
                              clamp=True)
            if error < 1e-4:  # already within 1 % of the tolerances
                break
            q = q + dq
            if float(dq @ dq) < tol * tol:
                break
        p, R = self.tool_pose(q)
        converged = (np.linalg.norm(p - target_p) < 0.2 / self.position_scale
                     and np.linalg.norm(pin.log3(target_R @ R.T)) < 0.2 / self.orientation_scale)
        return q, converged

    def track(self, q_start, strategy, positions, targets, dt, max_time_scale,
              corrections: int = 1):
        """Follow ``positions`` (N, 3) from ``q_start``, which meets sample 0.

        ``targets``: (N, 3, 3) orientations for rigid, the world slip axis (3,)
        for slip, ignored for free. ``dt`` (N-1,) sample intervals, s.
        Returns (Q (N, n), step_limited (N,) bool: the velocity bound was active).
        ``corrections`` extra QP steps per sample (coarse tracking uses 1).
        """
        n_samples = len(positions)
        Q = np.empty((n_samples, self.n))
        limited = np.zeros(n_samples, dtype=bool)
        q = np.array(q_start, dtype=float)
        Q[0] = q
        v_step = self.v_max * max_time_scale
        per_sample = strategy == "rigid"
        for k in range(1, n_samples):
            target = targets[k] if per_sample else targets
            step_max = v_step * dt[k - 1]
            q_low = np.maximum(self.q_min, Q[k - 1] - step_max)
            q_high = np.minimum(self.q_max, Q[k - 1] + step_max)
            for _ in range(1 + corrections):
                dq, _ = self.step(q, strategy, positions[k], target, q_start, q_low, q_high)
                q = q + dq
                if float(dq @ dq) < 1e-12:
                    break
            limited[k] = bool(np.any(np.abs(q - Q[k - 1]) >= step_max * 0.999))
            Q[k] = q
        return Q, limited


def _align_error(a: np.ndarray, s: np.ndarray) -> np.ndarray:
    """World rotation vector that turns unit ``a`` onto unit ``s`` (shortest way)."""
    cross = pin.skew(a) @ s
    sin_angle = math.sqrt(float(cross @ cross))
    if sin_angle < 1e-12:
        return cross
    return cross * (math.atan2(sin_angle, float(a @ s)) / sin_angle)
