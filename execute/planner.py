"""From a recognition result to a joint trajectory, for one strategy.

Method (docs/execution.md gives the formulas):

1. The task (:mod:`execute.task`): the tool-point path and the handle's turn.
2. The base placement: given, or searched (:mod:`execute.placement`).
3. The start, chosen for the whole path: candidate grasp orientations (the
   tool's slip axis along the handle, turned about it in 45 deg steps, both
   signs), each solved by IK from the nearest seeds of a fixed library of
   configurations, then each tracked over the whole path at coarse knots
   (:mod:`execute.knots`). The candidate whose coarse plan is feasible with
   the largest joint-limit margin and manipulability wins: a greedy first
   step never decides alone. A candidate that can no longer beat the best so
   far is dropped part-way (every term of the score is a running minimum).
4. The fine pass: one QP (:mod:`execute.ik_qp`) per knot, knots spaced by
   task progress, PCHIP between them, refined where a sample misses, a QP
   per sample as the last resort; hard joint limits. Should the best start
   fail, the next ones are planned.
5. Time scaling: when the demonstrated timing asks more joint speed than the
   arm has, the times are stretched by the smallest factor that fits.
6. The check: forward kinematics at every sample (path, orientation rule;
   batched, :mod:`execute.kinematics`), limits, speeds, self-collision; a
   failure says where and why (:mod:`execute.diagnose`).
7. The grip-force profile (:mod:`execute.grip`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from execute.exceptions import ExecuteError
from execute.grip import GripSettings, grip_profile
from execute.diagnose import explain
from execute.ik_qp import STRATEGIES, DiffIK, Tracked
from execute.kinematics import PathKinematics
from execute.knots import interpolate, knot_indices, progress, refine
from execute.self_collision import first_self_collision
from execute.task import Task, task_from_result
from execute.trajectory import Trajectory
from recognize.rotations import cross, perpendicular


@dataclass(frozen=True)
class PlanOptions:
    rate_hz: float = 100.0
    coordinate_range: tuple | None = None    # replaces the demonstrated range
    duration: float | None = None            # s, with coordinate_range
    world_T_base: object | None = None       # pin.SE3; None: placement search
    position_tol: float = 2e-3               # m
    orientation_tol_deg: float = 1.0
    max_time_scale: float = 10.0             # slowest allowed vs the demonstration
    start_candidates: int = 4                # grasp orientations tracked over the whole path
    knot_length_m: float = 0.015             # QP knots: one per this much tool travel,
    knot_angle_deg: float = 3.0              #   this much handle turn (rigid),
    knot_period_s: float = 0.5               #   this much time (execute.knots)
    coarse_spacing: float = 3.0              # start search: knots this many times sparser
    refinements: int = 2                     # local knot refinements before a full-rate pass
    fine_attempts: int = 3                   # starts planned in turn until one is feasible,
    start_rounds: int = 2                    #   in rounds of start_candidates grasps
    collision_resolution_rad: float = 0.05   # self-collision checked at this joint motion
    grip: GripSettings = field(default_factory=GripSettings)


# -- per-arm caches ---------------------------------------------------------

#: Configurations in the IK seed library (per arm, computed once).
SEED_COUNT = 4096

_IK_CACHE: dict = {}
_SEED_CACHE: dict = {}
_KINEMATICS_CACHE: dict = {}


def _arm_key(arm):
    """Cache key: the arm's name and limits (a variant with other limits is another arm)."""
    return (arm.name, arm.lower_limits.tobytes(), arm.upper_limits.tobytes(),
            arm.velocity_limits.tobytes())


def diff_ik(arm, options: PlanOptions) -> DiffIK:
    key = (_arm_key(arm), options.position_tol, options.orientation_tol_deg)
    if key not in _IK_CACHE:
        _IK_CACHE[key] = DiffIK(arm, options.position_tol, math.radians(options.orientation_tol_deg))
    return _IK_CACHE[key]


def path_kinematics(arm) -> PathKinematics:
    key = _arm_key(arm)
    if key not in _KINEMATICS_CACHE:
        _KINEMATICS_CACHE[key] = PathKinematics(arm.model, arm.tool_frame_id)
    return _KINEMATICS_CACHE[key]


