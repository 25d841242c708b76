"""The pull on a turning handle against the finger travel: the cone a slip grasp must keep.

While a handle turns about its own axis between two flat pads, both pads slide, in
opposite directions: their friction adds up to the couple ``2 mu N r`` and cancels as a
force. What is left to pass a pull ``f`` is the pads' normal forces, along the finger
travel ``y``, and the difference of the two pads' friction, ``mu |f . y|``, across it.
So the grasp holds only while the pull's line stays within ``atan(mu)`` of the finger
travel (``|f_plane| <= mu |f . y|``); a pull further over rolls the handle along one pad
or slides it out (docs/physics.md; MuJoCo shows it in tests/execute/physics/test_spin.py).
A handle that does not turn in the hand is held by static friction in any direction,
up to ``2 mu N`` (execute.grip), so the cone applies only where it turns.

**The pull.** ``f = F_load t + m_handle a``: the mechanism's resistance ``F_load``
(execute.grip's load) along the path's tangent ``t``, because a hinge's or a slide's
friction acts along its own motion and its joint takes every force across it; plus the
handle's inertia along the path's acceleration ``a`` (its centripetal part is below 3 %
of ``F_load`` at the benchmark's speeds). Only the pull's line matters: a pull along
``-y`` is carried by the other pad.

A still hand meets a door that turns the pull with it, so the pull sweeps the door's
opening ``D`` past a finger travel that stays put: the best grasp
(:func:`centred_finger_axis`) puts the finger travel in the middle of the sweep and still
has the pull ``D / 2`` off it at the ends. A still hand is planned where that is within
``alpha = CONE_FRACTION atan(mu)``, the margin the bounded schedule keeps too (a door opening
at most ``2 alpha``, 48 deg at mu 0.58); beyond it (a wider door, or a crank, whose pull
sweeps 360 deg) the slip plan's hand turns about the slip axis, but only as far as keeps the
pull within ``alpha`` (:func:`slip_schedule`, :mod:`execute.slip_schedule`); a drawer's pull
does not turn (and its handle does not turn in the hand).

Vectors are in one frame (the arm's base frame in the planner); angles in rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from execute.grip import GripSettings
from execute.slip_schedule import SlipSchedule, half_width, hand_schedule, line_angles_about
from slipkit.core.rotations import cross, perpendicular, rotations_about_axis, unit

#: Slower than this the handle's turn in the hand (rad/s) counts as held, not turning:
#: ten times the creep the rollout measures with the pads holding (0.1 deg/s).
TURNING_RATE = math.radians(1.0)
#: A handle whose turn in the hand spans less than this (rad) in all is held, whatever its rate:
#: the plan's orientation tolerance (1 deg). A hand held still on a handle nothing turns (a
#: drawer, a wipe) jitters by hundredths of a degree from sample to sample, which at 100 Hz
#: reads as turning faster than :data:`TURNING_RATE`; no slip is that small.
HELD_TURN = math.radians(1.0)


@dataclass(frozen=True)
class PullCone:
    """The pull's line against the finger travel at each sample of a plan."""

    angle: np.ndarray      # (N,) rad, between the pull's line and the finger travel
    turning: np.ndarray    # (N,) bool: the handle turns in the hand there
    mu: float              # the pads' friction coefficient the plan uses
    sweep: float           # rad, how far the pull turns about the handle axis while the handle turns

    @property
    def limit(self) -> float:
        """``atan(mu)``, rad: the largest angle the turning grasp holds."""
        return math.atan(self.mu)

    @property
    def outside(self) -> np.ndarray:
        """(N,) bool: the handle turns and the pull lies beyond the limit."""
        return self.turning & (self.angle > self.limit)

    @property
    def largest(self) -> tuple[int, float]:
        """(sample, angle in rad) of the largest angle while the handle turns; (0, 0.0) if it never does."""
        if not self.turning.any():
            return 0, 0.0
        k = int(np.argmax(np.where(self.turning, self.angle, -1.0)))
        return k, float(self.angle[k])


