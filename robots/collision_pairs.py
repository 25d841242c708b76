"""Self-collision pairs for a model without an SRDF: drop those an SRDF would disable."""

from __future__ import annotations

import numpy as np


def remove_touching_pairs(model, collision_model, q, samples: int = 200) -> None:
    """Drop the pairs an SRDF would disable: on the same or adjacent joints, in
    contact at ``q``, or in contact in most random configurations (as MoveIt's
    setup assistant does: such pairs touch by design, like a wrist's links)."""
    import pinocchio as pin

    geometries = collision_model.geometryObjects
    data, geometry_data = model.createData(), collision_model.createData()
    pairs = collision_model.collisionPairs
    touching = np.zeros(len(pairs))
    rng = np.random.default_rng(0)
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    for q_random in rng.uniform(np.maximum(lower, -np.pi), np.minimum(upper, np.pi),
                                (samples, model.nq)):
        pin.computeCollisions(model, data, collision_model, geometry_data, q_random, False)
        touching += [result.isCollision() for result in geometry_data.collisionResults]
    pin.computeCollisions(model, data, collision_model, geometry_data, q, False)
    at_reference = [result.isCollision() for result in geometry_data.collisionResults]
    for index in reversed(range(len(pairs))):
        pair = pairs[index]
        a, b = geometries[pair.first].parentJoint, geometries[pair.second].parentJoint
        adjacent = a == b or model.parents[a] == b or model.parents[b] == a
        if adjacent or at_reference[index] or touching[index] > samples / 2:
            collision_model.removeCollisionPair(pair)
