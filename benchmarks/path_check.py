"""The planning benchmark's independent check, one for both planners (benchmarks/planning.py).

A joint path is judged on a model built afresh by ``example_robot_data.load``,
with coal calls of its own (not the planner's GeometryModel or margins).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin


class FreshModel:
    """The arm built afresh for the check: ``example_robot_data.load`` again (its own model,
    collision model with the SRDF's pairs, data), not the planner's reduced model."""

    def __init__(self, arm):
        import example_robot_data

        robot = example_robot_data.load(arm.name)
        self.model, self.collision_model = robot.model, robot.collision_model
        self.data, self.geometry_data = self.model.createData(), self.collision_model.createData()
        self.q_full = np.array(robot.q0, dtype=float)
        for joint, value in zip(arm.spec.locked_joints, arm.spec.locked_values):
            self.q_full[self.model.joints[self.model.getJointId(joint)].idx_q] = value
        self.index = [self.model.joints[self.model.getJointId(n)].idx_q for n in arm.joint_names]
        self.tool = self.model.getFrameId(arm.tool_frame)
        self.frame_T_tool = arm.frame_T_tool

    def configuration(self, q):
        q_full = self.q_full.copy()
        q_full[self.index] = q
        return q_full


@dataclass(frozen=True)
class Goal:
    """What a joint path must meet: the base-frame task, the strategy's name, its targets (``R_targets``
    (N, 3, 3) for rigid; for slip ``slip_axis``: (the base slip axis, the tool's axis kept along it))."""
    btask: object
    strategy: str
    R_targets: object
    slip_axis: object


def check(arm, fresh: FreshModel, Q, t, goal: Goal, environment, world_T_base):
    """None when the joint path meets ``goal`` (2 mm, 1 deg), limits, speeds, accelerations, and touches neither
    the arm itself nor the environment (coal distances > 0 from every collision geometry of the fresh model to
    every obstacle); else what it misses."""
    import coal

    model, data = fresh.model, fresh.data
    request = coal.DistanceRequest()
    boxes = [(o, o.shape()) for o in environment.obstacles] if environment is not None else []
    for k, q in enumerate(Q):
        q_full = fresh.configuration(q)
        pin.framesForwardKinematics(model, data, q_full)
        placement = data.oMf[fresh.tool] * fresh.frame_T_tool
        if np.linalg.norm(placement.translation - goal.btask.positions[k]) > 2e-3:
            return f"position at sample {k}"
        R = placement.rotation
        if goal.strategy == "rigid" and np.linalg.norm(pin.log3(goal.R_targets[k].T @ R)) > math.radians(1):
            return f"orientation at sample {k}"
        slip_axis = goal.slip_axis
        if goal.strategy == "slip" and math.acos(min(1.0, abs(float((R @ slip_axis[1]) @ slip_axis[0])))) > math.radians(1):
            return f"slip axis at sample {k}"
        if pin.computeCollisions(model, data, fresh.collision_model, fresh.geometry_data, q_full, True):
            return f"self-collision at sample {k}"
        if not boxes:
            continue
        pin.updateGeometryPlacements(model, data, fresh.collision_model, fresh.geometry_data, q_full)
        for i, geometry in enumerate(fresh.collision_model.geometryObjects):
            world_T_geometry = world_T_base * fresh.geometry_data.oMg[i]
            pose = coal.Transform3s(world_T_geometry.rotation, world_T_geometry.translation)
            for obstacle, box in boxes:
                box_T = obstacle.at(k)
                distance = coal.distance(geometry.geometry, pose, box,
                                         coal.Transform3s(box_T[:3, :3], box_T[:3, 3]), request,
                                         coal.DistanceResult())
                if distance <= 0:
                    return f"{geometry.name} in the {obstacle.name} at sample {k}"
    if np.any(Q < arm.lower_limits - 1e-9) or np.any(Q > arm.upper_limits + 1e-9):
        return "position limit"
    h = np.diff(t)
    velocity = np.diff(Q, axis=0) / h[:, None]
    if np.any(np.abs(velocity) > arm.velocity_limits * (1 + 1e-6)):
        return "velocity limit"
    acceleration = 2 * np.diff(velocity, axis=0) / (h[1:] + h[:-1])[:, None]
    if np.any(np.abs(acceleration) > arm.acceleration_limits * (1 + 1e-6)):
        return "acceleration limit"
    return None
