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
6. the checks (:func:`_failures`): forward kinematics at every sample (path,
   orientation rule; batched, :mod:`execute.kinematics`), limits, speeds,
   accelerations (and jerk where documented), self-collision, the environment
   the constraint implies (:mod:`execute.environment`; also when choosing the
   start and the placement), grip; a failure says where and why
   (:mod:`execute.diagnose`);
7. the grip-force profile (:mod:`execute.grip`), within the gripper's rating,
   and the metrics.

Should the plan from the best searched placement fail, the next placements
are planned (:func:`plan_searched`).

The strategy (:mod:`execute.strategies`) decides what the orientation does;
the per-arm :class:`~execute.workspace.Workspace` holds what is reused
between plans (pass one per thread to plan many tasks).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from execute.constraint_check import checked_against_result
from execute.diagnose import explain
from execute.environment import Environment, environment_for
from execute.environment_check import EnvironmentCheck
from execute.exceptions import ExecuteError
from execute.fine_pass import FinePass, fine_pass
from execute.grip import grip_profile
from execute.knots import interpolate
from execute.options import PlanOptions
from execute.placement import placements
from execute.start_search import Start, choose_starts, grasp_orientations, handle_axis_candidates, joint_margin, task_progress
from execute.strategies import BY_NAME, Strategy
from execute.task import BaseTask, Task, base_task, task_from_result
from execute.timing import Timing, finite_difference_acceleration, retime
from execute.trajectory import Failure, Trajectory
from execute.workspace import Workspace
from slipkit.core.rotations import perpendicular

__all__ = ["PlanOptions", "Workspace", "plan", "plan_searched", "plan_task", "hand_turn",
           "strategy_named"]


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
    environment = (environment_for(task, result, options.environment_settings)
                   if options.environment else None)
    if options.world_T_base is not None:
        trajectory = plan_task(task, workspace, strategy, options.world_T_base, options,
                               placement_report={"source": "given"}, environment=environment)
    else:
        trajectory = plan_searched(task, workspace, strategy, options, environment)
    return checked_against_result(trajectory, result, workspace.arm, options)


def plan_searched(task: Task, workspace: Workspace, strategy: str, options: PlanOptions,
                  environment: Environment | None = None) -> Trajectory:
    """Plan ``task`` from searched placements (:func:`execute.placement.placements`), best first.

    Should the plan from one be infeasible, the next is planned, up to
    ``options.placement_attempts``; the first feasible plan is returned, else
    the plan from the best placement. ``metrics.placement.plans`` says how
    many were planned.
    """
    ranked = placements(task, workspace, [strategy], options, environment)
    first, trajectory, tried, placement_s = None, None, 0, 0.0
    while tried < options.placement_attempts:
        started = time.perf_counter()
        placed = next(ranked, None)
        placement_s += time.perf_counter() - started
        if placed is None:
            break
        tried += 1
        trajectory = plan_task(task, workspace, strategy, placed[0], options, placement_s=placement_s,
                               placement_report=placed[1], environment=environment)
        first = first or trajectory
        if trajectory.feasible:
            break
    trajectory = trajectory if trajectory.feasible else first
    trajectory.metrics["placement"]["plans"] = tried
    trajectory.metrics["timing_s"]["placement_search"] = placement_s
    return trajectory


def plan_task(task: Task, workspace: Workspace, strategy: str, world_T_base, options: PlanOptions,
              placement_s: float = 0.0, placement_report: dict | None = None,
              environment: Environment | None = None) -> Trajectory:
    """Plan a :class:`~execute.task.Task` with the arm's base at ``world_T_base`` (steps 3-7).

    ``environment`` (world frame): the obstacles the plan must keep clear of;
    None: none.

    The best start's plan is returned when it is feasible; otherwise the next
    candidate starts are planned in turn (up to ``options.fine_attempts``),
    and the first feasible plan, else the best start's, is returned.
    """
    started = time.perf_counter()
    contact = (EnvironmentCheck(workspace.arm, environment, world_T_base)
               if environment is not None else None)
    problem = _Problem(task, base_task(task, world_T_base), world_T_base, strategy_named(strategy),
                       workspace, options, contact)
    starts, next_grasp = choose_starts(workspace, task, problem.btask, problem.rule, options,
                                       contact=contact)
    start_s = time.perf_counter() - started
    if not starts:
        return _unreachable_start(problem, time.perf_counter() - started, placement_s, placement_report)
    first, attempts = None, 0
    for round_ in range(options.start_rounds):
        if round_:  # every start so far failed: the next grasps
            began = time.perf_counter()
            starts, next_grasp = choose_starts(workspace, task, problem.btask, problem.rule, options,
                                               next_grasp, contact=contact)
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
    base stands (pin.SE3), the strategy, the arm's workspace, the options and
    the environment's check at this placement (None: no environment)."""
    task: Task
    btask: BaseTask
    world_T_base: object
    rule: Strategy
    workspace: Workspace
    options: PlanOptions
    contact: EnvironmentCheck | None = None

    @property
    def ik(self):
        return self.workspace.diff_ik(self.options.position_tol, self.options.orientation_tol_deg)