def seed_library(arm, count: int = SEED_COUNT):
    """Fixed random configurations in the inner 80 % of each joint's range, with tool poses.

    Returns (Q (count, n), base_p_tool (count, 3), base_R_tool (count, 3, 3)),
    ``arm.q_reference`` first.
    """
    key = (_arm_key(arm), count)
    if key not in _SEED_CACHE:
        rng = np.random.default_rng(1)
        lower, upper = arm.lower_limits, arm.upper_limits
        middle, half = (lower + upper) / 2, np.minimum((upper - lower) / 2, math.pi) * 0.8
        Q = np.vstack([arm.q_reference, rng.uniform(middle - half, middle + half, (count - 1, arm.nq))])
        P, R = path_kinematics(arm).tool_poses(Q)
        _SEED_CACHE[key] = (Q, P, R)
    return _SEED_CACHE[key]


# -- the task in the base frame --------------------------------------------

@dataclass
class BaseTask:
    """The task expressed in the arm's base frame."""
    positions: np.ndarray          # (N, 3)
    R_handle: np.ndarray           # (N, 3, 3) handle rotation since sample 0
    handle_axis: np.ndarray | None  # (3,)
    dt: np.ndarray                 # (N-1,) s, demonstrated
    base_R_world: np.ndarray       # (3, 3)


def base_task(task: Task, world_T_base) -> BaseTask:
    base_R_world = world_T_base.rotation.T
    positions = (task.tool_position - world_T_base.translation) @ base_R_world.T
    R_handle = base_R_world @ task.world_R_handle @ base_R_world.T
    axis = None if task.handle_axis is None else base_R_world @ task.handle_axis
    return BaseTask(positions, R_handle, axis, np.diff(task.t), base_R_world)


def handle_axis_candidates(task: Task, btask: BaseTask):
    """Handle axes (base frame) to grasp along: the result's, else a few to choose from.

    Prismatic without a slip axis: the two directions across the travel;
    planar: the normal and two in-plane directions.
    """
    if btask.handle_axis is not None:
        return [btask.handle_axis]
    base_R_world = btask.base_R_world
    if task.base == "prismatic":
        d = base_R_world @ np.asarray(task.parameters["direction"], float)
        d /= np.linalg.norm(d)
        u = perpendicular(d)
        return [u, cross(d, u)]
    n = base_R_world @ np.asarray(task.parameters["normal"], float)
    n /= np.linalg.norm(n)
    u = perpendicular(n)
    return [n, u, cross(n, u)]


def grasp_orientations(axes, approach_hint: np.ndarray):
    """Candidate base_R_tool with the tool's x (slip axis) along ± each axis.

    Ordered by how well the approach axis (tool z) points along
    ``approach_hint`` (unit, shoulder to the first path point): a hand
    reaching outwards is the comfortable one; with several axes, their
    candidates alternate.
    """
    psi = np.arange(8) * (math.pi / 4)
    per_axis = []
    for axis in axes:
        candidates = []
        for sign in (1.0, -1.0):
            x = sign * np.asarray(axis, float)
            u = perpendicular(x)
            w = cross(x, u)
            z = np.cos(psi)[:, None] * u + np.sin(psi)[:, None] * w   # (8, 3)
            y = cross(z, x)
            candidates.append(np.stack([np.broadcast_to(x, z.shape), y, z], axis=2))
        candidates = np.concatenate(candidates)                       # (16, 3, 3)
        # Rounded so that exact ties (x = +axis and -axis, the same z) keep list order.
        order = np.argsort(np.round(-(candidates[:, :, 2] @ approach_hint), 9), kind="stable")
        per_axis.append(candidates[order])
    # Several axes to choose from: take their best candidates in turn.
    return [R for group in zip(*per_axis) for R in group]


# -- scoring ------------------------------------------------------------------

