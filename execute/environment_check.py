"""An arm's joint path against the environment's obstacles (coal through a Pinocchio GeometryModel).

One ``GeometryModel`` holds the arm's collision geometries, a stand-in for a
gripper its URDF lacks (:mod:`robots.grippers`: a cylinder and the fingers the
rollout squeezes with), and the obstacles; its
collision pairs are every arm geometry against every obstacle, each with the
settings' ``clearance_m`` as coal's security margin (a pair closer than that
counts as a contact). Fixed obstacles are placed once (in the arm's base
frame); moving ones are placed at each checked sample.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from execute.checked_samples import checked_samples
from execute.environment import Environment
from robots.grippers import StandInGripper, stand_in_geometry_objects

#: Name of the modelled gripper geometry, for arms whose URDF has none.
GRIPPER_GEOMETRY = "slipkit_gripper"


def stand_in_gripper(arm, settings) -> dict | None:
    """The cylinder that stands in for a gripper ``arm``'s URDF lacks (trajectory key ``gripper``).

    In the tool frame: along the approach axis (z), from the flange ``length_m`` behind
    the held point to ``tip_clearance_m`` short of it, radius ``radius_m`` (m; the
    :class:`~execute.environment.EnvironmentSettings` ``settings``). None where the URDF
    has the gripper, or the held point is too close to the flange for one.
    """
    length, tip = arm.spec.tool_offset_m, settings.gripper_tip_clearance_m
    if arm.spec.gripper_in_urdf or length <= tip:
        return None
    return StandInGripper(length, settings.gripper_radius_m, tip).to_dict()


class EnvironmentCheck:
    """Contacts between ``arm`` (base at ``world_T_base``) and ``environment``."""

    def __init__(self, arm, environment: Environment, world_T_base):

        self.arm, self.environment = arm, environment
        settings = environment.settings
        model = arm.model
        self.geometry_model = pin.GeometryModel()
        for geometry in arm.collision_model.geometryObjects:
            self.geometry_model.addGeometryObject(geometry)
        gripper = stand_in_gripper(arm, settings)
        if gripper is not None:
            tool = model.frames[arm.tool_frame_id]
            for geometry in stand_in_geometry_objects(gripper, tool.parentJoint, tool.placement, GRIPPER_GEOMETRY):
                self.geometry_model.addGeometryObject(geometry)
        arm_count = self.geometry_model.ngeoms
        base_T_world = world_T_base.inverse().homogeneous
        self.obstacle_ids, self.moving = [], []
        for obstacle in environment.obstacles:
            placement = pin.SE3(base_T_world @ obstacle.at(0))
            index = self.geometry_model.addGeometryObject(
                pin.GeometryObject(obstacle.name, 0, placement, obstacle.shape()))
            self.obstacle_ids.append(index)
            if obstacle.moving:
                self.moving.append((index, base_T_world @ obstacle.world_T_box))
        for i in range(arm_count):
            for j in self.obstacle_ids:
                self.geometry_model.addCollisionPair(pin.CollisionPair(i, j))
        self.data = model.createData()
        self.geometry_data = self.geometry_model.createData()
        # every pair (arm geometry i < obstacle j) at the clearance, in one call
        ngeoms = self.geometry_model.ngeoms
        self.geometry_data.setSecurityMargins(self.geometry_model, np.full((ngeoms, ngeoms), settings.clearance_m),
                                              True, False)

    def _place(self, q, k: int) -> None:
        pin.updateGeometryPlacements(self.arm.model, self.data, self.geometry_model,
                                     self.geometry_data, q)
        for index, base_T_box in self.moving:
            self.geometry_data.oMg[index] = pin.SE3(base_T_box[k])

    def in_contact(self, q: np.ndarray, k: int) -> bool:
        """Whether ``q`` at sample ``k`` brings some arm geometry within the clearance of an obstacle."""
        self._place(q, k)
        return bool(pin.computeCollisions(self.geometry_model, self.geometry_data, True))

    def contact(self, q: np.ndarray, k: int) -> tuple[str, str] | None:
        """The first (arm geometry, obstacle) pair in contact at sample ``k``, or None."""
        self._place(q, k)
        pin.computeCollisions(self.geometry_model, self.geometry_data, False)
        geometries = self.geometry_model.geometryObjects
        for pair, result in zip(self.geometry_model.collisionPairs,
                                self.geometry_data.collisionResults):
            if result.isCollision():
                return geometries[pair.first].name, geometries[pair.second].name
        return None

    def first_along(self, Q: np.ndarray, resolution: float, step_m: float = 0.01,
                    indices: list[int] | None = None):
        """(sample, pair, checks) of the first contact along ``Q``, or (None, None, checks).

        Checked at the first and last samples and wherever some joint moved
        ``resolution`` (rad) or a moving obstacle ``step_m`` (m) since the last
        check (``indices``: those samples, when known).
        """
        if indices is None:
            moved = [np.asarray(base_T[:, :3, 3]) for _, base_T in self.moving]
            indices = checked_samples(Q, resolution, moved, step_m)
        for k in indices:
            if self.in_contact(Q[k], k):
                return int(k), self.contact(Q[k], k), len(indices)
        return None, None, len(indices)
