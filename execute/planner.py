"""From a recognition result to a joint trajectory, for one strategy.

Read top to bottom, :func:`plan` does (docs/execution.md gives the formulas):

1. the task (:mod:`execute.task`): the tool-point path and the handle's turn;
2. the base placement: given, or searched (:mod:`execute.placement`);
3. the start, chosen for the whole path (:mod:`execute.start_search`);
4. the fine pass (:mod:`execute.fine_pass`): one QP (:mod:`execute.ik_qp`) per knot,
   knots spaced by task progress, PCHIP between them, refined where a sample
   misses, a QP per sample as the last resort; hard joint limits. Should the
   best start fail, the next ones are planned;
5. timing: time-optimal under the arm's joint velocity and acceleration
   limits, the demonstrated pace kept wherever it is feasible
   (:mod:`execute.timing`, TOPP-RA);
6. the grip-force profile (:mod:`execute.grip`);
7. the checks (:mod:`execute.checks`, one class per cause): the path and the
   strategy's orientation by forward kinematics at every sample (batched,
   :mod:`execute.kinematics`), the time scale, joint limits, speeds,
   accelerations (and jerk where documented), self-collision, the environment
   the constraint implies (:mod:`execute.environment`; also when choosing the
   start and the placement), grip; a failure says where and why
   (:mod:`execute.diagnose`); then the metrics (:mod:`execute.metrics`).

Should the plan from the best searched placement fail, the next placements
are planned (:func:`plan_searched`).

The strategy (:mod:`execute.strategies`) decides what the orientation does;
the per-arm :class:`~execute.planner_cache.PlannerCache` holds what is reused
between plans (pass one per thread to plan many tasks). Should no start hold
the handle, :mod:`execute.no_start` says why.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from execute.checks.constraint import ConstraintCheck
from execute.checks.environment import EnvironmentClearanceCheck
from execute.checks.grip import GripCheck
from execute.checks.joint_limits import JointLimitCheck
from execute.checks.pull_cone import PullConeCheck
from execute.checks.self_collision import SelfCollisionCheck
from execute.checks.slip_hand import SlipHandCheck
from execute.checks.timing import TimingCheck
from execute.constraint_check import checked_against_result
from execute.environment import Environment, environment_for
from execute.environment_check import EnvironmentCheck, stand_in_gripper
from execute.exceptions import ExecuteError
from execute.fine_pass import fine_pass
from execute.grip import grip_profile, task_mu, travel_departure
from execute.metrics import plan_metrics, slip_metrics, trajectory_limits
from execute.no_start import unreachable_start
from execute.placement import placements
from execute.planner_cache import PlannerCache
from execute.problem import Candidate, PlanProblem
from execute.pull_cone import planned_sweep
from execute.qp.collision_avoidance_limit import CollisionAvoidanceLimit
from execute.settings import PlanSettings
from execute.start_search import Start, choose_starts, hand_blocked
from execute.strategies import strategy_for, strategy_named
from execute.task import Task, base_task, task_from_result
from execute.time_scaling import time_scaling
from execute.trajectory import Trajectory
from slipkit.core.result import Result, as_result

__all__ = ["PlanSettings", "PlannerCache", "placement_attempts", "plan", "plan_searched", "plan_task",
           "strategy_named"]


def check_arguments(arm, settings, cache) -> None:
    """The project's own error for a library call with the wrong kind of argument."""
    from robots.arms import Arm

    if not isinstance(arm, Arm):
        raise ExecuteError(f"expected an arm from robots.arms.load_arm(NAME), got {type(arm).__name__} "
                           f"{str(arm)[:40]!r}", key="arm")
    if settings is not None and not isinstance(settings, PlanSettings):
        raise ExecuteError(f"expected PlanSettings, got {type(settings).__name__}", key="settings")
    if cache is not None and not isinstance(cache, PlannerCache):
        raise ExecuteError(f"expected a PlannerCache, got {type(cache).__name__}", key="cache")


# -- the plan -------------------------------------------------------------

