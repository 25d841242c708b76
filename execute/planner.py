"""From a recognition result to a joint trajectory, for one strategy.

Read top to bottom, :func:`plan` does (docs/execution.md gives the formulas):

1. the task (:mod:`execute.task`): the tool-point path and the handle's turn;
2. the base placement: given, or searched (:mod:`execute.placement`);
3. the start, chosen for the whole path (:mod:`execute.start_search`);
4. the fine pass (:func:`fine_pass`): one QP (:mod:`execute.ik_qp`) per knot,
   knots spaced by task progress, PCHIP between them, refined where a sample
   misses, a QP per sample as the last resort; hard joint limits. Should the
   best start fail, the next ones are planned;
5. time scaling: when the demonstrated timing asks more joint speed than the
   arm has, the times are stretched by the smallest factor that fits;
6. the checks (:func:`_failures`): forward kinematics at every sample (path,
   orientation rule; batched, :mod:`execute.kinematics`), limits, speeds,
   self-collision, grip; a failure says where and why (:mod:`execute.diagnose`);
7. the grip-force profile (:mod:`execute.grip`) and the metrics.

The strategy (:mod:`execute.strategies`) decides what the orientation does;
the per-arm :class:`~execute.workspace.Workspace` holds what is reused
between plans (pass one per thread to plan many tasks).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from execute.constraint_check import checked_against_result
from execute.diagnose import explain
from execute.exceptions import ExecuteError
from execute.grip import grip_profile
from execute.ik_qp import Tracked
from execute.knots import interpolate, knot_indices, refine
from execute.options import PlanOptions
from execute.placement import search_placement
from execute.start_search import Start, choose_starts, joint_margin, task_progress
from execute.strategies import BY_NAME, Strategy
from execute.task import BaseTask, Task, base_task, task_from_result
from execute.trajectory import Failure, Trajectory
from execute.workspace import Workspace
from slipkit.core.rotations import perpendicular

__all__ = ["PlanOptions", "Workspace", "plan", "plan_task", "fine_pass", "hand_turn", "strategy_named"]


def strategy_named(name: str) -> Strategy:
    """The :mod:`execute.strategies` object for ``"rigid"``, ``"slip"`` or ``"free"``."""
    if name not in BY_NAME:
        raise ExecuteError(f"unknown strategy '{name}' (one of {', '.join(BY_NAME)})", key="strategy")
    return BY_NAME[name]


def check_arguments(arm, options, workspace) -> None:
    """The project's own error for a library call with the wrong kind of argument."""
    from robots.arms import Arm

    if not isinstance(arm, Arm):
        raise ExecuteError(f"expected an arm from robots.arms.load_arm(NAME), got {type(arm).__name__} "
                           f"{str(arm)[:40]!r}", key="arm")
    if options is not None and not isinstance(options, PlanOptions):
        raise ExecuteError(f"expected PlanOptions, got {type(options).__name__}", key="options")
    if workspace is not None and not isinstance(workspace, Workspace):
        raise ExecuteError(f"expected a Workspace, got {type(workspace).__name__}", key="workspace")


# -- the plan -------------------------------------------------------------

def plan(result: dict, arm, strategy: str, options: PlanOptions | None = None,
         source: str = "result", workspace: Workspace | None = None) -> Trajectory:
    """Plan ``strategy`` ("rigid", "slip" or "free") for ``result`` on ``arm``.

    Args:
        result: a recognition result (contract §3 with its ``demonstration``).
        arm: a ``robots.arms.Arm``.
        strategy: how the hand holds the handle (:mod:`execute.strategies`).
        options: tolerances, timing, placement (:class:`PlanOptions`).
        source: the result's name, for messages.
        workspace: the arm's :class:`Workspace`, to reuse between plans
            (one per thread); a new one by default.

    Always returns a :class:`Trajectory`; one the arm cannot follow has
    ``feasible`` False and ``failures`` saying where and why.
    """
    check_arguments(arm, options, workspace)
    options = options or PlanOptions()
    strategy_named(strategy)
    workspace = workspace or Workspace(arm)
    task = task_from_result(result, options.rate_hz, options.coordinate_range,
                            options.duration, source=source, max_time_scale=options.max_time_scale)
    placement_s = 0.0
    world_T_base = options.world_T_base
    placement_report = {"source": "given"}
    if world_T_base is None:
        started = time.perf_counter()
        world_T_base, placement_report = search_placement(task, workspace, [strategy], options)
        placement_s = time.perf_counter() - started
    trajectory = plan_task(task, workspace, strategy, world_T_base, options,
                           placement_s=placement_s, placement_report=placement_report)
    return checked_against_result(trajectory, result, workspace.arm, options)


