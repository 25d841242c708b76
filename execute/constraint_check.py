"""The last check before a plan is called feasible: does the written trajectory
keep the tool on the constraint of its result?

The planner checks its joint path against the task path it made from the
result (:mod:`execute.task`). A fault in that step (a result whose axes
disagree, a range mapped wrong) would pass those checks unseen. Here the
tool positions come from forward kinematics of the trajectory as written
(its ``q``, ``base_placement`` and ``tool``), and their distance from the
circle, line or plane comes from the result's own parameters
(:func:`constraint_distance`), sharing nothing with the task path (nor with
:mod:`slipkit.core.constraints`, which made it). For slip, the tool's slip axis must also stay parallel to the
result's ``slip_axis``.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from execute.trajectory import Failure
from slipkit.core.result import Result, as_result
from slipkit.core.rotations import unit

#: Rounding between the planner's check and this one (m): both use the same
#: tolerance, and this one must not fail a path the planner passed by a hair.
SLACK_M = 1e-6


def world_tool_poses(trajectory, model) -> tuple[np.ndarray, np.ndarray]:
    """World tool positions (N, 3) and rotations (N, 3, 3) of ``trajectory``
    (a :class:`~execute.trajectory.Trajectory`) on the Pinocchio ``model``."""
    data = model.createData()
    frame = model.getFrameId(trajectory.tool_frame)
    index = [model.joints[model.getJointId(name)].idx_q for name in trajectory.joint_names]
    q_full = pin.neutral(model)
    positions, rotations = [], []
    for q in np.asarray(trajectory.q):
        q_full[index] = q
        pin.framesForwardKinematics(model, data, q_full)
        world_T_tool = trajectory.world_T_base * data.oMf[frame] * trajectory.frame_T_tool
        positions.append(world_T_tool.translation.copy())
        rotations.append(world_T_tool.rotation.copy())
    return np.array(positions), np.array(rotations)


def constraint_distance(result: Result | dict, world_points: np.ndarray) -> np.ndarray:
    """(N,) distance (m) of each of ``world_points`` (N, 3) from the constraint
    of ``result``: the circle (axial), the line (prismatic) or the plane
    (planar) its parameters describe. Independent of how a planner turned the
    result into a path."""
    result = as_result(result)
    constraint = result.constraint
    points = np.asarray(world_points, dtype=float).reshape(-1, 3)
    if result.base == "axial":
        axis = unit(constraint.axis)
        offset = points - np.asarray(constraint.center, float)
        along = offset @ axis
        radial = np.linalg.norm(offset - np.outer(along, axis), axis=1)
        return np.hypot(along, radial - float(constraint.radius))
    if result.base == "prismatic":
        direction = unit(constraint.direction)
        offset = points - np.asarray(constraint.origin, float)
        return np.linalg.norm(offset - np.outer(offset @ direction, direction), axis=1)
    normal = unit(constraint.normal)
    return np.abs((points - np.asarray(constraint.origin, float)) @ normal)


def constraint_failures(trajectory, result: Result | dict, model, position_tol_m: float,
                        orientation_tol_deg: float) -> list[Failure]:
    """The first sample where the tool leaves the result's constraint by more than
    ``position_tol_m``, and (slip) where its slip axis turns from the result's by
    more than ``orientation_tol_deg``; empty when it keeps to both."""
    result = as_result(result)
    positions, rotations = world_tool_poses(trajectory, model)
    failures = []
    distance = constraint_distance(result, positions)
    off = np.flatnonzero(distance > position_tol_m + SLACK_M)
    if len(off):
        k = int(off[0])
        failures.append(Failure(k, float(trajectory.t[k]), f"sample {k}",
                                f"the tool leaves the recognized {result.base} constraint by "
                                f"{distance[k] * 1e3:.1f} mm (tolerance {position_tol_m * 1e3:.1f} mm; "
                                "checked by forward kinematics against the result's parameters)",
                                position_error_mm=float(distance[k] * 1e3)))
    if trajectory.strategy == "slip" and trajectory.tool_slip_axis is not None \
            and result.slip_axis is not None:
        axis = np.asarray(result.slip_axis, float)
        axis = axis / np.linalg.norm(axis)
        tool_axis = rotations @ np.asarray(trajectory.tool_slip_axis, float)
        angle = np.arccos(np.clip(np.abs(tool_axis @ axis) / np.linalg.norm(tool_axis, axis=1), -1.0, 1.0))
        off = np.flatnonzero(angle > math.radians(orientation_tol_deg) + 1e-9)
        if len(off):
            k = int(off[0])
            failures.append(Failure(k, float(trajectory.t[k]), f"sample {k}",
                                    f"the tool's slip axis turns {math.degrees(angle[k]):.2f} deg from the "
                                    f"recognized slip axis (tolerance {orientation_tol_deg:g} deg)",
                                    orientation_error_deg=float(math.degrees(angle[k]))))
    return failures


def checked_against_result(trajectory, result: Result | dict, arm, settings):
    """``trajectory``, made infeasible (with the failure said) when a feasible one
    leaves its result's constraint (:func:`constraint_failures`)."""
    if not trajectory.feasible:
        return trajectory
    failures = constraint_failures(trajectory, result, arm.model, settings.position_tol,
                                   settings.orientation_tol_deg)
    if failures:
        trajectory.feasible = False
        trajectory.failures = sorted(trajectory.failures + failures, key=lambda failure: failure.sample)
    return trajectory