@dataclass(frozen=True)
class _Timing:
    """The timing of a joint path: how much faster than the arm can the
    demonstrated timing asks for (``required_scale``, speed alone), and the
    time-optimal timing used (``retimed``, :mod:`execute.timing`; None for a
    one-sample path)."""
    speed_needed: np.ndarray   # (N-1, n) joint speed / velocity limit at the demonstrated timing
    required_scale: float
    time_scale: float          # duration / demonstrated duration (>= 1 up to the solver's tolerance)
    t: np.ndarray              # (N,) s
    retimed: Timing | None

    @property
    def qd(self) -> np.ndarray:
        return self.retimed.qd if self.retimed is not None else np.zeros((len(self.t), 0))

    @property
    def qdd(self) -> np.ndarray:
        return self.retimed.qdd if self.retimed is not None else np.zeros((len(self.t), 0))


def _time_scaling(problem: _Problem, Q: np.ndarray) -> _Timing:
    """The time-optimal timing of ``Q`` under the arm's velocity and acceleration limits."""
    arm = problem.workspace.arm
    speed_needed = np.abs(np.diff(Q, axis=0)) / (problem.btask.dt[:, None] * arm.velocity_limits)
    required_scale = float(speed_needed.max()) if problem.task.samples > 1 else 0.0
    if problem.task.samples < 2:
        return _Timing(speed_needed, required_scale, 1.0, problem.task.t.copy(), None)
    retimed = retime(problem.task.t, Q, arm.velocity_limits, arm.acceleration_limits,
                     problem.options.timing_margin)
    return _Timing(speed_needed, required_scale, retimed.duration_s / retimed.demonstrated_duration_s,
                   retimed.t, retimed)


def _plan_from(problem: _Problem, start: Start, full_rate: bool = True) -> Trajectory:
    """The plan from one start: fine pass, time scaling, checks, grip, metrics (steps 4-7)."""
    started = time.perf_counter()
    task, arm, world_T_base = problem.task, problem.workspace.arm, problem.world_T_base
    targets = problem.rule.targets(problem.btask.R_handle, start.base_R_tool, problem.ik.tool_slip_axis)
    fine = fine_pass(problem.ik, problem.workspace.kinematics, start.q, problem.rule, problem.btask, targets,
                     problem.options, full_rate)
    tracked_s = time.perf_counter() - started

    timing = _time_scaling(problem, fine.Q)
    timed_s = time.perf_counter() - started
    world_R_base = world_T_base.rotation
    world_slip_axis = problem.rule.world_slip_axis(world_R_base, targets)
    world_positions = fine.P @ world_R_base.T + world_T_base.translation
    grip_settings = replace(problem.options.grip, min_force_N=arm.limits.grip_min_N,
                            max_force_N=arm.limits.grip_continuous_N)
    grip = grip_profile(problem.rule.name, timing.t, world_positions, task.mu_k, grip_settings,
                        slid=task.interaction != "rigid")
    resolution = problem.options.collision_resolution_rad
    collision = problem.workspace.self_collision.first_along(fine.Q, resolution)
    contact = (problem.contact.first_along(fine.Q, resolution) if problem.contact is not None
               else (None, None, 0))
    failures = _failures(problem, start, targets, fine, timing, collision, contact, grip)
    checked_s = time.perf_counter() - started

    turn_axis = world_slip_axis if world_slip_axis is not None else task.handle_axis
    metrics = _metrics(problem, fine, world_R_base @ fine.R, turn_axis, timing, collision[2], grip, start)
    metrics["environment_checks"] = int(contact[2])
    metrics["environment"] = (problem.contact.environment.describe()
                              if problem.contact is not None else None)
    metrics["timing_s"] = {"tracking": tracked_s, "timing": timed_s - tracked_s,
                           "checks": checked_s - timed_s}
    return Trajectory(
        robot=arm.name, urdf=arm.urdf, strategy=problem.rule.name, joint_names=list(arm.joint_names),
        t=timing.t, q=fine.Q, world_T_base=world_T_base, tool_frame=arm.tool_frame,
        frame_T_tool=arm.frame_T_tool,
        tool_slip_axis=np.array(arm.tool_slip_axis) if world_slip_axis is not None else None,
        world_slip_axis=world_slip_axis, feasible=not failures, failures=failures,
        time_scale=timing.time_scale, grip_force_N=grip.force_N, metrics=metrics,
        tool_position_world=task.tool_position, base=task.base, interaction=task.interaction,
        qd=timing.qd if timing.retimed is not None else np.zeros_like(fine.Q),
        qdd=timing.qdd if timing.retimed is not None else np.zeros_like(fine.Q),
        limits=_limits(arm, problem.options))


