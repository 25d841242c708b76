"""Differential inverse kinematics as one small QP per sample (Pinocchio + daqp).

At each sample k the joint step ``dq`` solves

    minimize   || S (J dq - e_k) ||^2 + w_post || dq - g (q_post - q) ||^2 + lambda || dq ||^2
    subject to max(q_min - q, -v_max dt_max) <= dq <= min(q_max - q, v_max dt_max)

where ``J`` is the tool frame's Jacobian (LOCAL_WORLD_ALIGNED: linear rows are
the tool point's velocity, angular rows its angular velocity, both in the
model's root frame, i.e. the arm's base frame), ``e_k`` the pose error to sample k (so the step corrects drift as
well as following the path), and ``S`` scales rows by the task tolerances so
that 2 mm and 1 deg cost alike. Each term and limit is a class of
:mod:`execute.qp` (one per file, each tested on its own); the orientation
rows are the strategy's term (:mod:`execute.strategies`: rigid, slip, free).

Within 10 % of its range (at most 0.3 rad) of a limit, a joint is also pulled
away from it by a soft barrier term, which the tolerance-scaled task rows
outweigh, so it acts in the task's null space.

Bounds make joint position limits hard at every sample; the step bound
``v_max dt_max`` (``dt_max`` = the sample interval times the largest time scale
allowed) keeps the joint path one that time scaling can make meet the velocity
limits. With a :class:`~execute.qp.collision_avoidance_limit.CollisionAvoidanceLimit`
(``track(..., avoidance=Avoidance(limit, samples))``), each close pair adds a row ``G dq <= h`` (a second
daqp model with room for its rows, unused ones unbounded); otherwise the QP has box
constraints only; one ``daqp.Model`` (a dual active-set
solver) per tolerance pair in the :class:`~execute.planner_cache.PlannerCache` is updated in place and solved, warm-started from the
last step's active set: about 6 us per update and solve for 7 joints, the
whole step 25-45 us in Python. tests/execute/test_ik_qp.py solves the same
QP in its stacked-rows form with OSQP and compares.
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass

import daqp
import numpy as np
import pinocchio as pin

from execute.qp.configuration_limit import ConfigurationLimit
from execute.qp.damping import Damping
from execute.qp.limit_barrier import LimitBarrier
from execute.qp.posture import Posture
from execute.qp.step_limit import StepLimit
from execute.qp.tool_position import ToolPosition
from execute.strategies import RIGID, Strategy

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class DiffIK:
    """Differential-IK steps on one arm: the :mod:`execute.qp` terms in one daqp model.

    Not thread safe (one Pinocchio ``data``, one QP); one per
    :class:`~execute.planner_cache.PlannerCache`.
    """

    def __init__(self, arm, position_tol: float = 2e-3, orientation_tol: float = math.radians(1.0),
                 still_weight: float = 0.05, posture_weight: float = 1e-3,
                 posture_gain: float = 0.05, damping: float = 1e-6, limit_guard: float = 1e-4):
        self.arm = arm
        self.model = arm.model
        self.data = arm.model.createData()
        self.frame_id = arm.tool_frame_id
        self.tool_slip_axis = np.asarray(arm.tool_slip_axis, dtype=float)
        self.n = arm.model.nq
        self.orientation_tol, self.still_weight = orientation_tol, still_weight
        self.orientation_scale = 1.0 / orientation_tol
        self.configuration_limit = ConfigurationLimit(arm, limit_guard)
        self.q_min, self.q_max = self.configuration_limit.q_min, self.configuration_limit.q_max
        self.step_limit = StepLimit(arm.velocity_limits)
        self.position = ToolPosition(position_tol)
        self.posture = Posture(arm, posture_weight, posture_gain)
        # The terms whose Hessian does not change, summed once.
        self.constant_hessian = np.diag(self.posture.diagonal + Damping(self.n, damping).diagonal)
        self.barrier = LimitBarrier(self.q_min, self.q_max, arm.lower_limits, arm.upper_limits)
        self._orientation: dict = {}   # strategy -> (its rotation term, the six rows' weights (6, 1))
        self.last_error = math.inf
        self.qp = daqp.Model()
        self.qp.setup(np.eye(self.n), np.zeros(self.n), np.zeros((0, self.n)),
                      np.ones(self.n), -np.ones(self.n), np.zeros(self.n, dtype=np.int32))
        self._qp_with_rows = None   # (daqp model, rows): set up on the first step with rows

    def orientation_term(self, strategy: Strategy):
        """(the strategy's rotation cost term, the weights (6, 1) of position and rotation rows)."""
        key = (type(strategy), self.tool_slip_axis.tobytes())  # a BoundedSlip per task: one term
        if key not in self._orientation:
            term = strategy.orientation_cost(self.orientation_tol, self.still_weight, self.tool_slip_axis)
            self._orientation[key] = term, np.r_[self.position.weights, term.weights][:, None]
        return self._orientation[key]

    @contextlib.contextmanager
    def holding(self, tool_slip_axis):
        """Within the block, the handle lies along ``tool_slip_axis`` (tool frame, unit): a
        grasp of the family tilted about the closing axis (:mod:`execute.start_search`)."""
        previous = self.tool_slip_axis
        self.tool_slip_axis = np.asarray(tool_slip_axis, dtype=float)
        try:
            yield self
        finally:
            self.tool_slip_axis = previous

    # -- pose and errors -------------------------------------------------

    def tool_pose(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(base_p_tool (3,), base_R_tool (3, 3)) at ``q``: the tool in the model's root frame."""
        pin.forwardKinematics(self.model, self.data, q)
        X = pin.updateFramePlacement(self.model, self.data, self.frame_id).homogeneous
        return X[:3, 3].copy(), X[:3, :3].copy()

    def _solve_with_rows(self, H, f, dq_low, dq_high, G, h):
        """The QP with the rows ``G dq <= h`` as well (None when they and the bounds conflict)."""
        rows = max(len(G), 8)
        if self._qp_with_rows is None or self._qp_with_rows[1] < rows:
            model = daqp.Model()
            model.setup(np.eye(self.n), np.zeros(self.n), np.zeros((rows, self.n)),
                        np.r_[np.ones(self.n), np.full(rows, 1e30)], np.r_[-np.ones(self.n), np.full(rows, -1e30)],
                        np.zeros(self.n + rows, dtype=np.int32))
            self._qp_with_rows = model, rows
        model, rows = self._qp_with_rows
        A = np.zeros((rows, self.n))
        A[:len(G)] = G
        upper = np.full(rows, 1e30)
        upper[:len(h)] = h
        model.update(H=H, f=f, A=A, bupper=np.r_[dq_high, upper], blower=np.r_[dq_low, np.full(rows, -1e30)])
        dq, _, exitflag, _ = model.solve()
        return dq if exitflag >= 1 else None

    def step(self, q, strategy: Strategy, target_p, target, q_post, bounds: StepBounds, clamp=False):
        """One QP step towards the target, within ``bounds`` (:class:`StepBounds`: the
        step without its rows where they cannot be met).

        ``strategy`` (:mod:`execute.strategies`) gives the rotation term.

        The cost is expanded into H, f directly (``J^T W J``, W the squared row
        scales) rather than by stacking scaled rows: the same QP in fewer array
        operations. ``clamp`` (for IK from far away, where the linearisation is
        poor) caps the error at 5 cm and 0.3 rad, a trust region, and sets
        ``self.last_error``: the scaled squared task error before the step
        (1 = one tolerance).

        Returns (dq, J (6, n) and the tool pose (4, 4 homogeneous) at ``q``).
        """
        J = pin.computeFrameJacobian(self.model, self.data, q, self.frame_id, _LWA)
        X = self.data.oMf[self.frame_id].homogeneous
        rotation, weights = self.orientation_term(strategy)
        base_R_tool = X[:3, :3]
        e = np.concatenate((self.position.error(X[:3, 3], target_p), rotation.error(base_R_tool, target)))
        # ndarray.dot rather than @: the same BLAS product with less call overhead
        # (a QP step is a few dozen small array operations, each ~1 us).
        WJ = weights * J
        H = J.T.dot(WJ)
        rotation.add_curvature(H, J, base_R_tool)
        if clamp:
            self.last_error = float(weights[:, 0] @ (e * e))
            e[:3] *= min(1.0, 0.05 / (math.sqrt(e[:3] @ e[:3]) + 1e-300))
            e[3:] *= min(1.0, 0.3 / (math.sqrt(e[3:] @ e[3:]) + 1e-300))
        H += self.constant_hessian
        f = self.posture.gradient(q, q_post) - e.dot(WJ)
        self.barrier.add_to(H, f, q)
        if bounds.rows is not None and len(bounds.rows[0]):
            dq = self._solve_with_rows(H, f, bounds.dq_low, bounds.dq_high, *bounds.rows)
            if dq is not None:
                return dq, J, X
        qp = self.qp
        qp.update(H, f, None, bounds.dq_high, bounds.dq_low)  # positional: no keyword parsing
        dq, _, exitflag, _ = qp.solve()
        if exitflag < 1:  # bounds cross only if q lies outside the limits already
            dq = np.clip(np.zeros(self.n), bounds.dq_low, bounds.dq_high)
        return dq, J, X

    # -- whole problems --------------------------------------------------

    def solve_pose(self, q_seed, target_p, target_R, iterations: int = 40,
                   step_max: float = 0.25, tol: float = 1e-5):
        """Full-pose IK by repeated QP steps; returns (q, converged)."""
        q = np.clip(np.array(q_seed, dtype=float), self.q_min, self.q_max)
        for iteration in range(iterations):
            dq, _, _ = self.step(q, RIGID, target_p, target_R, q_seed,
                                 StepBounds(np.maximum(self.q_min - q, -step_max),
                                            np.minimum(self.q_max - q, step_max)), clamp=True)
            if self.last_error < 1e-2:  # already within 10 % of the tolerances
                return q, True
            # Still 10 tolerances off after 12 steps, or 3 after 16: held by a
            # joint limit. (On the benchmark's tasks no solve that converged
            # was that far off then; the caller tries another seed or grasp.)
            if (iteration == 12 and self.last_error > 100.0) or \
                    (iteration == 16 and self.last_error > 10.0):
                return q, False
            q = q + dq
            if float(dq @ dq) < tol * tol:
                break
        p, R = self.tool_pose(q)
        converged = (np.linalg.norm(p - target_p) < 0.2 / self.position.scale
                     and np.linalg.norm(pin.log3(target_R @ R.T)) < 0.2 / self.orientation_scale)
        return q, converged

    def track(self, q_start, strategy, positions, targets, dt, max_time_scale, q_post=None,
              avoidance: Avoidance | None = None):
        """Follow ``positions`` (N, 3) from ``q_start``, which meets sample 0: one QP per sample.

        ``strategy``, ``targets``: a :mod:`execute.strategies` strategy and its
        targets at these samples (``strategy.at(targets, samples)``). ``dt`` (N-1,) sample intervals, s.
        ``q_post``: the posture the light posture cost pulls towards (default
        ``q_start``). ``avoidance``: the collision rows each step keeps (:class:`Avoidance`).
        Returns a :class:`Tracked`.
        """
        q_post = q_start if q_post is None else q_post
        n_samples = len(positions)
        Q = np.empty((n_samples, self.n))
        jacobians = np.empty((n_samples, 6, self.n))
        poses = np.empty((n_samples, 4, 4))
        q = np.array(q_start, dtype=float)
        Q[0] = q
        step_max = self.step_limit.bounds_along(dt, max_time_scale)
        step_min = -step_max
        q_min, q_max = self.q_min, self.q_max   # ConfigurationLimit.bounds, inlined in the loop
        per_sample, step = strategy.hand_turns, self.step
        for k in range(1, n_samples):
            rows = avoidance.rows_into(q, k) if avoidance is not None else None
            dq, jacobians[k - 1], poses[k - 1] = step(
                q, strategy, positions[k], targets[k] if per_sample else targets, q_post,
                StepBounds(np.maximum(q_min - q, step_min[k - 1]), np.minimum(q_max - q, step_max[k - 1]), rows))
            q = q + dq
            Q[k] = q
        jacobians[-1] = pin.computeFrameJacobian(self.model, self.data, q, self.frame_id, _LWA)
        poses[-1] = self.data.oMf[self.frame_id].homogeneous
        limited = np.zeros(n_samples, dtype=bool)
        limited[1:] = (np.abs(np.diff(Q, axis=0)) >= 0.999 * step_max).any(axis=1)
        return Tracked(Q, limited, jacobians, poses)


@dataclass(slots=True)  # one per QP step: kept cheap to build
class StepBounds:
    """The bounds of one QP step: ``dq_low <= dq <= dq_high`` (rad), and ``G dq <= h``
    for ``rows`` = (G, h) when given and not empty."""
    dq_low: np.ndarray
    dq_high: np.ndarray
    rows: tuple | None = None


@dataclass(frozen=True)
class Avoidance:
    """The collision rows :meth:`DiffIK.track` keeps: ``limit`` a
    :class:`~execute.qp.collision_avoidance_limit.CollisionAvoidanceLimit`, ``samples`` (N,)
    the task samples the tracked positions are (where the moving obstacles are)."""
    limit: object
    samples: np.ndarray

    def rows_into(self, q, k: int):
        """(G, h) for the step from tracked position k - 1, at ``q``, into k."""
        return self.limit.rows(q, int(self.samples[k - 1]), int(self.samples[k]))


@dataclass
class Tracked:
    """A joint path from :meth:`DiffIK.track`, with what the QP steps computed on the way."""
    Q: np.ndarray             # (N, n) rad
    limited: np.ndarray       # (N,) bool: the step bound (velocity at the largest time scale) was active
    jacobians: np.ndarray     # (N, 6, n) tool Jacobian at each Q row (LOCAL_WORLD_ALIGNED)
    poses: np.ndarray         # (N, 4, 4) tool pose at each Q row, homogeneous, base frame

    def manipulability(self) -> np.ndarray:
        """sqrt(det(J J^T)) at each row."""
        JJt = self.jacobians @ self.jacobians.transpose(0, 2, 1)
        return np.sqrt(np.maximum(np.linalg.det(JJt), 0.0))

