"""What planning for one arm computes once and reuses: the per-arm cache.

A :class:`PlannerCache` holds the differential-IK solvers (one Pinocchio
``data`` and one QP each), the batched forward kinematics, the self-collision
checker and the IK seed library of one arm. It is mutable scratch space: use one per thread (or per
process), and pass it to :func:`execute.planner.plan` to plan many tasks for
the same arm without recomputing it.
"""

from __future__ import annotations

import math

import numpy as np

from execute.ik_qp import DiffIK
from execute.kinematics import PathKinematics
from execute.self_collision import SelfCollision

#: Configurations in the IK seed library.
SEED_COUNT = 4096


class PlannerCache:
    """Scratch space for planning on ``arm`` (a ``robots.arms.Arm``); not thread safe."""

    def __init__(self, arm, seed_count: int = SEED_COUNT):
        self.arm = arm
        self.seed_count = seed_count
        self.kinematics = PathKinematics(arm.model, arm.tool_frame_id)
        self.self_collision = SelfCollision(arm)
        self._diff_ik: dict = {}
        self._seeds = None

    def diff_ik(self, position_tol: float, orientation_tol_deg: float) -> DiffIK:
        """The differential-IK solver for these tolerances (m, deg)."""
        key = (position_tol, orientation_tol_deg)
        if key not in self._diff_ik:
            self._diff_ik[key] = DiffIK(self.arm, position_tol, math.radians(orientation_tol_deg))
        return self._diff_ik[key]

    def seed_library(self):
        """Fixed random configurations in the inner 80 % of each joint's range, with tool poses.

        Returns (Q (count, n), base_p_tool (count, 3), base_R_tool (count, 3, 3)),
        ``arm.q_reference`` first; the same for every cache of the arm (seeded).
        """
        if self._seeds is None:
            arm = self.arm
            rng = np.random.default_rng(1)
            lower, upper = arm.lower_limits, arm.upper_limits
            middle, half = (lower + upper) / 2, np.minimum((upper - lower) / 2, math.pi) * 0.8
            Q = np.vstack([arm.q_reference, rng.uniform(middle - half, middle + half,
                                                        (self.seed_count - 1, arm.nq))])
            P, R = self.kinematics.tool_poses(Q)
            self._seeds = (Q, P, R)
        return self._seeds
