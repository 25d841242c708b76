"""Self-collision of an arm along a joint path (coal through Pinocchio).

The arm's pairs are its SRDF-filtered self-collision pairs
(``robots.arms.Arm.collision_model``).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from execute.checked_samples import checked_samples


class SelfCollision:
    """Self-collision checks for one arm, with their own Pinocchio data and broad phase.

    The broad phase (coal's dynamic AABB tree, through Pinocchio) skips pairs
    whose bounding boxes are apart before the exact mesh test: the same
    answer as testing every pair (tests/execute/test_self_collision.py checks
    it on random configurations) in a quarter of the time. Not thread safe:
    one per :class:`execute.planner_cache.PlannerCache`.
    """

    def __init__(self, arm):
        self.arm = arm
        self.data = arm.model.createData()
        self.geometry_data = arm.collision_model.createData()
        self.manager = pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(
            arm.model, arm.collision_model, self.geometry_data)

    def in_collision(self, q: np.ndarray) -> bool:
        """Whether ``q`` puts two bodies of one of the arm's self-collision pairs in contact."""
        return bool(pin.computeCollisions(self.arm.model, self.data, self.manager, q, True))

    def colliding_pair(self, q: np.ndarray) -> tuple[str, str]:
        """The first colliding pair at ``q``, by testing the pairs one by one."""
        geometry_model = self.arm.collision_model
        pin.computeCollisions(self.arm.model, self.data, geometry_model, self.geometry_data, q, True)
        for pair, result in zip(geometry_model.collisionPairs, self.geometry_data.collisionResults):
            if result.isCollision():
                return (geometry_model.geometryObjects[pair.first].name,
                        geometry_model.geometryObjects[pair.second].name)
        return ("?", "?")

    def first_along(self, Q: np.ndarray, resolution: float, indices: list[int] | None = None):
        """(first colliding sample or None, its pair or None, checks made): checking the
        first and last samples and every sample where some joint has moved
        ``resolution`` (rad) since the last check (``indices``: those samples, when known)."""
        indices = checked_samples(Q, resolution) if indices is None else indices
        for k in indices:
            if self.in_collision(Q[k]):
                return int(k), self.colliding_pair(Q[k]), len(indices)
        return None, None, len(indices)