def rule_errors(strategy, R_tool, R_target, slip_axis, tool_slip_axis):
    """Orientation-rule error per sample, rad: rigid angle to target, slip axis misalignment."""
    if strategy == "rigid":
        relative = np.einsum("nji,njk->nik", R_target, R_tool)
        cos = np.clip((np.trace(relative, axis1=1, axis2=2) - 1) / 2, -1, 1)
        return np.arccos(cos)
    if strategy == "slip":
        a = R_tool @ tool_slip_axis
        return np.arccos(np.clip(np.abs(a @ slip_axis), -1, 1))
    return np.zeros(len(R_tool))


def joint_margin(arm, Q: np.ndarray) -> np.ndarray:
    """Smallest distance to a joint limit per sample, rad."""
    return np.minimum(Q - arm.lower_limits, arm.upper_limits - Q).min(axis=1)


@dataclass
class Start:
    """A start configuration and how its coarse plan of the whole path went."""
    q: np.ndarray
    base_R_tool: np.ndarray
    coarse_ok: bool          # the coarse plan met 3x the tolerances everywhere
    quality: float           # ok: margin / pi + 5 manipulability; else minus the errors

    @property
    def key(self):
        return (self.coarse_ok, self.quality)


def _targets(strategy, btask: BaseTask, R0, ik):
    if strategy == "rigid":
        return btask.R_handle @ R0
    return R0 @ ik.tool_slip_axis  # slip: the world slip axis, signed as the tool's at the start


def choose_start(arm, ik: DiffIK, task: Task, btask: BaseTask, strategy: str,
                 options: PlanOptions) -> Start | None:
    """The start configuration whose coarse plan of the whole path scores best."""
    starts, _ = choose_starts(arm, ik, task, btask, strategy, options)
    return starts[0] if starts else None


def choose_starts(arm, ik: DiffIK, task: Task, btask: BaseTask, strategy: str,
                  options: PlanOptions, first: int = 0) -> tuple[list[Start], int]:
    """Candidate starts, best coarse plan first, and the grasp index to go on from.

    Tries grasp orientations from index ``first`` of :func:`grasp_orientations`
    until ``options.start_candidates`` reach IK. Candidates whose coarse plan
    was dropped (it could not beat the best) come last, in the order they were
    tried: fallbacks should the best one's fine pass fail.
    """
    Q_lib, P_lib, R_lib = seed_library(arm)
    p0 = btask.positions[0]
    hint = p0 - arm.shoulder_position
    hint /= np.linalg.norm(hint) + 1e-12
    axes = handle_axis_candidates(task, btask)
    x = task_progress(btask, strategy, options)
    coarse = knot_indices(x, options.coarse_spacing)
    coarse_dt = np.diff(np.r_[0.0, np.cumsum(btask.dt)][coarse])
    seed_position_error = np.linalg.norm(P_lib - p0, axis=1)
    R_lib_rows = R_lib.reshape(len(R_lib), 9)  # trace(R_lib^T R0) = R_lib_rows @ R0.ravel()
    best = None
    scored, dropped = [], []
    tried = 0
    grasps = grasp_orientations(axes, hint)
    index = first
    while index < len(grasps) and tried < options.start_candidates:
        R0 = grasps[index]
        index += 1
        angle = np.arccos(np.clip((R_lib_rows @ R0.ravel() - 1) / 2, -1, 1))
        distance = seed_position_error / 0.2 + angle / 1.0
        nearest = np.argpartition(distance, 2)[:2]
        order = nearest[np.argsort(distance[nearest])]
        q0 = None
        for seed in order:
            q, converged = ik.solve_pose(Q_lib[seed], p0, R0)
            if converged:
                q0 = q
                break
        if q0 is None:
            continue
        tried += 1
        candidate = _coarse_plan(arm, ik, q0, R0, strategy, btask, coarse, coarse_dt, options,
                                 beat=best.quality if best is not None and best.coarse_ok else None)
        if candidate is None:
            dropped.append(Start(q0, R0, False, -math.inf))
            continue
        scored.append(candidate)
        if best is None or candidate.key > best.key:
            best = candidate
    scored.sort(key=lambda start: start.key, reverse=True)  # stable: ties keep the first tried
    return scored + dropped, index


