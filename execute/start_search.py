"""The start of a plan, chosen for the whole path.

Candidate grasp orientations (the tool's slip axis along the handle, turned
about it in 45 deg steps, both signs) are each solved by IK from the nearest
seeds of the cache's seed library, then each tracked over the whole path
at coarse knots (:mod:`execute.knots`). The candidate whose coarse plan meets
the tolerances with the largest joint-limit margin and manipulability wins: a
greedy first step never decides alone. A candidate that can no longer beat
the best so far is dropped part-way (every term of the score is a running
minimum). Every start, and the configuration at the end of each chunk of the
coarse plan, must be clear of the arm itself and of the environment
(:class:`execute.environment_check.EnvironmentCheck`). All rotations and
positions are in the arm's base frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from execute.grip import task_mu
from execute.hand_contact import HAND_SWEEPS, HandContact
from execute.knots import knot_indices, progress
from execute.pull_cone import cone_ranked, cone_sweep
from execute.settings import PlanSettings
from execute.strategies import Strategy
from execute.task import BaseTask, Task
from slipkit.core.rotations import cross, perpendicular


@dataclass
class Start:
    """A start configuration and how its coarse plan of the whole path went."""

    q: np.ndarray
    base_R_tool: np.ndarray
    coarse_ok: bool          # the coarse plan met 3x the tolerances everywhere
    quality: float           # ok: margin / pi + 5 manipulability; else minus the errors
    tool_slip_axis: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))  # the handle, tool frame

    @property
    def key(self):
        return (self.coarse_ok, self.quality)


def task_progress(btask: BaseTask, strategy: Strategy, settings: PlanSettings) -> np.ndarray:
    """Progress along the path at each sample (execute.knots): travel, the hand's
    turn where it turns (with the handle, or by a slip schedule), time."""
    return progress(btask.positions, btask.dt, settings.knot_length_m, settings.knot_period_s,
                    strategy.turn(btask) if strategy.hand_turns else None,
                    math.radians(settings.knot_angle_deg))


def joint_margin(arm, Q: np.ndarray) -> np.ndarray:
    """Smallest distance to a joint limit per sample, rad."""
    return np.minimum(Q - arm.lower_limits, arm.upper_limits - Q).min(axis=1)


def handle_axis_candidates(task: Task, btask: BaseTask):
    """Handle axes (base frame) to grasp along: the result's, else a few to choose from.

    Prismatic without a slip axis: the two directions across the travel;
    planar: the normal and two in-plane directions.
    """
    if btask.handle_axis is not None:
        return [btask.handle_axis]
    base_R_world = btask.base_R_world
    if task.base == "prismatic":
        d = base_R_world @ np.asarray(task.constraint.direction, float)
        d /= np.linalg.norm(d)
        u = perpendicular(d)
        return [u, cross(d, u)]
    n = base_R_world @ np.asarray(task.constraint.normal, float)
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


#: Tilts of the grasp about the closing axis (tool y), rad: flat pads hold a cylinder at any.
GRASP_TILTS = (math.radians(30), -math.radians(30), math.radians(60), -math.radians(60))


def grasp_family(axes, approach_hint: np.ndarray, tool_slip_axis: np.ndarray):
    """[(base_R_tool, the handle's axis in the tool frame)]: the whole family of grasps.

    Flat pads hold a cylindrical handle turned about its own axis (the 16 of
    :func:`grasp_orientations`) and tilted about the closing axis (tool y) by
    :data:`GRASP_TILTS`: ``base_R_tool = R R_y(phi)`` keeps the handle on the
    base axis, now along ``R_y(-phi) x`` in the tool frame, the approach tilted
    towards it. The first four untilted grasps come first (today's start set),
    then the tilted ones by how well their approach points along
    ``approach_hint``, then the other untilted ones. Arms whose slip axis is
    not the tool's x get no tilts.
    """
    rotations = np.array(grasp_orientations(axes, approach_hint))             # (m, 3, 3)
    untilted = [(R, tool_slip_axis) for R in rotations]
    if not np.allclose(tool_slip_axis, [1.0, 0.0, 0.0]):
        return untilted
    c, s = np.cos(GRASP_TILTS), np.sin(GRASP_TILTS)
    zero, one = np.zeros_like(c), np.ones_like(c)
    R_y = np.stack([np.stack([c, zero, s], -1), np.stack([zero, one, zero], -1),
                    np.stack([-s, zero, c], -1)], axis=1)                       # (tilts, 3, 3)
    tilted = (rotations[None] @ R_y[:, None]).reshape(-1, 3, 3)                # tilt-major
    axis = np.repeat(R_y.transpose(0, 2, 1) @ tool_slip_axis, len(rotations), axis=0)
    order = np.argsort(np.round(-(tilted[:, :, 2] @ approach_hint), 9), kind="stable")
    return untilted[:4] + [(tilted[i], axis[i]) for i in order] + untilted[4:]


def strategy_grasps(task: Task, btask: BaseTask, strategy: Strategy, settings: PlanSettings, arm,
                    hint: np.ndarray, tool_slip_axis: np.ndarray) -> list:
    """The grasps ``strategy`` tries, in order: :func:`grasp_family`; for slip, the pull's line
    within atan(mu) of the finger travel first (:func:`execute.pull_cone.cone_ranked`)."""
    grasps = grasp_family(handle_axis_candidates(task, btask), hint, tool_slip_axis)
    if strategy.name == "slip":
        mu = task_mu(task, settings.grip)
        grasps = cone_ranked(grasps, task, btask, arm.tool_finger_axis, settings.grip, mu,
                             bounded=strategy.hand_turns)
    return grasps


def swept_against_obstacles(task: Task, strategy: Strategy, settings: PlanSettings) -> bool:
    """Whether ``strategy``'s grasps are the friction cone's (:func:`execute.pull_cone.cone_sweep`: slip
    on a turning handle), each hand, still or on the schedule, swept against the moving obstacles first."""
    return strategy.name == "slip" and cone_sweep(task, settings.grip, task_mu(task, settings.grip),
                                                  bounded=strategy.hand_turns) is not None


def hand_blocked(task: Task, arm, strategy: Strategy, settings: PlanSettings, environment) -> bool:
    """Whether a slip hand whose grasps are the cone's (:func:`swept_against_obstacles`) meets
    ``environment``'s obstacles (world frame; None: none) from every one, wherever the base stands
    (:meth:`execute.hand_contact.HandSweeps.every_grasp_blocked`); False for other strategies."""
    if environment is None or not swept_against_obstacles(task, strategy, settings):
        return False
    hint = np.array([1.0, 0.0, 0.0])  # the order of the grasps does not matter here, only the set
    return HAND_SWEEPS.every_grasp_blocked(
        task, arm, environment, lambda btask: strategy_grasps(task, btask, strategy, settings, arm, hint,
                                                               arm.tool_slip_axis), strategy)


def choose_start(cache, task: Task, btask: BaseTask, strategy: Strategy,
                 settings: PlanSettings, contact=None) -> Start | None:
    """The start configuration whose coarse plan of the whole path scores best."""
    starts, _ = choose_starts(cache, task, btask, strategy, settings, contact=contact)
    return starts[0] if starts else None


def choose_starts(cache, task: Task, btask: BaseTask, strategy: Strategy,
                  settings: PlanSettings, first: int = 0, contact=None) -> tuple[list[Start], int]:
    """Candidate starts, best coarse plan first, and the grasp index to go on from.

    Tries grasp orientations from index ``first`` of :func:`grasp_orientations`
    until ``settings.start_candidates`` reach IK clear of the arm itself and
    of the environment (``contact``: an :class:`execute.environment_check.EnvironmentCheck`
    or None). Candidates whose coarse plan
    was dropped (it could not beat the best) come last, in the order they were
    tried: fallbacks should the best one's fine pass fail.
    """
    arm = cache.arm
    ik = cache.diff_ik(settings.position_tol, settings.orientation_tol_deg)
    Q_lib, P_lib, R_lib = cache.seed_library()
    p0 = btask.positions[0]
    hint = p0 - arm.shoulder_position
    hint /= np.linalg.norm(hint) + 1e-12
    x = task_progress(btask, strategy, settings)
    path = _CoarsePath(cache, ik, strategy, btask, knot_indices(x, settings.coarse_spacing),
                       knot_indices(x), np.r_[0.0, np.cumsum(btask.dt)], settings, contact)
    seed_position_error = np.linalg.norm(P_lib - p0, axis=1)
    R_lib_rows = R_lib.reshape(len(R_lib), 9)  # trace(R_lib^T R0) = R_lib_rows @ R0.ravel()
    best = None
    scored, dropped = [], []
    tried = 0
    grasps = strategy_grasps(task, btask, strategy, settings, arm, hint, ik.tool_slip_axis)
    hand = HandContact(contact) if contact is not None else None
    swept_hand = swept_against_obstacles(task, strategy, settings)  # meets a moving leaf wherever it stands
    index = first
    while index < len(grasps) and tried < settings.start_candidates:
        R0, axis = grasps[index]
        index += 1
        if hand is not None and (hand.touches(p0, R0) or (
                swept_hand and HAND_SWEEPS.touching(task, btask, hand, strategy, R0) is not None)):
            continue
        angle = np.arccos(np.clip((R_lib_rows @ R0.ravel() - 1) / 2, -1, 1))
        distance = seed_position_error / 0.2 + angle / 1.0
        nearest = np.argpartition(distance, 2)[:2]
        q0 = None
        for seed in nearest[np.argsort(distance[nearest])]:
            q, converged = ik.solve_pose(Q_lib[seed], p0, R0)
            if converged:
                q0 = q
                break
        if q0 is None or not _clear(cache, contact, q0, 0):
            continue
        tried += 1
        with ik.holding(axis):
            candidate = _coarse_plan(path, q0, R0, beat=best.quality if best is not None and best.coarse_ok
                                     else None)
        if candidate is None:
            dropped.append(Start(q0, R0, False, -math.inf, axis))
            continue
        scored.append(candidate)
        if best is None or candidate.key > best.key:
            best = candidate
    if best is not None and not best.coarse_ok:
        scored, dropped = _closer_look(path, scored)
    scored.sort(key=lambda start: start.key, reverse=True)  # stable: ties keep the first tried
    return scored + dropped, index


def _closer_look(path: _CoarsePath, failed: list[Start]) -> tuple[list[Start], list[Start]]:
    """(scored, dropped) when no coarse plan met the tolerances: the candidates clear of
    contacts planned again, smallest errors first, a chunk that misses tracked again at the
    fine pass's knots, until one meets the tolerances; the others follow as they were.

    A coarse step of a fast turn of the hand (6 deg and 1 cm, the wrist turning fast) or
    of a wipe's turn-round is too long to linearise: a start that holds the path then
    misses at the coarse knots only (the Panda's full-revolution vertical crank: every
    rigid start did). Only then is the closer look paid for, and only until it finds one.
    """
    for i, start in enumerate(sorted(failed, key=lambda start: start.quality, reverse=True)):
        if start.quality <= -1e3:  # in contact: no closer look helps
            break
        with path.ik.holding(start.tool_slip_axis):
            candidate = _coarse_plan(path, start.q, start.base_R_tool, None, refine=True)
        if candidate.coarse_ok:
            return [candidate] + [other for other in failed if other is not start], []
    return failed, []


def _clear(cache, contact, q, k: int) -> bool:
    """Whether ``q`` at sample ``k`` touches neither the arm itself nor the environment."""
    return not cache.self_collision.in_collision(q) and not (
        contact is not None and contact.in_contact(q, k))


@dataclass(frozen=True)
class _CoarsePath:
    """What every candidate's coarse plan shares: the cache and its IK, the
    strategy, the task in the base frame, the coarse knots and the fine pass's
    knots (sample indices), the sample times (s), the settings, the
    environment's check (or None)."""
    cache: object
    ik: object
    strategy: Strategy
    btask: BaseTask
    coarse: np.ndarray
    fine: np.ndarray
    t: np.ndarray
    settings: PlanSettings
    contact: object = None

    def track(self, q, targets, knots, q_post):
        """(Tracked at ``knots`` from ``q`` towards the strategy's ``targets`` (every sample),
        its position errors (m), its orientation errors (rad))."""
        ik, strategy, btask = self.ik, self.strategy, self.btask
        targets = strategy.at(targets, knots)
        tracked = ik.track(q, strategy, btask.positions[knots], targets, np.diff(self.t[knots]),
                           self.settings.max_time_scale, q_post=q_post)
        position_error = np.linalg.norm(tracked.poses[:, :3, 3] - btask.positions[knots], axis=1)
        return tracked, position_error, strategy.orientation_errors(tracked.poses[:, :3, :3], targets,
                                                                    ik.tool_slip_axis)


def _running(path: _CoarsePath, tracked, knots, margin: float, manipulability: float, speed: float):
    """The running (joint-limit margin / pi, manipulability, peak speed / limit) with the
    chunk ``tracked`` at ``knots``."""
    arm = path.cache.arm
    speeds = np.abs(np.diff(tracked.Q, axis=0)) / (np.diff(path.t[knots])[:, None] * arm.velocity_limits)
    return (min(margin, float(joint_margin(arm, tracked.Q).min()) / math.pi),
            min(manipulability, float(tracked.manipulability().min())), max(speed, float(speeds.max())))


def _score(margin: float, manipulability: float, speed: float) -> float:
    """A coarse plan's quality from its running terms (:func:`_running`)."""
    return margin + 5.0 * manipulability - 0.01 * max(speed - 1.0, 0.0)


def _coarse_plan(path: _CoarsePath, q0, R0, beat: float | None, chunk: int = 8,
                 refine: bool = False) -> Start | None:
    """Track the path from ``q0`` at the coarse knots and score it (a :class:`Start`).

    ``beat``: the quality of the best coarse plan that met the tolerances so
    far. Every term of the quality is a running minimum (joint-limit margin,
    manipulability, minus the peak speed), so once the path so far scores
    ``beat`` or less, or misses the tolerances, the candidate cannot win and
    is dropped (None) without tracking the rest. ``refine``: a chunk of coarse
    knots that misses is tracked again at the fine pass's knots (while the
    candidate may still beat ``beat``) before it counts as a miss
    (:func:`_closer_look`). A plan
    whose configuration at the end of a chunk is not :func:`_clear` never
    meets the tolerances.
    """
    cache, ik, strategy, btask, settings = path.cache, path.ik, path.strategy, path.btask, path.settings
    coarse, contact = path.coarse, path.contact
    arm = cache.arm
    position_tol, orientation_tol = settings.position_tol, math.radians(settings.orientation_tol_deg)
    targets = strategy.targets(strategy.turn(btask), R0, ik.tool_slip_axis)
    q, pos_err, orientation_err, margin, manipulability, speed = q0, 0.0, 0.0, math.inf, math.inf, 0.0
    ok, clear = True, True
    for begin in range(0, len(coarse) - 1, chunk):
        knots = coarse[begin:begin + chunk + 1]
        tracked, position_error, orientation_error = path.track(q, targets, knots, q0)
        running = _running(path, tracked, knots, margin, manipulability, speed)
        if refine and (position_error.max() >= 3 * position_tol or orientation_error.max() >= 3 * orientation_tol) \
                and (beat is None or _score(*running) > beat):  # it may still win: look closer
            knots = np.union1d(knots, path.fine[(path.fine > knots[0]) & (path.fine < knots[-1])])
            tracked, position_error, orientation_error = path.track(q, targets, knots, q0)
            running = _running(path, tracked, knots, margin, manipulability, speed)
        margin, manipulability, speed = running
        q = tracked.Q[-1]
        clear = clear and _clear(cache, contact, q, int(knots[-1]))
        pos_err = max(pos_err, float(position_error.max()))
        orientation_err = max(orientation_err, float(orientation_error.max()))
        ok = clear and pos_err < 3 * position_tol and orientation_err < 3 * orientation_tol
        quality = _score(margin, manipulability, speed)
        if beat is not None and (not ok or quality <= beat):
            return None
    if len(coarse) == 1:  # a one-sample path: nothing to track
        ok, quality = True, float(joint_margin(arm, q0[None]).min()) / math.pi
    if not ok:
        quality = -pos_err / position_tol - orientation_err / orientation_tol - (0.0 if clear else 1e3)
    return Start(q0, R0, ok, quality, ik.tool_slip_axis)