def pull_forces(t: np.ndarray, positions: np.ndarray, load_force_N: float, handle_mass_kg: float) -> np.ndarray:
    """(N, 3) the pull the hand passes to the handle, N: ``F_load t + m a`` (module docstring).

    ``t`` (N,) s, ``positions`` (N, 3) m, the grasp point. Where the point is at rest the
    tangent is the nearest moving sample's (the mechanism still resists there).
    """
    if len(t) < 2:
        return np.zeros((len(t), 3))
    velocity = np.gradient(positions, t, axis=0)
    speed = np.linalg.norm(velocity, axis=1)
    moving = np.flatnonzero(speed > 1e-9 * max(float(speed.max()), 1e-300))
    if len(moving) == 0:
        return np.zeros_like(positions)
    nearest = moving[np.clip(np.searchsorted(moving, np.arange(len(t))), 0, len(moving) - 1)]
    tangent = velocity[nearest] / speed[nearest, None]
    acceleration = np.gradient(velocity, t, axis=0) if len(t) > 2 else np.zeros_like(positions)
    return load_force_N * tangent + handle_mass_kg * acceleration


def line_angles(pulls: np.ndarray, finger_axes: np.ndarray) -> np.ndarray:
    """(N,) rad in [0, pi/2]: the angle between each pull's line and the finger travel
    (rows of (N, 3) or one (3,) axis); 0 where there is no pull."""
    size = np.linalg.norm(pulls, axis=1)
    cosine = np.abs(np.sum(pulls * finger_axes, axis=-1)) / np.where(size > 0, size, 1.0)
    return np.where(size > 0, np.arccos(np.clip(cosine, 0.0, 1.0)), 0.0)