def _coarse_plan(arm, ik, q0, R0, strategy, btask, coarse, coarse_dt, options,
                 beat: float | None, chunk: int = 8) -> Start | None:
    """Track the path from ``q0`` at the ``coarse`` knots and score it (a :class:`Start`).

    ``beat``: the quality of the best coarse plan that met the tolerances so
    far. Every term of the quality is a running minimum (joint-limit margin,
    manipulability, minus the peak speed), so once the path so far scores
    ``beat`` or less, or misses the tolerances, the candidate cannot win and
    is dropped (None) without tracking the rest.
    """
    position_tol, orientation_tol = options.position_tol, math.radians(options.orientation_tol_deg)
    targets = _targets(strategy, btask, R0, ik)
    per_sample = strategy == "rigid"
    q, pos_err, rule_err, margin, manipulability, speed = q0, 0.0, 0.0, math.inf, math.inf, 0.0
    for begin in range(0, len(coarse) - 1, chunk):
        knots = coarse[begin:begin + chunk + 1]
        chunk_targets = targets[knots] if per_sample else targets
        tracked = ik.track(q, strategy, btask.positions[knots], chunk_targets,
                           coarse_dt[begin:begin + chunk], options.max_time_scale, q_post=q0)
        q = tracked.Q[-1]
        pos_err = max(pos_err, float(np.linalg.norm(tracked.poses[:, :3, 3] - btask.positions[knots],
                                                    axis=1).max()))
        rule_err = max(rule_err, float(rule_errors(
            strategy, tracked.poses[:, :3, :3], chunk_targets if per_sample else None,
            chunk_targets if strategy == "slip" else None, ik.tool_slip_axis).max()))
        margin = min(margin, float(joint_margin(arm, tracked.Q).min()) / math.pi)
        manipulability = min(manipulability, float(tracked.manipulability().min()))
        speed = max(speed, float((np.abs(np.diff(tracked.Q, axis=0))
                                  / (coarse_dt[begin:begin + chunk, None] * arm.velocity_limits)).max()))
        ok = pos_err < 3 * position_tol and rule_err < 3 * orientation_tol
        quality = margin + 5.0 * manipulability - 0.01 * max(speed - 1.0, 0.0)
        if beat is not None and (not ok or quality <= beat):
            return None
    if len(coarse) == 1:  # a one-sample path: nothing to track
        ok, quality = True, float(joint_margin(arm, q0[None]).min()) / math.pi
    if not ok:
        quality = -pos_err / position_tol - rule_err / orientation_tol
    return Start(q0, R0, ok, quality)


# -- the plan -------------------------------------------------------------

def task_progress(btask: BaseTask, strategy: str, options: PlanOptions) -> np.ndarray:
    """Progress along the path at each sample (execute.knots): travel, rigid handle turn, time."""
    return progress(btask.positions, btask.dt, options.knot_length_m, options.knot_period_s,
                    btask.R_handle if strategy == "rigid" else None,
                    math.radians(options.knot_angle_deg))


@dataclass
class FinePass:
    """The joint path at every sample and what the QP steps at its knots computed."""
    knots: np.ndarray          # sample indices of the QP steps
    tracked: Tracked           # at the knots
    Q: np.ndarray              # (N, n) every sample
    P: np.ndarray              # (N, 3) tool positions, base frame (batched FK)
    R: np.ndarray              # (N, 3, 3) tool rotations
    position_error: np.ndarray  # (N,) m
    rule_error: np.ndarray     # (N,) rad
    qp_steps: int

    @property
    def limited(self) -> np.ndarray:
        """(N,) the step bound was active in the QP step into this sample's knot interval."""
        n = len(self.Q)
        return self.tracked.limited[np.minimum(np.searchsorted(self.knots, np.arange(n)),
                                               len(self.knots) - 1)]