def plan(result: Result | dict, arm, strategy: str, settings: PlanSettings | None = None,
         source: str = "result", cache: PlannerCache | None = None) -> Trajectory:
    """Plan ``strategy`` ("rigid", "slip" or "free") for ``result`` on ``arm``.

    Args:
        result: a recognition result (contract §3 with its ``demonstration``).
        arm: a ``robots.arms.Arm``.
        strategy: how the hand holds the handle (:mod:`execute.strategies`).
        settings: tolerances, timing, placement (:class:`PlanSettings`).
        source: the result's name, for messages.
        cache: the arm's :class:`PlannerCache`, to reuse between plans
            (one per thread); a new one by default.

    Always returns a :class:`Trajectory`; one the arm cannot follow has
    ``feasible`` False and ``failures`` saying where and why.
    """
    strategy_named(strategy)   # an unknown name refused before the result is read and the arm prepared
    result, settings, cache, task, environment = prepare(result, arm, settings, cache, source)
    if settings.world_T_base is not None:
        trajectory = plan_task(task, cache, strategy, settings.world_T_base, settings,
                               placement_report={"source": "given"}, environment=environment)
    else:
        trajectory = plan_searched(task, cache, strategy, settings, environment)
    return checked_against_result(trajectory, result, cache.arm, settings)


def prepare(result: Result | dict, arm, settings: PlanSettings | None, cache: PlannerCache | None,
            source: str) -> tuple[Result, PlanSettings, PlannerCache, Task, Environment | None]:
    """What planning one result needs, shared by :func:`plan` and ``execute.compare``: the
    checked arguments, the settings and cache (defaults where None), the typed result, its
    world-frame task and the environment it implies (None without ``settings.environment``)."""
    check_arguments(arm, settings, cache)
    settings = settings or PlanSettings()
    cache = cache or PlannerCache(arm)
    result = as_result(result, source)
    task = task_from_result(result, settings.rate_hz, settings.coordinate_range,
                            settings.duration, source=source, max_time_scale=settings.max_time_scale)
    environment = (environment_for(task, result, settings.environment_settings)
                   if settings.environment else None)
    return result, settings, cache, task, environment


def plan_searched(task: Task, cache: PlannerCache, strategy: str, settings: PlanSettings,
                  environment: Environment | None = None) -> Trajectory:
    """Plan ``task`` from searched placements (:func:`execute.placement.placements`), best first.

    Should the plan from one be infeasible, the next is planned, up to
    ``settings.placement_attempts``; the first feasible plan is returned, else
    the plan from the best placement. ``metrics.placement.plans`` says how
    many were planned.
    """
    ranked = placements(task, cache, [strategy], settings, environment)
    attempts = placement_attempts(task, strategy, settings, cache.arm, environment)
    first, trajectory, tried, placement_s = None, None, 0, 0.0
    while tried < attempts:
        started = time.perf_counter()
        placed = next(ranked, None)
        placement_s += time.perf_counter() - started
        if placed is None:
            break
        tried += 1
        trajectory = plan_task(task, cache, strategy, placed[0], settings, placement_s=placement_s,
                               placement_report=placed[1], environment=environment)
        first = first or trajectory
        if trajectory.feasible:
            break
    trajectory = trajectory if trajectory.feasible else first
    trajectory.metrics["placement"]["plans"] = tried
    trajectory.metrics["timing_s"]["placement_search"] = placement_s
    return trajectory


