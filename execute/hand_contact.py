"""The hand against the obstacles, placed by the tool pose alone: a grasp whose hand would touch
needs no IK to be turned down, and a slip hand, still or turned by the friction cone's schedule
(:mod:`execute.slip_schedule`), meets a moving door leaf or crank arm wherever the base stands:
its pose is the grasp's on the handle, which only the obstacle's motion changes.

Poses in the arm's base frame; the obstacles are those of an
:class:`execute.environment_check.EnvironmentCheck`.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from execute.environment_check import EnvironmentCheck
from execute.task import BaseTask, Task, base_task


class HandContact:
    """The geometries the arm's last joint carries (the hand, its fingers, a stand-in
    gripper) against the obstacles of ``contact`` (an
    :class:`execute.environment_check.EnvironmentCheck`; moving ones at the sample asked):
    placed by the tool pose alone, so a grasp whose hand would touch needs no IK to be
    turned down."""

    def __init__(self, contact):
        arm = contact.arm
        tool = arm.model.frames[arm.tool_frame_id]
        self.joint_T_tool_inverse = tool.placement.inverse()
        self.model, self.data = contact.geometry_model, contact.geometry_data
        geometries = self.model.geometryObjects
        self.hand = [i for i, g in enumerate(geometries) if g.parentJoint == tool.parentJoint]
        self.pairs = [k for k, pair in enumerate(self.model.collisionPairs) if pair.first in self.hand]
        self.fixed = [(j, geometries[j].placement) for j in contact.obstacle_ids]
        self.moving = contact.moving
        self.arm, self.environment = arm, contact.environment

    def touching(self, base_p_tool: np.ndarray, base_R_tool: np.ndarray, k: int = 0) -> tuple[str, str] | None:
        """The first (hand geometry, obstacle) pair within the clearance with the tool at this pose
        (base frame) at sample ``k``, or None."""
        base_T_joint = pin.SE3(base_R_tool, base_p_tool) * self.joint_T_tool_inverse
        for i in self.hand:
            self.data.oMg[i] = base_T_joint * self.model.geometryObjects[i].placement
        for j, base_T_obstacle in self.fixed:
            self.data.oMg[j] = base_T_obstacle
        for j, base_T_box in self.moving:
            self.data.oMg[j] = pin.SE3(base_T_box[k])
        geometries = self.model.geometryObjects
        for index in self.pairs:
            if pin.computeCollision(self.model, self.data, index):
                pair = self.model.collisionPairs[index]
                return geometries[pair.first].name, geometries[pair.second].name
        return None

    def touches(self, base_p_tool: np.ndarray, base_R_tool: np.ndarray) -> bool:
        """Whether the hand, with the tool at this pose (base frame), is within the clearance of an obstacle."""
        return self.touching(base_p_tool, base_R_tool) is not None

    def touching_along(self, btask: BaseTask, base_R_turn: np.ndarray, base_R_tool0: np.ndarray):
        """(sample, pair) where the hand, turned by ``base_R_turn`` (N, 3, 3) from ``base_R_tool0``
        along the task's path, first comes within the clearance of an obstacle, or None; every
        tenth sample and the last (a door leaf moves under 1 cm in between at the benchmark's pace)."""
        samples = np.unique(np.r_[np.arange(0, len(btask.positions), 10), len(btask.positions) - 1])
        for k in samples.tolist():
            pair = self.touching(btask.positions[k], base_R_turn[k] @ base_R_tool0, k)
            if pair is not None:
                return k, pair
        return None


class HandSweeps:
    """Which grasps' hands meet an obstacle as a slip schedule turns them (:meth:`HandContact.touching_along`),
    kept per task: the hand's pose against a moving door leaf does not depend on where the base
    stands, and the placement search asks the same grasps from every placement. Keyed by the
    grasp's world rotation (rounded); holds the answers for the last (task, arm, environment,
    turn) only, compared by identity (tasks, environments and slip schedules are not changed
    once made)."""

    def __init__(self):
        self.key, self.answers, self.blocked = None, {}, None

    def _for(self, task: Task, arm, environment, strategy) -> None:
        key = (task, arm, environment, strategy.schedule)
        if self.key is None or any(a is not b for a, b in zip(self.key, key)):
            self.key, self.answers, self.blocked = key, {}, None

    def touching(self, task: Task, btask: BaseTask, hand: HandContact, strategy, base_R_tool0: np.ndarray):
        """:meth:`HandContact.touching_along` of this grasp turned by ``strategy.turn(btask)`` (an
        :mod:`execute.strategies` slip strategy: its hand turns by its ``schedule``, or keeps still
        where its ``turn`` is None), once per task."""
        self._for(task, hand.arm, hand.environment, strategy)
        key = np.round(btask.base_R_world.T @ base_R_tool0, 6).tobytes()
        if key not in self.answers:
            turn = strategy.turn(btask)
            if turn is None:
                turn = np.broadcast_to(np.eye(3), (len(btask.positions), 3, 3))
            self.answers[key] = hand.touching_along(btask, turn, base_R_tool0)
        return self.answers[key]

    def every_grasp_blocked(self, task: Task, arm, environment, grasps_of, strategy) -> bool:
        """Whether every grasp ``grasps_of(btask)`` lists (``[(base_R_tool, axis)]``) has its hand meet
        an obstacle of ``environment`` (world frame) at the start or as ``strategy.turn(btask)``
        turns it, seen from a base at the world's origin; once per task."""
        self._for(task, arm, environment, strategy)
        if self.blocked is None:
            btask = base_task(task, pin.SE3.Identity())
            hand = HandContact(EnvironmentCheck(arm, environment, pin.SE3.Identity()))
            self.blocked = all(hand.touches(btask.positions[0], R0)
                               or self.touching(task, btask, hand, strategy, R0) is not None
                               for R0, _ in grasps_of(btask))
        return self.blocked


HAND_SWEEPS = HandSweeps()