def fine_pass(ik, kinematics, q_start, strategy, btask: BaseTask, targets, options,
              full_rate: bool = True) -> FinePass:
    """Track the path at progress-spaced knots, refine where samples miss, last a QP per sample.

    A refinement re-tracks only from the knot before the first interval it
    splits. ``full_rate`` False: no QP-per-sample pass at the end (for
    fallback starts, after the best start's plan had one).
    """
    n = len(btask.positions)
    t = np.r_[0.0, np.cumsum(btask.dt)]
    x = task_progress(btask, strategy, options)
    position_tol, orientation_tol = options.position_tol, math.radians(options.orientation_tol_deg)

    def follow(q, knots, q_post):
        knot_targets = targets[knots] if strategy == "rigid" else targets
        return ik.track(q, strategy, btask.positions[knots], knot_targets, np.diff(t[knots]),
                        options.max_time_scale, q_post=q_post)

    def evaluate(knots, tracked, steps):
        Q = interpolate(x, knots, tracked.Q)
        P, R = kinematics.tool_poses(Q)
        position_error, rule_error = _errors(strategy, ik, btask, targets, P, R)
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


def _without_speed_limit(ik, arm, q_start, strategy, btask, targets, options, knots, k):
    """Whether the path up to sample ``k``, tracked again at the same knots with no
    step bound, meets the tolerances (the diagnosis's counterfactual)."""
    used = knots[:int(np.searchsorted(knots, k)) + 1]
    t = np.r_[0.0, np.cumsum(btask.dt)]
    knot_targets = targets[used] if strategy == "rigid" else targets
    tracked = ik.track(q_start, strategy, btask.positions[used], knot_targets, np.diff(t[used]),
                       max_time_scale=1e6)
    x = task_progress(btask, strategy, options)[:used[-1] + 1]
    Q = interpolate(x, used, tracked.Q)[:k + 1]
    P, R = path_kinematics(arm).tool_poses(Q)
    position_error = np.linalg.norm(P - btask.positions[:k + 1], axis=1)
    rule_error = rule_errors(strategy, R, targets[:k + 1] if strategy == "rigid" else None,
                             targets if strategy == "slip" else None, ik.tool_slip_axis)
    return bool(position_error.max() <= options.position_tol
                and rule_error.max() <= math.radians(options.orientation_tol_deg))


def _errors(strategy, ik, btask, targets, P, R):
    """Per-sample position error (m) and orientation-rule error (rad)."""
    position_error = np.linalg.norm(P - btask.positions, axis=1)
    rule_error = rule_errors(strategy, R, targets if strategy == "rigid" else None,
                             targets if strategy == "slip" else None, ik.tool_slip_axis)
    return position_error, rule_error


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


def plan(result: dict, arm, strategy: str, options: PlanOptions | None = None,
         source: str = "result") -> Trajectory:
    """Plan ``strategy`` ("rigid", "slip" or "free") for ``result`` on ``arm``.

    Always returns a :class:`Trajectory`; one the arm cannot follow has
    ``feasible`` False and ``infeasible`` saying where and why.
    """
    from execute.placement import search_placement

    options = options or PlanOptions()
    if strategy not in STRATEGIES:
        raise ExecuteError(f"unknown strategy '{strategy}' (one of {', '.join(STRATEGIES)})")
    task = task_from_result(result, options.rate_hz, options.coordinate_range,
                            options.duration, source=source)
    placement_s = 0.0
    world_T_base = options.world_T_base
    placement_report = {"source": "given"}
    if world_T_base is None:
        started = time.perf_counter()
        world_T_base, placement_report = search_placement(task, arm, [strategy], options)
        placement_s = time.perf_counter() - started
    return plan_task(task, arm, strategy, world_T_base, options,
                     placement_s=placement_s, placement_report=placement_report)