def plan_task(task: Task, workspace: Workspace, strategy: str, world_T_base, options: PlanOptions,
              placement_s: float = 0.0, placement_report: dict | None = None) -> Trajectory:
    """Plan a :class:`~execute.task.Task` with the arm's base at ``world_T_base`` (steps 3-7).

    The best start's plan is returned when it is feasible; otherwise the next
    candidate starts are planned in turn (up to ``options.fine_attempts``),
    and the first feasible plan, else the best start's, is returned.
    """
    started = time.perf_counter()
    problem = _Problem(task, base_task(task, world_T_base), world_T_base, strategy_named(strategy),
                       workspace, options)
    starts, next_grasp = choose_starts(workspace, task, problem.btask, problem.rule, options)
    start_s = time.perf_counter() - started
    if not starts:
        return _unreachable_start(problem, time.perf_counter() - started, placement_s, placement_report)
    first, attempts = None, 0
    for round_ in range(options.start_rounds):
        if round_:  # every start so far failed: the next grasps
            began = time.perf_counter()
            starts, next_grasp = choose_starts(workspace, task, problem.btask, problem.rule, options,
                                               next_grasp)
            start_s += time.perf_counter() - began
        for start in starts[:options.fine_attempts]:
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


@dataclass(frozen=True)
class _Problem:
    """One plan's givens: the task in the world and in the base frame, where the
    base stands (pin.SE3), the strategy, the arm's workspace and the options."""
    task: Task
    btask: BaseTask
    world_T_base: object
    rule: Strategy
    workspace: Workspace
    options: PlanOptions

    @property
    def ik(self):
        return self.workspace.diff_ik(self.options.position_tol, self.options.orientation_tol_deg)


@dataclass(frozen=True)
class _Timing:
    """The time scaling of a joint path: how much faster than the arm can the
    demonstrated timing asks for (``required_scale``), and the times used."""
    speed_needed: np.ndarray   # (N-1, n) joint speed / velocity limit at the demonstrated timing
    required_scale: float
    time_scale: float          # >= 1
    t: np.ndarray              # (N,) s


def _time_scaling(problem: _Problem, Q: np.ndarray) -> _Timing:
    """The smallest uniform slow-down that keeps every joint within its velocity limit."""
    speed_needed = np.abs(np.diff(Q, axis=0)) / (problem.btask.dt[:, None] * problem.workspace.arm.velocity_limits)
    required_scale = float(speed_needed.max()) if problem.task.samples > 1 else 0.0
    time_scale = max(1.0, required_scale * (1.0 + 1e-6))
    return _Timing(speed_needed, required_scale, time_scale, problem.task.t * time_scale)


@dataclass
class FinePass:
    """The joint path at every sample and what the QP steps at its knots computed."""
    knots: np.ndarray          # sample indices of the QP steps
    tracked: Tracked           # at the knots
    Q: np.ndarray              # (N, n) every sample
    P: np.ndarray              # (N, 3) tool positions, base frame (batched FK)
    R: np.ndarray              # (N, 3, 3) tool rotations, base frame
    position_error: np.ndarray  # (N,) m
    rule_error: np.ndarray     # (N,) rad
    qp_steps: int

    @property
    def limited(self) -> np.ndarray:
        """(N,) the step bound was active in the QP step into this sample's knot interval."""
        n = len(self.Q)
        return self.tracked.limited[np.minimum(np.searchsorted(self.knots, np.arange(n)),
                                               len(self.knots) - 1)]


