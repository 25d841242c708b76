"""Self-collision of an arm along a joint path (coal through Pinocchio).

The arm's pairs are its SRDF-filtered self-collision pairs
(``robots.arms.Arm.collision_model``). Checks reuse one Pinocchio data and
broad-phase manager per arm model.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

_COLLISION_CACHE: dict = {}


def _collision_workspace(arm):
    """(data, geometry data, broad-phase manager) for ``arm``'s self-collision pairs.

    The broad phase (coal's dynamic AABB tree, through Pinocchio) skips pairs
    whose bounding boxes are apart before the exact mesh test: the same
    answer as testing every pair (tests/test_execute_planner.py checks it on
    random configurations) in a quarter of the time.
    """
    cached = _COLLISION_CACHE.get(id(arm))
    if cached is None or cached[0] is not arm:  # the arm is kept, so its id is not reused
        data, geometry_data = arm.model.createData(), arm.collision_model.createData()
        manager = pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(
            arm.model, arm.collision_model, geometry_data)
        cached = _COLLISION_CACHE[id(arm)] = (arm, data, geometry_data, manager)
    return cached[1:]


def in_self_collision(arm, q: np.ndarray) -> bool:
    """Whether ``q`` puts two bodies of one of the arm's self-collision pairs in contact."""
    data, _, manager = _collision_workspace(arm)
    return bool(pin.computeCollisions(arm.model, data, manager, q, True))


def colliding_pair(arm, q: np.ndarray) -> tuple[str, str]:
    """The first colliding pair at ``q``, by testing the pairs one by one."""
    data, geometry_data, _ = _collision_workspace(arm)
    geometry_model = arm.collision_model
    pin.computeCollisions(arm.model, data, geometry_model, geometry_data, q, True)
    for pair, result in zip(geometry_model.collisionPairs, geometry_data.collisionResults):
        if result.isCollision():
            return (geometry_model.geometryObjects[pair.first].name,
                    geometry_model.geometryObjects[pair.second].name)
    return ("?", "?")


def first_self_collision(arm, Q: np.ndarray, resolution: float):
    """First colliding sample and pair, checking the first and last samples and
    every sample where some joint has moved ``resolution`` (rad) since the last check."""
    indices = [0]
    while indices[-1] < len(Q) - 1:
        c = indices[-1]
        moved = np.abs(Q[c + 1:] - Q[c]).max(axis=1) >= resolution
        indices.append(c + 1 + int(np.argmax(moved)) if moved.any() else len(Q) - 1)
    for k in indices:
        if in_self_collision(arm, Q[k]):
            return int(k), colliding_pair(arm, Q[k]), len(indices)
    return None, None, len(indices)
