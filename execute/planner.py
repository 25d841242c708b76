"""From a recognition result to a joint trajectory, for one strategy.

Method (docs/execution.md gives the formulas):

1. The task (:mod:`execute.task`): the tool-point path and the handle's turn.
2. The base placement: given, or searched (:mod:`execute.placement`).
3. The start, chosen for the whole path: candidate grasp orientations (the
   tool's slip axis along the handle, turned about it in 45 deg steps, both
   signs), each solved by IK from the nearest seeds of a fixed library of
   configurations, then each tracked over the whole path at 10 Hz. The
   candidate whose coarse plan is feasible with the largest joint-limit margin
   and manipulability wins: a greedy first step never decides alone.
4. The fine pass: one QP per sample (:mod:`execute.ik_qp`), hard joint limits.
5. Time scaling: when the demonstrated timing asks more joint speed than the
   arm has, the times are stretched by the smallest factor that fits.
6. The check: forward kinematics at every sample (path, orientation rule),
   limits, speeds, self-collision; a failure says where and why.
7. The grip-force profile (:mod:`execute.grip`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from execute.exceptions import ExecuteError
from execute.grip import GripSettings, grip_profile
from execute.ik_qp import STRATEGIES, DiffIK
from execute.task import Task, task_from_result
from execute.trajectory import Trajectory


@dataclass(frozen=True)
class PlanOptions:
    rate_hz: float = 100.0
    coordinate_range: tuple | None = None    # replaces the demonstrated range
    duration: float | None = None            # s, with coordinate_range
    world_T_base: object | None = None       # pin.SE3; None: placement search
    position_tol: float = 2e-3               # m
    orientation_tol_deg: float = 1.0
    max_time_scale: float = 10.0             # slowest allowed vs the demonstration
    coarse_rate_hz: float = 5.0              # start search
    start_candidates: int = 4                # grasp orientations tracked coarsely
    knot_rate_hz: float = 25.0               # QP steps; PCHIP between, checked at every sample
    collision_resolution_rad: float = 0.05   # self-collision checked at this joint motion
    grip: GripSettings = field(default_factory=GripSettings)


# -- per-arm caches ---------------------------------------------------------

_IK_CACHE: dict = {}
_SEED_CACHE: dict = {}


def diff_ik(arm, options: PlanOptions) -> DiffIK:
    key = (arm.name, options.position_tol, options.orientation_tol_deg)
    if key not in _IK_CACHE:
        _IK_CACHE[key] = DiffIK(arm, options.position_tol, math.radians(options.orientation_tol_deg))
    return _IK_CACHE[key]


def seed_library(arm, count: int = 256):
    """Fixed random configurations in the inner 80 % of each joint's range, with tool poses.

    Returns (Q (count, n), base_p_tool (count, 3), base_R_tool (count, 3, 3)),
    ``arm.q_reference`` first.
    """
    if arm.name not in _SEED_CACHE:
        rng = np.random.default_rng(1)
        lower, upper = arm.lower_limits, arm.upper_limits
        middle, half = (lower + upper) / 2, np.minimum((upper - lower) / 2, math.pi) * 0.8
        Q = np.vstack([arm.q_reference, rng.uniform(middle - half, middle + half, (count - 1, arm.nq))])
        model, data = arm.model, arm.model.createData()
        P, R = np.empty((count, 3)), np.empty((count, 3, 3))
        for i, q in enumerate(Q):
            pin.framesForwardKinematics(model, data, q)
            P[i], R[i] = data.oMf[arm.tool_frame_id].translation, data.oMf[arm.tool_frame_id].rotation
        _SEED_CACHE[arm.name] = (Q, P, R)
    return _SEED_CACHE[arm.name]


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


def _perpendicular(x: np.ndarray) -> np.ndarray:
    helper = np.eye(3)[np.argmin(np.abs(x))]
    u = np.cross(x, helper)
    return u / np.linalg.norm(u)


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
        u = _perpendicular(d)
        return [u, np.cross(d, u)]
    n = base_R_world @ np.asarray(task.parameters["normal"], float)
    n /= np.linalg.norm(n)
    u = _perpendicular(n)
    return [n, u, np.cross(n, u)]


def grasp_orientations(axes, approach_hint: np.ndarray):
    """Candidate base_R_tool with the tool's x (slip axis) along ± each axis.

    Ordered by how well the approach axis (tool z) points along
    ``approach_hint`` (unit, shoulder to the first path point): a hand
    reaching outwards is the comfortable one; with several axes, their
    candidates alternate.
    """
    per_axis = []
    for axis in axes:
        candidates = []
        for sign in (1.0, -1.0):
            x = sign * axis
            u = _perpendicular(x)
            w = np.cross(x, u)
            for psi in np.arange(8) * (math.pi / 4):
                z = math.cos(psi) * u + math.sin(psi) * w
                candidates.append(np.column_stack([x, np.cross(z, x), z]))
        candidates.sort(key=lambda R: -float(R[:, 2] @ approach_hint))
        per_axis.append(candidates)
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


def fk_along(ik: DiffIK, Q: np.ndarray, with_jacobian: bool = False):
    """Tool positions (N, 3), rotations (N, 3, 3), and manipulability (N,) if asked."""
    n = len(Q)
    P, R = np.empty((n, 3)), np.empty((n, 3, 3))
    manip = np.empty(n) if with_jacobian else None
    model, data, fid = ik.model, ik.data, ik.frame_id
    for i, q in enumerate(Q):
        if with_jacobian:
            J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
            manip[i] = math.sqrt(max(np.linalg.det(J @ J.T), 0.0))
            placement = data.oMf[fid]
        else:
            pin.forwardKinematics(model, data, q)
            placement = pin.updateFramePlacement(model, data, fid)
        P[i], R[i] = placement.translation, placement.rotation
    return P, R, manip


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
    Q_lib, P_lib, R_lib = seed_library(arm)
    p0 = btask.positions[0]
    hint = p0 - arm.shoulder_position
    hint /= np.linalg.norm(hint) + 1e-12
    axes = handle_axis_candidates(task, btask)
    step = max(int(round(options.rate_hz / options.coarse_rate_hz)), 1)
    coarse = np.unique(np.r_[np.arange(0, len(btask.positions), step), len(btask.positions) - 1])
    coarse_dt = np.diff(np.r_[0.0, np.cumsum(btask.dt)][coarse])
    seed_position_error = np.linalg.norm(P_lib - p0, axis=1)
    best = None
    tried = 0
    for R0 in grasp_orientations(axes, hint):
        if tried >= options.start_candidates:
            break
        angle = np.arccos(np.clip((np.einsum("nij,ij->n", R_lib, R0) - 1) / 2, -1, 1))
        order = np.argsort(seed_position_error / 0.2 + angle / 1.0)[:2]
        q0 = None
        for seed in order:
            q, converged = ik.solve_pose(Q_lib[seed], p0, R0)
            if converged:
                q0 = q
                break
        if q0 is None:
            continue
        tried += 1
        targets = _targets(strategy, btask, R0, ik)
        coarse_targets = targets[coarse] if strategy == "rigid" else targets
        Qc, _ = ik.track(q0, strategy, btask.positions[coarse], coarse_targets, coarse_dt,
                         options.max_time_scale, corrections=0)
        Pc, Rc, manip = fk_along(ik, Qc, with_jacobian=True)
        pos_err = np.linalg.norm(Pc - btask.positions[coarse], axis=1).max()
        rule_err = rule_errors(strategy, Rc, coarse_targets if strategy == "rigid" else None,
                               coarse_targets if strategy == "slip" else None,
                               ik.tool_slip_axis).max()
        ok = pos_err < 3 * options.position_tol and \
            rule_err < 3 * math.radians(options.orientation_tol_deg)
        margin = joint_margin(arm, Qc).min() / math.pi
        speed = (np.abs(np.diff(Qc, axis=0)) / (coarse_dt[:, None] * arm.velocity_limits)).max() \
            if len(Qc) > 1 else 0.0
        quality = (margin + 5.0 * manip.min() - 0.01 * max(speed - 1.0, 0.0)) if ok \
            else -pos_err / options.position_tol - rule_err / math.radians(options.orientation_tol_deg)
        candidate = Start(q0, R0, ok, quality)
        if best is None or candidate.key > best.key:
            best = candidate
    return best


# -- the plan -------------------------------------------------------------

def track_knots(ik, q_start, strategy, btask: BaseTask, targets, options, knot_step: int):
    """Joint path at every sample: QP steps at every ``knot_step``-th sample, PCHIP between.

    PCHIP (monotone cubic) does not overshoot its knots, so joint limits that
    hold at the knots hold between them. Returns (Q (N, n), step_limited (N,)).
    """
    from scipy.interpolate import PchipInterpolator

    n = len(btask.positions)
    knots = np.unique(np.r_[np.arange(0, n, knot_step), n - 1])
    t = np.r_[0.0, np.cumsum(btask.dt)]
    knot_targets = targets[knots] if strategy == "rigid" else targets
    Qk, limited_k = ik.track(q_start, strategy, btask.positions[knots], knot_targets,
                             np.diff(t[knots]), options.max_time_scale, corrections=0)
    if len(knots) == n:
        return Qk, limited_k
    Q = PchipInterpolator(t[knots], Qk, axis=0)(t)
    limited = limited_k[np.minimum(np.searchsorted(knots, np.arange(n)), len(knots) - 1)]
    return Q, limited


def _errors(strategy, ik, btask, targets, P, R):
    """Per-sample position error (m) and orientation-rule error (rad)."""
    position_error = np.linalg.norm(P - btask.positions, axis=1)
    rule_error = rule_errors(strategy, R, targets if strategy == "rigid" else None,
                             targets if strategy == "slip" else None, ik.tool_slip_axis)
    return position_error, rule_error


def _why(arm, ik, btask, Q, limited, k, max_time_scale) -> str:
    q = Q[k]
    for name, value, low, high in zip(arm.joint_names, q, arm.lower_limits, arm.upper_limits):
        if value - low < 2e-3:
            return f"joint {name} at its lower limit ({low:.3f} rad)"
        if high - value < 2e-3:
            return f"joint {name} at its upper limit ({high:.3f} rad)"
    distance = float(np.linalg.norm(btask.positions[k] - arm.shoulder_position))
    if distance > 0.97 * arm.reach_m:
        return f"out of reach ({distance:.3f} m from the shoulder, reach {arm.reach_m:.3f} m)"
    if limited[k]:
        return f"joint speed limit even at {max_time_scale:g}x the demonstrated time"
    J = pin.computeFrameJacobian(ik.model, ik.data, q, ik.frame_id, pin.LOCAL_WORLD_ALIGNED)
    manipulability = math.sqrt(max(np.linalg.det(J @ J.T), 0.0))
    return f"the arm cannot follow the path here (near a singularity: manipulability {manipulability:.4f})"


def _self_collisions(arm, Q: np.ndarray, resolution: float):
    """First colliding sample and pair, checking the first and last samples and
    every sample where some joint has moved ``resolution`` (rad) since the last check."""
    model, data = arm.model, arm.model.createData()
    geometry_model = arm.collision_model
    geometry_data = geometry_model.createData()
    indices = [0]
    for k in range(1, len(Q)):
        if np.abs(Q[k] - Q[indices[-1]]).max() >= resolution or k == len(Q) - 1:
            indices.append(k)
    for k in indices:
        if pin.computeCollisions(model, data, geometry_model, geometry_data, Q[k], True):
            for pair, result in zip(geometry_model.collisionPairs, geometry_data.collisionResults):
                if result.isCollision():
                    names = (geometry_model.geometryObjects[pair.first].name,
                             geometry_model.geometryObjects[pair.second].name)
                    return int(k), names, len(indices)
            return int(k), ("?", "?"), len(indices)
    return None, None, len(indices)


def hand_turn(R_tool: np.ndarray, axis: np.ndarray | None):
    """(largest turn of the hand from its start, rad; signed turn about ``axis`` at the end, rad)."""
    relative = R_tool @ R_tool[0].T
    cos = np.clip((np.trace(relative, axis1=1, axis2=2) - 1) / 2, -1, 1)
    total = float(np.arccos(cos).max())
    if axis is None:
        return total, None
    # Twist about the axis: the rotation of a vector perpendicular to it.
    u = _perpendicular(axis)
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
    """Plan a :class:`Task` with the base at ``world_T_base`` (the steps 3-7 above)."""
    started = time.perf_counter()
    ik = diff_ik(arm, options)
    btask = base_task(task, world_T_base)
    start = choose_start(arm, ik, task, btask, strategy, options)
    start_s = time.perf_counter() - started
    n = task.samples
    orientation_tol = math.radians(options.orientation_tol_deg)
    if start is None:
        return _unreachable_start(task, arm, strategy, world_T_base, options, btask,
                                  time.perf_counter() - started, placement_s, placement_report)

    targets = _targets(strategy, btask, start.base_R_tool, ik)
    knot_step = max(int(round(options.rate_hz / options.knot_rate_hz)), 1)
    Q, limited = track_knots(ik, start.q, strategy, btask, targets, options, knot_step)
    P, R, _ = fk_along(ik, Q)
    position_error, rule_error = _errors(strategy, ik, btask, targets, P, R)
    if knot_step > 1 and (position_error.max() > options.position_tol
                          or rule_error.max() > orientation_tol):
        # Knots too far apart for this path (or the path is hard): every sample a QP.
        Q, limited = track_knots(ik, start.q, strategy, btask, targets, options, 1)
        P, R, _ = fk_along(ik, Q)
        position_error, rule_error = _errors(strategy, ik, btask, targets, P, R)
        knot_step = 1
    tracked_s = time.perf_counter() - started

    # -- check: limits, speeds, collisions --------------------------------
    speed_needed = np.abs(np.diff(Q, axis=0)) / (btask.dt[:, None] * arm.velocity_limits)
    required_scale = float(speed_needed.max()) if n > 1 else 0.0
    time_scale = max(1.0, required_scale * (1.0 + 1e-6))
    t = task.t * time_scale
    margin = joint_margin(arm, Q)
    _, _, manip_sampled = fk_along(ik, Q[::knot_step], with_jacobian=True)
    collision_k, collision_pair, collision_checks = _self_collisions(
        arm, Q, options.collision_resolution_rad)

    failures = []
    bad = np.flatnonzero((position_error > options.position_tol) | (rule_error > orientation_tol))
    if len(bad):
        k = int(bad[0])
        failures.append({
            "sample": k, "t": float(t[k]), "where": task.describe_sample(k),
            "why": _why(arm, ik, btask, Q, limited, k, options.max_time_scale),
            "position_error_mm": float(position_error[k] * 1e3),
            "orientation_error_deg": float(math.degrees(rule_error[k]))})
    if required_scale > options.max_time_scale * (1 + 1e-9):
        k = int(np.argmax(speed_needed.max(axis=1))) + 1
        failures.append({"sample": k, "t": float(t[k]), "where": task.describe_sample(k),
                         "why": f"needs {required_scale:.1f}x the demonstrated time, "
                                f"more than the {options.max_time_scale:g}x allowed"})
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
        "manipulability_min": float(manip_sampled.min()),
        "self_collision_checks": int(collision_checks),
        "qp_steps": int(math.ceil((n - 1) / knot_step)),
        "grip_force_N": grip.summary(),
        "time_scale": time_scale,
        "planning_time_s": checked_s,
        "timing_s": {"start_search": start_s, "tracking": tracked_s - start_s,
                     "checks": checked_s - tracked_s, "placement_search": placement_s},
        "start_search_coarse_ok": start.coarse_ok,
        "placement": placement_report or {},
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