def _plan_from(problem: _Problem, start: Start, full_rate: bool = True) -> Trajectory:
    """The plan from one start: fine pass, time scaling, checks, grip, metrics (steps 4-7)."""
    started = time.perf_counter()
    task, arm, world_T_base = problem.task, problem.workspace.arm, problem.world_T_base
    targets = problem.rule.targets(problem.btask.R_handle, start.base_R_tool, problem.ik.tool_slip_axis)
    fine = fine_pass(problem.ik, problem.workspace.kinematics, start.q, problem.rule, problem.btask, targets,
                     problem.options, full_rate)
    tracked_s = time.perf_counter() - started

    timing = _time_scaling(problem, fine.Q)
    world_R_base = world_T_base.rotation
    world_slip_axis = problem.rule.world_slip_axis(world_R_base, targets)
    world_positions = fine.P @ world_R_base.T + world_T_base.translation
    grip = grip_profile(problem.rule.name, timing.t, world_positions, task.mu_k, problem.options.grip)
    collision = problem.workspace.self_collision.first_along(fine.Q, problem.options.collision_resolution_rad)
    failures = _failures(problem, start, targets, fine, timing, collision, grip)
    checked_s = time.perf_counter() - started

    turn_axis = world_slip_axis if world_slip_axis is not None else task.handle_axis
    metrics = _metrics(problem, fine, world_R_base @ fine.R, turn_axis, timing, collision[2], grip, start)
    metrics["timing_s"] = {"tracking": tracked_s, "checks": checked_s - tracked_s}
    return Trajectory(
        robot=arm.name, urdf=arm.urdf, strategy=problem.rule.name, joint_names=list(arm.joint_names),
        t=timing.t, q=fine.Q, world_T_base=world_T_base, tool_frame=arm.tool_frame,
        frame_T_tool=arm.frame_T_tool,
        tool_slip_axis=np.array(arm.tool_slip_axis) if world_slip_axis is not None else None,
        world_slip_axis=world_slip_axis, feasible=not failures, failures=failures,
        time_scale=timing.time_scale, grip_force_N=grip.force_N, metrics=metrics,
        tool_position_world=task.tool_position, base=task.base, interaction=task.interaction)


def fine_pass(ik, kinematics, q_start, rule: Strategy, btask: BaseTask, targets, options,
              full_rate: bool = True) -> FinePass:
    """Track the path at progress-spaced knots, refine where samples miss, last a QP per sample.

    A refinement re-tracks only from the knot before the first interval it
    splits. ``full_rate`` False: no QP-per-sample pass at the end (for
    fallback starts, after the best start's plan had one).
    """
    n = len(btask.positions)
    t = np.r_[0.0, np.cumsum(btask.dt)]
    x = task_progress(btask, rule, options)
    position_tol, orientation_tol = options.position_tol, math.radians(options.orientation_tol_deg)

    def follow(q, knots, q_post):
        return ik.track(q, rule, btask.positions[knots], rule.at(targets, knots), np.diff(t[knots]),
                        options.max_time_scale, q_post=q_post)

    def evaluate(knots, tracked, steps):
        Q = interpolate(x, knots, tracked.Q)
        P, R = kinematics.tool_poses(Q)
        position_error = np.linalg.norm(P - btask.positions, axis=1)
        rule_error = rule.rule_errors(R, targets, ik.tool_slip_axis)
        return FinePass(knots, tracked, Q, P, R, position_error, rule_error, steps)

    knots = knot_indices(x)
    result = evaluate(knots, follow(q_start, knots, q_start), len(knots) - 1)
    for attempt in range(options.refinements + 1):
        bad = np.flatnonzero((result.position_error > position_tol)
                             | (result.rule_error > orientation_tol))
        if not len(bad) or len(result.knots) == n:
            return result
        finer = refine(result.knots, x, bad) if attempt < options.refinements else np.arange(n)
        if len(finer) == len(result.knots):
            finer = np.arange(n)
        if len(finer) == n and not full_rate:
            return result
        # Knots before the first new one are unchanged, and so is the path up to them.
        first_new = int(np.argmax(~np.isin(finer, result.knots)))
        keep = first_new - 1
        suffix = follow(result.tracked.Q[keep], finer[keep:], q_start)
        old = result.tracked
        tracked = Tracked(*(np.concatenate((getattr(old, name)[:keep + 1], getattr(suffix, name)[1:]))
                            for name in ("Q", "limited", "jacobians", "poses")))
        result = evaluate(finer, tracked, result.qp_steps + len(finer) - 1 - keep)
    return result


