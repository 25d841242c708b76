"""The plan when no start holds the handle: infeasible, with the reason.

The reason, in the order that explains most: the start out of the arm's
reach; every grasp IK reaches against the environment or in self-collision
(a slip hand on a turning handle, still or turned by the friction cone's schedule: every
grasp the cone allows meeting an obstacle on the way, named where the grasp that stays clear
longest first meets it); otherwise no configuration within the joint limits.
"""

from __future__ import annotations

import numpy as np

from execute.environment_check import stand_in_gripper
from execute.hand_contact import HAND_SWEEPS, HandContact
from execute.metrics import trajectory_limits
from execute.problem import PlanProblem
from execute.start_search import (
    grasp_orientations,
    handle_axis_candidates,
    strategy_grasps,
    swept_against_obstacles,
)
from execute.trajectory import Failure, Trajectory


def start_blocker(problem: PlanProblem) -> tuple[str, int] | None:
    """(why, the sample it names) the grasps that IK reaches at the start were all refused, or
    None if none reached."""
    cache, btask, arm = problem.cache, problem.btask, problem.arm
    Q_lib, P_lib, _ = cache.seed_library()
    hint = btask.positions[0] - arm.shoulder_position
    hint /= np.linalg.norm(hint) + 1e-12
    seeds = np.argsort(np.linalg.norm(P_lib - btask.positions[0], axis=1))[:2]
    if swept_against_obstacles(problem.task, problem.strategy, problem.settings):  # only the cone's grasps are tried
        return _swept_hand_blocker(problem, hint)
    for R0 in grasp_orientations(handle_axis_candidates(problem.task, btask), hint):
        for seed in seeds:
            q, converged = problem.ik.solve_pose(Q_lib[seed], btask.positions[0], R0)
            if not converged:
                continue
            pair = problem.contact.contact(q, 0) if problem.contact is not None else None
            if pair is not None:
                return f"every grasp that holds the handle puts {pair[0]} against the {pair[1]}", 0
            if cache.self_collision.in_collision(q):
                first, second = cache.self_collision.colliding_pair(q)
                return f"every grasp that holds the handle is in self-collision ({first} and {second})", 0
    return None


def _swept_hand_blocker(problem: PlanProblem, hint: np.ndarray) -> tuple[str, int] | None:
    """Why no grasp of a slip plan on a turning handle was tried: each one the friction cone allows
    has its hand, still or turned by the cone's schedule, meet an obstacle on the way
    (:class:`execute.hand_contact.HandSweeps`); the sample named is where the grasp that stays
    clear longest first meets it."""
    if problem.contact is None:
        return None
    btask, strategy = problem.btask, problem.strategy
    grasps = strategy_grasps(problem.task, btask, strategy, problem.settings, problem.arm, hint,
                             problem.ik.tool_slip_axis)
    hand = HandContact(problem.contact)
    touches = [HAND_SWEEPS.touching(problem.task, btask, hand, strategy, R0) for R0, _ in grasps]
    if not grasps or any(touch is None for touch in touches):
        return None
    k, (link, obstacle) = max(touches, key=lambda touch: touch[0])   # the grasp that gets furthest
    why = (f"every grasp that keeps the pull on the turning handle within the friction cone puts {link} "
           f"against the {obstacle}")
    if k == 0:
        return why, 0
    how = "as the slip schedule turns the hand" if strategy.hand_turns else f"as the {obstacle} turns past the still hand"
    return f"{why} {how}: the one that stays clear longest meets it", k


def unreachable_start(problem: PlanProblem, elapsed: float, placement_s: float,
                      placement_report: dict | None) -> Trajectory:
    """The infeasible trajectory (the arm held at its reference) when no start was found.

    Its ``limits`` are the arm's and the settings' that a plan from this start would have been
    timed and checked with (nothing was timed: ``qd`` and ``qdd`` are left out), so that
    every trajectory says the limits and grip range its arm has."""
    task, arm, btask = problem.task, problem.arm, problem.btask
    distance = float(np.linalg.norm(btask.positions[0] - arm.shoulder_position))
    why, k = ((f"out of reach ({distance:.3f} m from the shoulder, reach {arm.reach_m:.3f} m)", 0)
              if distance > 0.97 * arm.reach_m else start_blocker(problem)
              or ("no joint configuration holds the handle at the start within the joint limits", 0))
    n = task.samples
    metrics = {"planning_time_s": elapsed,
               "timing_s": {"start_search": elapsed, "tracking": 0.0, "checks": 0.0,
                            "placement_search": placement_s},
               "placement": placement_report or {}, "time_scale": 1.0}
    return Trajectory(
        robot=arm.name, urdf=arm.urdf, strategy=problem.strategy.name, joint_names=list(arm.joint_names),
        t=task.t.copy(), q=np.tile(arm.q_reference, (n, 1)), world_T_base=problem.world_T_base,
        tool_frame=arm.tool_frame, frame_T_tool=arm.frame_T_tool,
        tool_slip_axis=np.array(arm.tool_slip_axis) if problem.strategy.name == "slip" else None,
        world_slip_axis=None, feasible=False, failures=[Failure(k, float(task.t[k]), task.describe_sample(k), why)],
        time_scale=1.0, grip_force_N=np.zeros(n), metrics=metrics, tool_position_world=task.tool_position,
        base=task.base, interaction=task.interaction, limits=trajectory_limits(arm, problem.settings),
        gripper=stand_in_gripper(arm, problem.settings.environment_settings))