def turn_about(R: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """(N,) signed angle (rad) about the unit ``axis`` of each rotation (N, 3, 3) relative
    to the first: the twist part of ``R_k R_0^T`` (a swing-twist split), unwrapped."""
    from scipy.spatial.transform import Rotation

    relative = Rotation.from_matrix(R) * Rotation.from_matrix(R[0]).inv()
    quat = relative.as_quat()                       # x, y, z, w
    return np.unwrap(2.0 * np.arctan2(quat[:, :3] @ axis, quat[:, 3]))


def turning_samples(t: np.ndarray, turn_in_hand: np.ndarray) -> np.ndarray:
    """(N,) bool: where the handle's turn in the hand (rad, (N,)) runs faster than :data:`TURNING_RATE`;
    nowhere when it spans no more than :data:`HELD_TURN` in all."""
    if len(t) < 2 or np.ptp(turn_in_hand) <= HELD_TURN:
        return np.zeros(len(t), dtype=bool)
    return np.abs(np.gradient(turn_in_hand, t)) > TURNING_RATE


def pull_sweep(pulls: np.ndarray, axis: np.ndarray) -> float:
    """How far the pulls' line (N, 3) turns about the unit ``axis``, rad, at most 2 pi: the
    range of its unwrapped angle about it (a door turning D: D; a drawer: 0; a crank: 2 pi).
    Lines, not vectors: a mechanism that stops and reverses flips the pull, not its line."""
    u = perpendicular(axis)
    if (np.hypot(pulls @ u, pulls @ cross(axis, u)) > 1e-12).sum() < 2:
        return 0.0
    return float(min(np.ptp(line_angles_about(pulls, axis)), 2 * math.pi))


def centred_finger_axis(pulls: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """(3,) the finger travel perpendicular to the unit ``axis`` (the handle's) whose largest
    angle to the pulls' lines (N, 3) is least: the middle of their sweep.

    The lines' angles about the axis, doubled, lie on a circle (a line and its reverse
    coincide); the finger travel points at the middle of the arc they cover, opposite the
    largest gap, and is then ``(2 pi - gap) / 4`` from the furthest line (exact for pulls
    perpendicular to the axis; pulls with a part along it only add to every angle alike
    in direction, so the middle stays the best).
    """
    u = perpendicular(axis)
    w = cross(axis, u)
    across = np.hypot(pulls @ u, pulls @ w) > 1e-12
    if not across.any():
        return u
    doubled = np.sort(np.mod(2 * np.arctan2(pulls[across] @ w, pulls[across] @ u), 2 * math.pi))
    gaps = np.diff(np.r_[doubled, doubled[0] + 2 * math.pi])
    widest = int(np.argmax(gaps))
    middle = doubled[(widest + 1) % len(doubled)] + (2 * math.pi - gaps[widest]) / 2
    psi = middle / 2
    return math.cos(psi) * u + math.sin(psi) * w


def centred(base_R_tool: np.ndarray, handle_axis: np.ndarray, finger_axis: np.ndarray,
            tool_finger_axis: np.ndarray) -> np.ndarray:
    """``base_R_tool`` turned about the unit ``handle_axis`` (base frame) by the least angle that
    puts its finger travel (``tool_finger_axis``, tool frame) on the line of ``finger_axis``."""
    y = base_R_tool @ tool_finger_axis
    delta = math.atan2(float(cross(y, finger_axis) @ handle_axis), float(y @ finger_axis))
    if abs(delta) > math.pi / 2:   # the other pad: the same line, a smaller turn
        delta -= math.copysign(math.pi, delta)
    return rotations_about_axis(handle_axis, np.array([delta]))[0] @ base_R_tool


@dataclass(frozen=True)
class HandSweep:
    """The pull on the turning handle as a slip plan's hand meets it: still, or turning by
    its :class:`~execute.slip_schedule.SlipSchedule` (then the pulls are turned back by the
    hand's turn: against them the hand is still)."""

    pulls: np.ndarray    # (M, 3) unit pulls where the handle turns, as the hand sees them
    finger: np.ndarray   # (3,) the centred finger travel (:func:`centred_finger_axis`), at the start
    sweep: float         # rad, how far the pull's line turns about the handle axis
    best: float          # rad, the centred grasp's largest angle between the pull and its finger travel
    schedule: SlipSchedule | None = None   # None: the hand keeps still


class _LastAnswer:
    """The last answer of a function of a task (and settings): tasks are frozen, and one plan
    asks the same task's once per placement's start search. Holds the task, so its identity
    is not reused while kept."""

    def __init__(self):
        self.key, self.value = None, None

    def get(self, task, settings, compute):
        if self.key is None or self.key[0] is not task or self.key[1] != settings:
            self.key, self.value = (task, settings), compute()
        return self.value


_PULLS, _STILL, _SCHEDULE, _SLIP = _LastAnswer(), _LastAnswer(), _LastAnswer(), _LastAnswer()


def _turning(task) -> np.ndarray | None:
    """(N,) bool where ``task``'s handle turns (in the world), None where it never does or has no axis."""
    if task.handle_axis is None or len(task.t) < 2:
        return None
    turning = turning_samples(task.t, turn_about(task.world_R_handle, unit(task.handle_axis)))
    return turning if turning.any() else None


def _task_pulls(task, grip: GripSettings) -> np.ndarray:
    """(N, 3) :func:`pull_forces` along ``task``'s grasp path with ``grip``'s load and handle mass
    (world frame, N); the last task's are kept (the sweeps and the schedule all ask)."""
    return _PULLS.get(task, grip, lambda: pull_forces(task.t, task.tool_position, grip.load_force_N,
                                                      grip.handle_mass_kg))


def _sweep(pulls: np.ndarray, axis: np.ndarray, schedule: SlipSchedule | None = None) -> HandSweep:
    finger = centred_finger_axis(pulls, axis)
    return HandSweep(pulls, finger, pull_sweep(pulls, axis), float(line_angles(pulls, finger).max()), schedule)


def still_hand_sweep(task, grip: GripSettings) -> HandSweep | None:
    """What a still slip grasp meets along ``task`` (an ``execute.task.Task``: ``t``,
    ``tool_position``, ``world_R_handle``, ``handle_axis``), in the world frame; None where the
    handle never turns (a drawer, a wipe) or has no axis. The last task's answer is kept."""
    def compute():
        turning = _turning(task)
        if turning is None:
            return None
        pulls = _task_pulls(task, grip)
        return _sweep(unit(pulls[turning]), unit(task.handle_axis))
    return _STILL.get(task, grip, compute)


def still_hand_can_hold(task, grip: GripSettings, mu: float) -> bool:
    """Whether a slip grasp whose hand keeps still about the handle axis holds ``task`` between
    flat pads with the bounded schedule's margin: the centred grasp has the pull within
    ``alpha = CONE_FRACTION atan(mu)`` everywhere (:func:`~execute.slip_schedule.half_width`: the
    sweep at most ``2 alpha``). The same margin both ways: a door a still hand holds only at the
    cone's edge (60 deg at mu 0.58, the edge 60.2) is a bounded schedule's."""
    swept = still_hand_sweep(task, grip)
    return swept is None or swept.best <= half_width(mu)


def slip_schedule(task, grip: GripSettings, mu: float) -> SlipSchedule | None:
    """The hand's turn about the handle axis that keeps ``task``'s pull within
    ``alpha = CONE_FRACTION atan(mu)`` of the finger travel (:func:`execute.slip_schedule.hand_schedule`
    on the pull line's angle at every sample, world frame); None where a still hand holds
    (:func:`still_hand_can_hold`: nothing changes there) or the handle never turns."""
    def compute():
        if still_hand_can_hold(task, grip, mu):
            return None
        axis = unit(task.handle_axis)
        pulls = _task_pulls(task, grip)
        h = hand_schedule(line_angles_about(pulls, axis), half_width(mu))
        return SlipSchedule(axis, h - h[0], half_width(mu), still_hand_sweep(task, grip).sweep)
    return _SCHEDULE.get(task, (grip, mu), compute)


def slip_sweep(task, grip: GripSettings, mu: float) -> HandSweep | None:
    """What the slip plan's hand meets along ``task``: the still hand's sweep where it holds,
    else the pulls as the hand turning by :func:`slip_schedule` sees them (turned back by
    its turn), their centred finger travel and largest angle (within ``alpha`` where the
    pull is across the handle axis). None where the handle never turns."""
    def compute():
        still, schedule = still_hand_sweep(task, grip), slip_schedule(task, grip, mu)
        if still is None or schedule is None:
            return still
        turning = np.flatnonzero(_turning(task))
        pulls = _task_pulls(task, grip)[turning]
        return _sweep(unit(schedule.counter_rotated(pulls, turning)), schedule.axis, schedule)
    return _SLIP.get(task, (grip, mu), compute)


def planned_sweep(task, grip: GripSettings, mu: float, bounded: bool = True) -> HandSweep | None:
    """The sweep the slip plan's hand meets: :func:`slip_sweep`, or the still hand's where
    ``bounded`` is False (``PlanSettings.bounded_slip``); None where the handle never turns."""
    return slip_sweep(task, grip, mu) if bounded else still_hand_sweep(task, grip)


def cone_sweep(task, grip: GripSettings, mu: float, bounded: bool = True) -> HandSweep | None:
    """The sweep that decides a slip plan's grasps (:func:`planned_sweep`): None where the handle
    never turns, or where even the centred grasp has the pull beyond ``atan(mu)`` (no grasp holds
    it). Where it is not None only grasps within the cone are tried (:func:`cone_ranked`), and
    each one's hand is swept along the path against the moving obstacles first
    (:mod:`execute.hand_contact`)."""
    swept = planned_sweep(task, grip, mu, bounded)
    return None if swept is None or swept.best > math.atan(mu) else swept


def cone_ranked(grasps: list, task, btask, tool_finger_axis: np.ndarray, grip: GripSettings, mu: float,
                bounded: bool = True) -> list:
    """The slip strategy's grasps (``[(base_R_tool, tool handle axis)]``, base frame) ranked by the cone,
    for ``task`` seen from the base as ``btask`` (``execute.task.base_task``).

    The handle turns in the slip plan's hand as the mechanism turns (``task.world_R_handle``)
    less the hand's own turn (none, or :func:`slip_schedule`'s). Where it does, each grasp's
    largest angle between the pull and its finger travel (:func:`slip_sweep`: the pulls as
    the hand sees them) is what the grasp risks: first every grasp turned about the handle
    to the middle of the pull's sweep (:func:`centred`, in the family's order, repeats
    dropped), then those of the family within ``atan(mu)`` by their largest angle (stable: ties
    keep the family's order; the others the cone check would refuse).
    The pull is :func:`pull_forces` at the demonstrated pace with ``grip``'s load and handle
    mass. The family stays as it is where the handle does not turn, and where even the
    centred grasp has the pull beyond ``atan(mu)`` (a pull along the handle axis: no grasp
    holds it; the plan is refused by :class:`~execute.checks.pull_cone.PullConeCheck`).
    ``bounded`` False: the hand keeps still whatever the sweep (``PlanSettings.bounded_slip``).
    """
    swept = cone_sweep(task, grip, mu, bounded)
    if swept is None:
        return grasps
    pulls, finger = swept.pulls @ btask.base_R_world.T, btask.base_R_world @ swept.finger
    centred_grasps, seen = [], set()
    for R, tool_axis in grasps:
        handle = R @ tool_axis
        turned = centred(R, handle / np.linalg.norm(handle), finger, tool_finger_axis)
        key = tuple(np.round(turned, 6).ravel()) + tuple(np.round(tool_axis, 6))
        if key not in seen:
            seen.add(key)
            centred_grasps.append((turned, tool_axis))
    fingers = np.array([R @ tool_finger_axis for R, _ in grasps])              # (m, 3)
    worst = np.arccos(np.clip(np.abs(pulls @ fingers.T).min(axis=0), 0.0, 1.0))
    order = np.argsort(np.round(worst, 6), kind="stable")
    return centred_grasps + [grasps[i] for i in order if worst[i] <= math.atan(mu)]