def _failures(problem: _Problem, start: Start, targets, fine: FinePass, timing: _Timing, collision,
              grip) -> list[Failure]:
    """Every way the plan fails, first sample first: the tolerances (with the cause),
    the time-scale cap, self-collision, the grip."""
    task, arm, options, t = problem.task, problem.workspace.arm, problem.options, timing.t
    failures = []
    position_error, rule_error = fine.position_error, fine.rule_error
    bad = np.flatnonzero((position_error > options.position_tol)
                         | (rule_error > math.radians(options.orientation_tol_deg)))
    if len(bad):
        k = int(bad[0])
        j = int(np.searchsorted(fine.knots, k))  # the knot at or after k
        window = slice(int(fine.knots[max(j - 2, 0)]), k + 1)
        manipulability = fine.tracked.manipulability()
        why = explain(arm, problem.rule.name, fine.Q, fine.limited, k, window, problem.btask.positions[k],
                      float(position_error[k]), options.position_tol, float(rule_error[k]),
                      float(manipulability[min(j, len(manipulability) - 1)]),
                      float(manipulability[0]), problem.btask.dt, options.max_time_scale,
                      lambda: _meets_tolerances_without_speed_limit(problem, start.q, targets, fine.knots, k))
        failures.append(Failure(k, float(t[k]), task.describe_sample(k), why,
                                float(position_error[k] * 1e3), float(math.degrees(rule_error[k]))))
    if timing.required_scale > options.max_time_scale * (1 + 1e-9):
        k, i = np.unravel_index(int(np.argmax(timing.speed_needed)), timing.speed_needed.shape)
        failures.append(Failure(int(k) + 1, float(t[k + 1]), task.describe_sample(int(k) + 1),
                                f"joint {arm.joint_names[i]} velocity limit "
                                f"({arm.velocity_limits[i]:.2f} rad/s): the path needs "
                                f"{timing.required_scale:.1f}x the demonstrated time, more than the "
                                f"{options.max_time_scale:g}x allowed"))
    collision_k, collision_pair, _ = collision
    if collision_k is not None:
        failures.append(Failure(collision_k, float(t[collision_k]), task.describe_sample(collision_k),
                                f"self-collision between {collision_pair[0]} and {collision_pair[1]}"))
    if not grip.window_ok:
        k = int(np.argmax(grip.force_N >= grip.turn_limit_N))
        failures.append(Failure(k, float(t[k]), task.describe_sample(k),
                                "no grip force both holds the handle and lets it turn "
                                "(load too high for the handle torque)"))
    failures.sort(key=lambda failure: failure.sample)
    return failures