def _limits(arm, options: PlanOptions) -> dict:
    """The limits the trajectory was timed and checked with (trajectory key ``limits``)."""
    return {"position_lower": arm.lower_limits, "position_upper": arm.upper_limits,
            "velocity": arm.velocity_limits, "acceleration": arm.acceleration_limits,
            "jerk": arm.jerk_limits, "timing_margin": options.timing_margin,
            "grip_force_N": arm.limits.as_dict()["grip_force_N"],
            "source": f"URDF (position, velocity); {arm.limits.source}"}


def _jerk(t: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """(N-1, n) joint jerk between samples, rad/s^3 (differences of the accelerations)."""
    return np.diff(qdd, axis=0) / np.maximum(np.diff(t), 1e-12)[:, None]


def _failures(problem: _Problem, start: Start, targets, fine: FinePass, timing: _Timing, collision,
              contact, grip) -> list[Failure]:
    """Every way the plan fails, first sample first: the tolerances (with the cause),
    the time-scale cap, the timing's speeds, accelerations and jerk, self-collision,
    the environment, the grip."""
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
    elif timing.time_scale > options.max_time_scale * (1 + 1e-9):
        k = int(np.argmin(timing.retimed.path_speed[1:-1])) + 1 if task.samples > 2 else 0
        i = int(np.argmax(np.abs(timing.qdd[k]) / arm.acceleration_limits))
        failures.append(Failure(k, float(t[k]), task.describe_sample(k),
                                f"joint {arm.joint_names[i]} acceleration limit "
                                f"({arm.acceleration_limits[i]:.2f} rad/s^2): the path needs "
                                f"{timing.time_scale:.1f}x the demonstrated time, more than the "
                                f"{options.max_time_scale:g}x allowed"))
    failures += _timing_failures(problem, fine.Q, timing)
    collision_k, collision_pair, _ = collision
    if collision_k is not None:
        failures.append(Failure(collision_k, float(t[collision_k]), task.describe_sample(collision_k),
                                f"self-collision between {collision_pair[0]} and {collision_pair[1]}"))
    contact_k, contact_pair, _ = contact
    if contact_k is not None:
        failures.append(Failure(contact_k, float(t[contact_k]), task.describe_sample(contact_k),
                                f"{contact_pair[0]} would touch the {contact_pair[1]} (closer than "
                                f"{problem.contact.environment.settings.clearance_m * 1e3:.0f} mm)"))
    if not grip.window_ok:
        k = int(np.argmax(grip.force_N >= grip.turn_limit_N))
        failures.append(Failure(k, float(t[k]), task.describe_sample(k),
                                "no grip force both holds the handle and lets it turn "
                                "(load too high for the handle torque)"))
    if not grip.within_rating:
        k = int(np.argmax(grip.force_N > grip.max_force_N))
        failures.append(Failure(k, float(t[k]), task.describe_sample(k),
                                f"needs {grip.force_N.max():.3g} N of grip force, more than the "
                                f"gripper's {grip.max_force_N:g} N continuous rating "
                                f"(mu {grip.mu:g}, {grip.mu_source})"))
    failures.sort(key=lambda failure: failure.sample)
    return failures


def _timing_failures(problem: _Problem, Q: np.ndarray, timing: _Timing) -> list[Failure]:
    """The timing measured as a controller differentiating the samples sees it:
    joint speeds and accelerations (and jerk where documented) within the limits."""
    if timing.retimed is None:
        return []
    task, arm, t = problem.task, problem.workspace.arm, timing.t
    failures = []
    for what, values, limit, unit in (
            ("velocity", np.diff(Q, axis=0) / np.diff(t)[:, None], arm.velocity_limits, "rad/s"),
            ("acceleration", finite_difference_acceleration(t, Q), arm.acceleration_limits,
             "rad/s^2")):
        ratio = np.abs(values) / limit
        if ratio.size and ratio.max() > 1 + 1e-6:
            k, i = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
            failures.append(Failure(int(k) + 1, float(t[k + 1]), task.describe_sample(int(k) + 1),
                                    f"joint {arm.joint_names[i]} {what} limit ({limit[i]:.2f} {unit}) "
                                    f"exceeded by the {timing.retimed.method} timing "
                                    f"({abs(values[k, i]):.2f} {unit})"))
    jerk, jerk_limits = _jerk(t, timing.qdd), arm.jerk_limits
    if jerk_limits is not None and len(jerk) and np.any(np.abs(jerk) > jerk_limits):
        k, i = np.unravel_index(int(np.argmax(np.abs(jerk) / jerk_limits)), jerk.shape)
        failures.append(Failure(int(k), float(t[k]), task.describe_sample(int(k)),
                                f"joint {arm.joint_names[i]} jerk limit ({jerk_limits[i]:g} rad/s^3): "
                                f"the timing needs {abs(jerk[k, i]):.0f} rad/s^3"))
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
    options, arm = problem.options, problem.workspace.arm
    total_turn, twist = hand_turn(world_R_tool, turn_axis)
    manipulability = fine.tracked.manipulability()
    retimed = timing.retimed
    jerk_limits = arm.jerk_limits
    jerk = _jerk(timing.t, timing.qdd) if retimed is not None else np.zeros((0, arm.nq))
    return {
        "position_error_max_mm": float(fine.position_error.max() * 1e3),
        "orientation_rule_error_max_deg": float(math.degrees(fine.rule_error.max())),
        "position_tolerance_mm": options.position_tol * 1e3,
        "orientation_tolerance_deg": options.orientation_tol_deg,
        "hand_turn_deg": float(math.degrees(total_turn)),
        "hand_turn_about_handle_axis_deg": None if twist is None else float(math.degrees(twist)),
        "joint_path_length_rad": float(np.abs(np.diff(fine.Q, axis=0)).sum()),
        "peak_speed_fraction": (float(np.max(np.abs(retimed.qd) / arm.velocity_limits))
                                if retimed is not None else 0.0),
        "peak_acceleration_fraction": (float(np.max(np.abs(retimed.qdd) / arm.acceleration_limits))
                                       if retimed is not None else 0.0),
        "peak_jerk_fraction": (float(np.max(np.abs(jerk) / jerk_limits))
                               if jerk_limits is not None and len(jerk) else None),
        "peak_speed_fraction_demonstrated_timing": timing.required_scale,
        "joint_limit_margin_min_rad": float(joint_margin(problem.workspace.arm, fine.Q).min()),
        "manipulability_min": float(manipulability.min()),
        "self_collision_checks": int(collision_checks),
        "qp_steps": int(fine.qp_steps),
        "knots": int(len(fine.knots)),
        "grip_force_N": grip.summary(),
        "time_scale": timing.time_scale,
        "timing": {"method": retimed.method if retimed is not None else "none",
                   "duration_s": float(timing.t[-1]),
                   "demonstrated_duration_s": float(problem.task.t[-1]),
                   "uniform_scaling_duration_s": (retimed.uniform_scaling_duration_s
                                                  if retimed is not None else float(timing.t[-1])),
                   "demonstrated_pace_kept_fraction": (retimed.kept_fraction
                                                       if retimed is not None else 1.0),
                   "margin": options.timing_margin},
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


def _start_blocker(problem: _Problem) -> str | None:
    """Why the grasps that IK reaches at the start were all refused, or None if none reached."""
    workspace, btask, arm = problem.workspace, problem.btask, problem.workspace.arm
    Q_lib, P_lib, _ = workspace.seed_library()
    hint = btask.positions[0] - arm.shoulder_position
    hint /= np.linalg.norm(hint) + 1e-12
    seeds = np.argsort(np.linalg.norm(P_lib - btask.positions[0], axis=1))[:2]
    for R0 in grasp_orientations(handle_axis_candidates(problem.task, btask), hint):
        for seed in seeds:
            q, converged = problem.ik.solve_pose(Q_lib[seed], btask.positions[0], R0)
            if not converged:
                continue
            pair = problem.contact.contact(q, 0) if problem.contact is not None else None
            if pair is not None:
                return f"every grasp that holds the handle puts {pair[0]} against the {pair[1]}"
            if workspace.self_collision.in_collision(q):
                first, second = workspace.self_collision.colliding_pair(q)
                return f"every grasp that holds the handle is in self-collision ({first} and {second})"
    return None


def _unreachable_start(problem: _Problem, elapsed, placement_s, placement_report) -> Trajectory:
    task, arm, btask = problem.task, problem.workspace.arm, problem.btask
    distance = float(np.linalg.norm(btask.positions[0] - arm.shoulder_position))
    why = (f"out of reach ({distance:.3f} m from the shoulder, reach {arm.reach_m:.3f} m)"
           if distance > 0.97 * arm.reach_m else _start_blocker(problem)
           or "no joint configuration holds the handle at the start within the joint limits")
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