def plan_task(task: Task, arm, strategy: str, world_T_base, options: PlanOptions,
              placement_s: float = 0.0, placement_report: dict | None = None) -> Trajectory:
    """Plan a :class:`Task` with the base at ``world_T_base`` (the steps 3-7 above).

    The best start's plan is returned when it is feasible; otherwise the next
    candidate starts are planned in turn (up to ``options.fine_attempts``),
    and the first feasible plan, else the best start's, is returned.
    """
    started = time.perf_counter()
    ik = diff_ik(arm, options)
    btask = base_task(task, world_T_base)
    starts, next_grasp = choose_starts(arm, ik, task, btask, strategy, options)
    start_s = time.perf_counter() - started
    if not starts:
        return _unreachable_start(task, arm, strategy, world_T_base, options, btask,
                                  time.perf_counter() - started, placement_s, placement_report)
    first, attempts = None, 0
    for round_ in range(options.start_rounds):
        if round_:  # every start so far failed: the next grasps
            began = time.perf_counter()
            starts, next_grasp = choose_starts(arm, ik, task, btask, strategy, options, next_grasp)
            start_s += time.perf_counter() - began
        for start in starts[:options.fine_attempts]:
            attempts += 1
            trajectory = _plan_from(task, arm, strategy, world_T_base, options, ik, btask, start,
                                    full_rate=attempts == 1)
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


def _plan_from(task: Task, arm, strategy: str, world_T_base, options: PlanOptions, ik, btask,
               start: Start, full_rate: bool = True) -> Trajectory:
    """The plan from one start: fine pass, time scaling, checks, grip (steps 4-7)."""
    started = time.perf_counter()
    n = task.samples
    orientation_tol = math.radians(options.orientation_tol_deg)
    targets = _targets(strategy, btask, start.base_R_tool, ik)
    fine = fine_pass(ik, path_kinematics(arm), start.q, strategy, btask, targets, options,
                     full_rate)
    Q, P, R = fine.Q, fine.P, fine.R
    position_error, rule_error = fine.position_error, fine.rule_error
    tracked_s = time.perf_counter() - started

    # -- check: limits, speeds, collisions --------------------------------
    speed_needed = np.abs(np.diff(Q, axis=0)) / (btask.dt[:, None] * arm.velocity_limits)
    required_scale = float(speed_needed.max()) if n > 1 else 0.0
    time_scale = max(1.0, required_scale * (1.0 + 1e-6))
    t = task.t * time_scale
    margin = joint_margin(arm, Q)
    manipulability = fine.tracked.manipulability()
    collision_k, collision_pair, collision_checks = first_self_collision(
        arm, Q, options.collision_resolution_rad)

    failures = []
    bad = np.flatnonzero((position_error > options.position_tol) | (rule_error > orientation_tol))
    if len(bad):
        k = int(bad[0])
        j = int(np.searchsorted(fine.knots, k))  # the knot at or after k
        window = slice(int(fine.knots[max(j - 2, 0)]), k + 1)
        why = explain(arm, strategy, Q, fine.limited, k, window, btask.positions[k],
                      float(position_error[k]), options.position_tol, float(rule_error[k]),
                      float(manipulability[min(j, len(manipulability) - 1)]),
                      float(manipulability[0]), btask.dt, options.max_time_scale,
                      lambda: _without_speed_limit(ik, arm, start.q, strategy, btask, targets,
                                                   options, fine.knots, k))
        failures.append({
            "sample": k, "t": float(t[k]), "where": task.describe_sample(k), "why": why,
            "position_error_mm": float(position_error[k] * 1e3),
            "orientation_error_deg": float(math.degrees(rule_error[k]))})
    if required_scale > options.max_time_scale * (1 + 1e-9):
        k, i = np.unravel_index(int(np.argmax(speed_needed)), speed_needed.shape)
        failures.append({"sample": int(k) + 1, "t": float(t[k + 1]),
                         "where": task.describe_sample(int(k) + 1),
                         "why": f"joint {arm.joint_names[i]} velocity limit "
                                f"({arm.velocity_limits[i]:.2f} rad/s): the path needs "
                                f"{required_scale:.1f}x the demonstrated time, more than the "
                                f"{options.max_time_scale:g}x allowed"})
    if collision_k is not None:
        failures.append({"sample": collision_k, "t": float(t[collision_k]),
                         "where": task.describe_sample(collision_k),
                         "why": f"self-collision between {collision_pair[0]} and {collision_pair[1]}"})

    world_R_base = world_T_base.rotation
    world_slip_axis = (world_R_base @ targets) if strategy == "slip" else None
    world_positions = P @ world_R_base.T + world_T_base.translation
    world_R_tool = world_R_base @ R
    grip = grip_profile(strategy, t, world_positions, task.mu_k, options.grip)
    if not grip.window_ok:
        k = int(np.argmax(grip.force_N >= grip.turn_limit_N))
        failures.append({"sample": k, "t": float(t[k]), "where": task.describe_sample(k),
                         "why": "no grip force both holds the handle and lets it turn "
                                "(load too high for the handle torque)"})
    failures.sort(key=lambda f: f["sample"])
    checked_s = time.perf_counter() - started

    turn_axis = world_slip_axis if strategy == "slip" else task.handle_axis
    total_turn, twist = hand_turn(world_R_tool, turn_axis)
    metrics = {
        "position_error_max_mm": float(position_error.max() * 1e3),
        "orientation_rule_error_max_deg": float(math.degrees(rule_error.max())),
        "position_tolerance_mm": options.position_tol * 1e3,
        "orientation_tolerance_deg": options.orientation_tol_deg,
        "hand_turn_deg": float(math.degrees(total_turn)),
        "hand_turn_about_handle_axis_deg": None if twist is None else float(math.degrees(twist)),
        "joint_path_length_rad": float(np.abs(np.diff(Q, axis=0)).sum()),
        "peak_speed_fraction": float(required_scale / time_scale),
        "peak_speed_fraction_demonstrated_timing": required_scale,
        "joint_limit_margin_min_rad": float(margin.min()),
        "manipulability_min": float(manipulability.min()),
        "self_collision_checks": int(collision_checks),
        "qp_steps": int(fine.qp_steps),
        "knots": int(len(fine.knots)),
        "grip_force_N": grip.summary(),
        "time_scale": time_scale,
        "timing_s": {"tracking": tracked_s, "checks": checked_s - tracked_s},
        "start_search_coarse_ok": start.coarse_ok,
    }
    return Trajectory(
        robot=arm.name, urdf=arm.urdf, strategy=strategy, joint_names=list(arm.joint_names),
        t=t, q=Q, world_T_base=world_T_base, tool_frame=arm.tool_frame,
        frame_T_tool=arm.frame_T_tool,
        tool_slip_axis=np.array(arm.tool_slip_axis) if strategy == "slip" else None,
        world_slip_axis=world_slip_axis, feasible=not failures, failures=failures,
        time_scale=time_scale, grip_force_N=grip.force_N, metrics=metrics,
        tool_position_world=task.tool_position, base=task.base, interaction=task.interaction)