def _meets_tolerances_without_speed_limit(problem: _Problem, q_start, targets, knots, k) -> bool:
    """Whether the path up to sample ``k``, tracked again at the same knots with no
    step bound, meets the tolerances (the diagnosis's counterfactual)."""
    rule, btask, options = problem.rule, problem.btask, problem.options
    used = knots[:int(np.searchsorted(knots, k)) + 1]
    t = np.r_[0.0, np.cumsum(btask.dt)]
    tracked = problem.ik.track(q_start, rule, btask.positions[used], rule.at(targets, used), np.diff(t[used]),
                               max_time_scale=1e6)
    x = task_progress(btask, rule, options)[:used[-1] + 1]
    Q = interpolate(x, used, tracked.Q)[:k + 1]
    P, R = problem.workspace.kinematics.tool_poses(Q)
    position_error = np.linalg.norm(P - btask.positions[:k + 1], axis=1)
    rule_error = rule.rule_errors(R, rule.at(targets, np.arange(k + 1)), problem.ik.tool_slip_axis)
    return bool(position_error.max() <= options.position_tol
                and rule_error.max() <= math.radians(options.orientation_tol_deg))


def _metrics(problem: _Problem, fine: FinePass, world_R_tool, turn_axis, timing: _Timing, collision_checks,
             grip, start: Start) -> dict:
    """What the plan achieved and cost (units in the keys)."""
    options = problem.options
    total_turn, twist = hand_turn(world_R_tool, turn_axis)
    manipulability = fine.tracked.manipulability()
    return {
        "position_error_max_mm": float(fine.position_error.max() * 1e3),
        "orientation_rule_error_max_deg": float(math.degrees(fine.rule_error.max())),
        "position_tolerance_mm": options.position_tol * 1e3,
        "orientation_tolerance_deg": options.orientation_tol_deg,
        "hand_turn_deg": float(math.degrees(total_turn)),
        "hand_turn_about_handle_axis_deg": None if twist is None else float(math.degrees(twist)),
        "joint_path_length_rad": float(np.abs(np.diff(fine.Q, axis=0)).sum()),
        "peak_speed_fraction": float(timing.required_scale / timing.time_scale),
        "peak_speed_fraction_demonstrated_timing": timing.required_scale,
        "joint_limit_margin_min_rad": float(joint_margin(problem.workspace.arm, fine.Q).min()),
        "manipulability_min": float(manipulability.min()),
        "self_collision_checks": int(collision_checks),
        "qp_steps": int(fine.qp_steps),
        "knots": int(len(fine.knots)),
        "grip_force_N": grip.summary(),
        "time_scale": timing.time_scale,
        "start_search_coarse_ok": start.coarse_ok,
    }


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


def _unreachable_start(problem: _Problem, elapsed, placement_s, placement_report) -> Trajectory:
    task, arm, btask = problem.task, problem.workspace.arm, problem.btask
    distance = float(np.linalg.norm(btask.positions[0] - arm.shoulder_position))
    why = (f"out of reach ({distance:.3f} m from the shoulder, reach {arm.reach_m:.3f} m)"
           if distance > 0.97 * arm.reach_m else
           "no joint configuration holds the handle at the start within the joint limits")
    n = task.samples
    metrics = {"planning_time_s": elapsed,
               "timing_s": {"start_search": elapsed, "tracking": 0.0, "checks": 0.0,
                            "placement_search": placement_s},
               "placement": placement_report or {}, "time_scale": 1.0}
    return Trajectory(
        robot=arm.name, urdf=arm.urdf, strategy=problem.rule.name, joint_names=list(arm.joint_names),
        t=task.t.copy(), q=np.tile(arm.q_reference, (n, 1)), world_T_base=problem.world_T_base,
        tool_frame=arm.tool_frame, frame_T_tool=arm.frame_T_tool,
        tool_slip_axis=np.array(arm.tool_slip_axis) if problem.rule.name == "slip" else None,
        world_slip_axis=None, feasible=False, failures=[Failure(0, 0.0, task.describe_sample(0), why)],
        time_scale=1.0, grip_force_N=np.zeros(n), metrics=metrics, tool_position_world=task.tool_position,
        base=task.base, interaction=task.interaction)