def plan_task(task: Task, cache: PlannerCache, strategy: str, world_T_base, settings: PlanSettings,
              placement_s: float = 0.0, placement_report: dict | None = None,
              environment: Environment | None = None) -> Trajectory:
    """Plan a :class:`~execute.task.Task` with the arm's base at ``world_T_base`` (steps 3-7).

    ``environment`` (world frame): the obstacles the plan must keep clear of;
    None: none.

    The best start's plan is returned when it is feasible; otherwise the next
    candidate starts are planned in turn (up to ``settings.fine_attempts``),
    and the first feasible plan, else the best start's, is returned.
    """
    started = time.perf_counter()
    contact = (EnvironmentCheck(cache.arm, environment, world_T_base)
               if environment is not None else None)
    problem = PlanProblem(task, base_task(task, world_T_base), world_T_base, strategy_for(strategy, task, settings),
                          cache, settings, contact)
    one_start = _slip_refused(task, strategy, settings)  # no other start could hold it
    rounds, fine_attempts = (1, 1) if one_start else (settings.start_rounds, settings.fine_attempts)
    starts, next_grasp = choose_starts(cache, task, problem.btask, problem.strategy, settings,
                                       contact=contact)
    start_s = time.perf_counter() - started
    if not starts:
        return unreachable_start(problem, time.perf_counter() - started, placement_s, placement_report)
    first, attempts = None, 0
    for round_ in range(rounds):
        if round_:  # every start so far failed: the next grasps
            began = time.perf_counter()
            starts, next_grasp = choose_starts(cache, task, problem.btask, problem.strategy, settings,
                                               next_grasp, contact=contact)
            start_s += time.perf_counter() - began
        for start in starts[:fine_attempts]:
            attempts += 1
            trajectory = _plan_from(problem, start, full_rate=attempts == 1)
            if trajectory.feasible:
                break
            first = first or trajectory
        else:
            continue
        break
    else:
        trajectory = first
    elapsed = time.perf_counter() - started
    timing = trajectory.metrics["timing_s"]
    timing.update({"start_search": start_s, "fine_passes_and_checks": elapsed - start_s,
                   "placement_search": placement_s})
    trajectory.metrics.update({"planning_time_s": elapsed, "placement": placement_report or {},
                               "start_attempts": attempts})
    return trajectory


def placement_attempts(task: Task, strategy: str, settings: PlanSettings, arm=None,
                       environment: Environment | None = None) -> int:
    """How many placements to plan from, best first, while the plan fails: ``settings.placement_attempts``;
    one for a slip plan that no slip grasp can hold, still or turning by the cone's schedule, to be
    shown and tried: no other placement or start could make it feasible. One as well, given the
    ``arm`` and the ``environment`` (world frame), for a slip plan whose hand, turned by the cone's
    schedule, meets an obstacle from every grasp the cone allows (:func:`execute.start_search.hand_blocked`:
    placed by the tool pose alone, wherever the base stands): every placement refuses it alike."""
    if _slip_refused(task, strategy, settings):
        return 1
    if arm is not None and environment is not None and strategy == "slip" and \
            hand_blocked(task, arm, strategy_for(strategy, task, settings), settings, environment):
        return 1
    return settings.placement_attempts


def _slip_refused(task: Task, strategy: str, settings: PlanSettings) -> bool:
    """A slip plan whose pull leaves the cone whatever the grasp (:func:`execute.pull_cone.planned_sweep`:
    a pull with a large part along the handle axis); False for the other strategies, which do not
    let the handle turn between the pads, and for the doors and cranks the bounded slip schedule holds."""
    if strategy != "slip":
        return False
    mu = task_mu(task, settings.grip)
    swept = planned_sweep(task, settings.grip, mu, settings.bounded_slip)
    return swept is not None and swept.best > math.atan(mu)


def _plan_from(problem: PlanProblem, start: Start, full_rate: bool = True) -> Trajectory:
    """The plan from one start: fine pass, timing, grip, checks, metrics (steps 4-7).

    Should the path fail only by touching the arm itself or the environment, it is tracked
    again with the collision rows (:mod:`execute.qp.collision_avoidance_limit`: it steers round);
    should that plan fail as well, the first one is returned, saying where and why.
    """
    with problem.ik.holding(start.tool_slip_axis):
        return _steered_if_touching(problem, start, full_rate)