def _unreachable_start(task, arm, strategy, world_T_base, options, btask, elapsed,
                       placement_s, placement_report) -> Trajectory:
    distance = float(np.linalg.norm(btask.positions[0] - arm.shoulder_position))
    why = (f"out of reach ({distance:.3f} m from the shoulder, reach {arm.reach_m:.3f} m)"
           if distance > 0.97 * arm.reach_m else
           "no joint configuration holds the handle at the start within the joint limits")
    failure = {"sample": 0, "t": 0.0, "where": task.describe_sample(0), "why": why}
    n = task.samples
    q = np.tile(arm.q_reference, (n, 1))
    metrics = {"planning_time_s": elapsed,
               "timing_s": {"start_search": elapsed, "tracking": 0.0, "checks": 0.0,
                            "placement_search": placement_s},
               "placement": placement_report or {}, "time_scale": 1.0}
    return Trajectory(
        robot=arm.name, urdf=arm.urdf, strategy=strategy, joint_names=list(arm.joint_names),
        t=task.t.copy(), q=q, world_T_base=world_T_base, tool_frame=arm.tool_frame,
        frame_T_tool=arm.frame_T_tool,
        tool_slip_axis=np.array(arm.tool_slip_axis) if strategy == "slip" else None,
        world_slip_axis=None, feasible=False, failures=[failure], time_scale=1.0,
        grip_force_N=np.zeros(n), metrics=metrics, tool_position_world=task.tool_position,
        base=task.base, interaction=task.interaction)



