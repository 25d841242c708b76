"""How far the hand stays from the obstacles: signed coal distances, and the slip grasps the cone allows.

:class:`execute.hand_contact.HandContact` answers whether the hand touches (within the
clearance); this module says by how much it misses or reaches in, in metres, so that "every
grasp meets the leaf" can be measured rather than only stated: the largest clearance any
grasp the friction cone allows keeps over a slip plan's path
(``benchmarks/slip_door_clearance.py``).

Distances are to each hand mesh's convex hull (coal's GJK, EPA inside), which contains the
mesh: a hull distance is never more than the mesh's, and it is signed (negative: how deep
the hulls overlap). Poses in one frame (the arm's base frame, or the world's with a base at
its origin).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from execute.qp.collision_avoidance_limit import convex_hull
from slipkit.core.rotations import cross, rotations_about_axis, unit


def signed_distance(shape_a, oMa: pin.SE3, shape_b, oMb: pin.SE3) -> float:
    """Signed distance (m) between two convex coal shapes at these poses: positive apart,
    negative the depth of their overlap."""
    import coal

    request, result = coal.DistanceRequest(), coal.DistanceResult()
    request.enable_signed_distance = True
    return float(coal.distance(shape_a, coal.Transform3s(oMa.rotation, oMa.translation),
                               shape_b, coal.Transform3s(oMb.rotation, oMb.translation), request, result))


class HandClearance:
    """The hand's geometries (those of :class:`~execute.hand_contact.HandContact`) against the
    obstacles of its environment check, by signed distance."""

    def __init__(self, hand):
        objects = hand.model.geometryObjects
        self.hand = [(objects[i].name, objects[i].placement, convex_hull(objects[i].geometry)) for i in hand.hand]
        self.fixed = [(objects[j].name, placement, objects[j].geometry) for j, placement in hand.fixed
                      if j not in dict(hand.moving)]
        self.moving = [(objects[j].name, base_T_box, objects[j].geometry) for j, base_T_box in hand.moving]
        self.joint_T_tool_inverse = hand.joint_T_tool_inverse

    def nearest(self, base_p_tool: np.ndarray, base_R_tool: np.ndarray, k: int = 0) -> tuple[float, str, str]:
        """(signed distance m, hand geometry, obstacle) of the closest pair with the tool at this
        pose at sample ``k`` (moving obstacles placed there)."""
        base_T_joint = pin.SE3(base_R_tool, base_p_tool) * self.joint_T_tool_inverse
        obstacles = self.fixed + [(name, pin.SE3(base_T_box[k]), shape) for name, base_T_box, shape in self.moving]
        best = (np.inf, "", "")
        for hand_name, placement, hand_shape in self.hand:
            oMh = base_T_joint * placement
            for name, oMo, shape in obstacles:
                d = signed_distance(hand_shape, oMh, shape, oMo)
                if d < best[0]:
                    best = (d, hand_name, name)
        return best

    def along(self, positions: np.ndarray, base_R_turn: np.ndarray, base_R_tool0: np.ndarray,
              samples: np.ndarray) -> tuple[float, int, str, str]:
        """(least signed distance m, its sample, hand geometry, obstacle) with the tool at
        ``positions[k]`` (N, 3) turned by ``base_R_turn[k]`` (N, 3, 3) from ``base_R_tool0``, over ``samples``."""
        least = (np.inf, -1, "", "")
        for k in samples.tolist():
            d, hand_name, name = self.nearest(positions[k], base_R_turn[k] @ base_R_tool0, k)
            if d < least[0]:
                least = (d, k, hand_name, name)
        return least


def cone_grasp(handle_axis: np.ndarray, finger_axis: np.ndarray, handle_sign: float, finger_sign: float,
               offset: float, tilt: float) -> np.ndarray:
    """``base_R_tool`` of a slip grasp on the unit ``handle_axis``: tool x along ``handle_sign``
    times it, the finger travel (tool y) ``finger_sign`` times ``finger_axis`` (unit, across the
    handle) turned ``offset`` rad about the handle, z = x cross y; then tilted ``tilt`` rad about
    the closing axis (``R R_y(tilt)``: the handle stays on its axis, the approach leans along it;
    ``tilt = +-pi/2`` approaches along the handle axis). The finger travel, and so the pull's
    angle to it, does not depend on ``tilt``."""
    x = handle_sign * unit(handle_axis)
    y = finger_sign * (rotations_about_axis(unit(handle_axis), np.array([offset]))[0] @ unit(finger_axis))
    R = np.column_stack([x, y, cross(x, y)])
    c, s = np.cos(tilt), np.sin(tilt)
    return R @ np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
