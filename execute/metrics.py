"""What a plan achieved and cost (trajectory key ``metrics``; units in the keys)."""

from __future__ import annotations

import math

import numpy as np

from execute.checks.pull_cone import plan_cone, turn_in_hand
from execute.checks.slip_hand import slip_axis_turn
from execute.problem import Candidate
from execute.start_search import joint_margin
from execute.time_scaling import jerk
from slipkit.core.rotations import perpendicular


def plan_metrics(candidate: Candidate, world_R_tool: np.ndarray, turn_axis, self_collision_checks: int) -> dict:
    """The metrics of ``candidate``: errors, hand turn (``world_R_tool`` (N, 3, 3)
    about ``turn_axis``, world frame), joint path, peak speeds, timing, grip."""
    problem, fine, timing = candidate.problem, candidate.fine, candidate.timing
    settings, arm = problem.settings, problem.arm
    total_turn, twist = hand_turn(world_R_tool, turn_axis)
    manipulability = fine.tracked.manipulability()
    retimed = timing.retimed
    jerk_limits = arm.jerk_limits
    joint_jerk = jerk(timing.t, timing.qdd) if retimed is not None else np.zeros((0, arm.nq))
    return {
        "position_error_max_mm": float(fine.position_error.max() * 1e3),
        "orientation_rule_error_max_deg": float(math.degrees(fine.orientation_error.max())),
        "position_tolerance_mm": settings.position_tol * 1e3,
        "orientation_tolerance_deg": settings.orientation_tol_deg,
        "hand_turn_deg": float(math.degrees(total_turn)),
        "hand_turn_about_handle_axis_deg": None if twist is None else float(math.degrees(twist)),
        "joint_path_length_rad": float(np.abs(np.diff(fine.Q, axis=0)).sum()),
        "peak_speed_fraction": (float(np.max(np.abs(retimed.qd) / arm.velocity_limits))
                                if retimed is not None else 0.0),
        "peak_acceleration_fraction": (float(np.max(np.abs(retimed.qdd) / arm.acceleration_limits))
                                       if retimed is not None else 0.0),
        "peak_jerk_fraction": (float(np.max(np.abs(joint_jerk) / jerk_limits))
                               if jerk_limits is not None and len(joint_jerk) else None),
        "peak_speed_fraction_demonstrated_timing": timing.required_scale,
        "joint_limit_margin_min_rad": float(joint_margin(arm, fine.Q).min()),
        "manipulability_min": float(manipulability.min()),
        "self_collision_checks": int(self_collision_checks),
        "qp_steps": int(fine.qp_steps),
        "knots": int(len(fine.knots)),
        "grip_force_N": candidate.grip.summary(),
        "time_scale": timing.time_scale,
        "timing": {"method": retimed.method if retimed is not None else "none",
                   "duration_s": float(timing.t[-1]),
                   "demonstrated_duration_s": float(problem.task.t[-1]),
                   "uniform_scaling_duration_s": (retimed.uniform_scaling_duration_s
                                                  if retimed is not None else float(timing.t[-1])),
                   "demonstrated_pace_kept_fraction": (retimed.kept_fraction
                                                       if retimed is not None else 1.0),
                   "margin": settings.timing_margin},
        "start_search_coarse_ok": candidate.start.coarse_ok,
        "grasp": grasp_metrics(candidate.start.tool_slip_axis, arm.tool_slip_axis),
    }


def grasp_metrics(tool_handle_axis, tool_nominal_axis) -> dict:
    """How the pads hold the handle (trajectory key ``metrics.grasp``), for every strategy:
    ``tool_handle_axis`` the handle's axis in the tool frame (unit), and ``handle_tilt_deg``
    its angle from the tool's own handle axis (``robots.arms.Arm.tool_slip_axis``, the
    Panda's x). The grasp family (:func:`execute.start_search.grasp_family`) tilts the hand
    about the closing axis by 0, 30 or 60 deg: flat pads hold a cylinder along a line at any
    such tilt, so a tool x 30 deg off a door's hinge is a grasp chosen, not a miss."""
    axis = np.asarray(tool_handle_axis, float)
    nominal = np.asarray(tool_nominal_axis, float)
    return {"tool_handle_axis": axis.tolist(),
            "handle_tilt_deg": float(np.degrees(np.arccos(np.clip(axis @ nominal, -1.0, 1.0))))}


def slip_metrics(candidate: Candidate) -> dict | None:
    """What a slip plan did with the handle (trajectory key ``metrics.slip``; None for rigid and free):
    ``hand_turn_deg`` the range of the hand's turn about the slip axis (unwrapped: a crank's hand
    turning 330 deg and back to its start turns 330); ``slip_in_fingers_deg`` the range of the
    handle's turn in the fingers (ranges, not sums: the fine pass's sub-degree tracking adds up
    along a path, its range does not); ``bounded_by_cone``
    whether the hand turns by the slip schedule (:mod:`execute.slip_schedule`: no still hand holds
    the pull) rather than keeping still; ``cone_half_width_deg`` the schedule's ``alpha`` (None
    for a still hand); ``pull_sweep_deg`` how far the pull's line turns (0: the handle never turns)."""
    strategy = candidate.problem.strategy
    if strategy.name != "slip":
        return None
    schedule = strategy.schedule
    return {"hand_turn_deg": float(np.degrees(np.ptp(slip_axis_turn(candidate)[0]))),
            "slip_in_fingers_deg": float(np.degrees(np.ptp(turn_in_hand(candidate)))),
            "bounded_by_cone": schedule is not None,
            "cone_half_width_deg": None if schedule is None else float(math.degrees(schedule.alpha)),
            "pull_sweep_deg": float(math.degrees(plan_cone(candidate).sweep))}


def trajectory_limits(arm, settings) -> dict:
    """The limits the trajectory was timed and checked with (trajectory key ``limits``)."""
    return {"position_lower": arm.lower_limits, "position_upper": arm.upper_limits,
            "velocity": arm.velocity_limits, "acceleration": arm.acceleration_limits,
            "jerk": arm.jerk_limits, "timing_margin": settings.timing_margin,
            "grip_force_N": arm.limits.as_dict()["grip_force_N"],
            "source": f"URDF (position, velocity); {arm.limits.source}"}


def hand_turn(R_tool: np.ndarray, axis: np.ndarray | None):
    """(how far the hand turns: the angle it travels, summed sample to sample, rad;
    signed turn about ``axis`` at the end, rad).

    Summed, not measured from the start: a hand that turns a crank a full
    circle has turned 360 degrees, though it ends where it began.
    """
    step = np.einsum("nij,nij->n", R_tool[1:], R_tool[:-1])  # trace(R_k R_{k-1}^T)
    total = float(np.arccos(np.clip((step - 1) / 2, -1, 1)).sum())
    relative = R_tool @ R_tool[0].T
    if axis is None:
        return total, None
    # Twist about the axis: the rotation of a vector perpendicular to it.
    u = perpendicular(axis)
    moved = relative @ u
    moved_perp = moved - np.outer(moved @ axis, axis)
    twist = np.arctan2(np.cross(u, moved_perp) @ axis, moved_perp @ u)
    return total, float(np.unwrap(twist)[-1])