def _steered_if_touching(problem: PlanProblem, start: Start, full_rate: bool) -> Trajectory:
    started = time.perf_counter()
    strategy, settings = problem.strategy, problem.settings
    targets = strategy.targets(strategy.turn(problem.btask), start.base_R_tool, problem.ik.tool_slip_axis)
    fine = fine_pass(problem, start.q, targets, full_rate)
    trajectory, touches = _judged(problem, start, targets, fine, started)
    if not touches or not settings.collision_avoidance:
        return trajectory
    began = time.perf_counter()
    avoidance = CollisionAvoidanceLimit(problem.arm, problem.contact)
    fine = fine_pass(problem, start.q, targets, full_rate, avoidance=avoidance)
    steered, _ = _judged(problem, start, targets, fine, began)
    report = {"steered": True, "steered_feasible": steered.feasible, "unsteered": trajectory.infeasible_reason,
              "steered_why": steered.infeasible_reason, "steering_s": time.perf_counter() - began}
    chosen = steered if steered.feasible else trajectory
    chosen.metrics["collision_avoidance"] = report
    return chosen


def _judged(problem: PlanProblem, start: Start, targets, fine, started: float):
    """(the Trajectory of ``fine`` timed, gripped and checked, whether touching the arm
    itself or the environment is all that fails: only then can steering round help)."""
    task, arm, world_T_base, settings = problem.task, problem.arm, problem.world_T_base, problem.settings
    strategy = problem.strategy
    tracked_s = time.perf_counter() - started
    timing = time_scaling(task.t, fine.Q, arm, settings.timing_margin)
    timed_s = time.perf_counter() - started
    world_R_base = world_T_base.rotation
    world_slip_axis = strategy.world_slip_axis(world_R_base, targets, problem.ik.tool_slip_axis)
    world_positions = fine.P @ world_R_base.T + world_T_base.translation
    grip_settings = replace(settings.grip, min_force_N=arm.limits.grip_min_N,
                            max_force_N=arm.limits.grip_continuous_N)
    held = task.base != "planar"    # a hinge or slide holds the handle on its path; a block follows the hand
    departure = (travel_departure(fine.P, problem.btask.positions, fine.R @ arm.tool_finger_axis)
                 if held else None)
    grip = grip_profile(strategy.name, timing.t, world_positions, task.mu_k, grip_settings,
                        slid=task.pads_slid, departure_m=departure)
    candidate = Candidate(problem, start, targets, fine, timing, grip)
    self_collision = SelfCollisionCheck(settings.collision_resolution_rad)
    environment = EnvironmentClearanceCheck(settings.collision_resolution_rad)
    contacts = self_collision.failures(candidate) + environment.failures(candidate)
    failures = sorted(contacts + [failure for check in (ConstraintCheck(), TimingCheck(), JointLimitCheck(),
                                                        GripCheck(), PullConeCheck(), SlipHandCheck())
                                   for failure in check.failures(candidate)],
                      key=lambda failure: failure.sample)
    checked_s = time.perf_counter() - started

    turn_axis = world_slip_axis if world_slip_axis is not None else task.handle_axis
    metrics = plan_metrics(candidate, world_R_base @ fine.R, turn_axis, self_collision.checks)
    if strategy.name == "slip":
        metrics["slip"] = slip_metrics(candidate)
    metrics["environment_checks"] = int(environment.checks)
    metrics["environment"] = (problem.contact.environment.describe()
                              if problem.contact is not None else None)
    metrics["timing_s"] = {"tracking": tracked_s, "timing": timed_s - tracked_s,
                           "checks": checked_s - timed_s}
    return Trajectory(
        robot=arm.name, urdf=arm.urdf, strategy=strategy.name, joint_names=list(arm.joint_names),
        t=timing.t, q=fine.Q, world_T_base=world_T_base, tool_frame=arm.tool_frame,
        frame_T_tool=arm.frame_T_tool,
        tool_slip_axis=np.array(start.tool_slip_axis) if world_slip_axis is not None else None,
        world_slip_axis=world_slip_axis, feasible=not failures, failures=failures,
        time_scale=timing.time_scale, grip_force_N=grip.force_N, metrics=metrics,
        tool_position_world=task.tool_position, base=task.base, interaction=task.interaction,
        qd=timing.qd if timing.retimed is not None else np.zeros_like(fine.Q),
        qdd=timing.qdd if timing.retimed is not None else np.zeros_like(fine.Q),
        limits=trajectory_limits(arm, settings), gripper=stand_in_gripper(arm, settings.environment_settings)),\
        bool(contacts) and len(contacts) == len(failures)
