"""How the hand holds the handle: the three strategies as objects.

Each strategy says what the tool's orientation must do along the path (its
*targets*), how far a tool rotation is from what the strategy asks (its *orientation error*), and
which rotation cost term it puts in the differential-IK QP (:mod:`execute.qp`):

- :data:`RIGID`: the hand turns with the handle. Targets: the tool rotation
  at every sample, ``base_R_tool[k] = R_handle[k] base_R_tool[0]`` (N, 3, 3).
  QP term: :class:`~execute.qp.rigid_rotation.RigidRotation`, the full orientation error.
- :data:`SLIP`: the hand keeps its orientation about the slip axis and lets
  the handle turn in the fingers. Target: the world slip axis in the base
  frame, signed as the tool's slip axis at the start (3,). QP term:
  :class:`~execute.qp.slip_axis_alignment.SlipAxisAlignment`, the tool's slip
  axis ``a = R a_tool`` onto it, rotation about ``a`` kept light.
- :class:`BoundedSlip` (named ``"slip"`` too): slip where no still hand holds the
  pull (:mod:`execute.slip_schedule`): the hand turns about the slip axis by the
  schedule, ``base_R_tool[k] = Rot(axis, h(k) - h(0)) base_R_tool[0]`` (N, 3, 3), and
  the handle turns in the fingers for the rest. QP term: the full orientation, as rigid.
- :data:`HELD_SLIP` (named ``"slip"`` too): slip where the mechanism never turns the
  handle (a drawer, a wipe): the hand is held still in full, ``base_R_tool[k] =
  base_R_tool[0]``, tracked as rigid is. Its turn about the slip axis would only turn the
  handle in the fingers against nothing, which the checks refuse (beyond 5 deg, or once the
  pull is off the finger travel); the light cost of :data:`SLIP` let the wrist drift there.
- :data:`FREE`: the orientation is the arm's to choose. No target; QP term:
  :class:`~execute.qp.wrist_still.WristStill`, a light cost on turning.

Rotations are in the arm's base frame; errors in rad.
"""

from __future__ import annotations

import numpy as np

from execute.exceptions import ExecuteError
from execute.grip import task_mu
from execute.pull_cone import slip_schedule, still_hand_sweep
from execute.qp.rigid_rotation import RigidRotation
from execute.qp.slip_axis_alignment import SlipAxisAlignment
from execute.qp.wrist_still import WristStill


class Strategy:
    """One way of holding the handle (see the module docstring)."""

    #: ``"rigid"``, ``"slip"`` or ``"free"`` (slipkit.core.vocabulary.STRATEGIES).
    name: str = ""
    #: The hand turns (with the handle, or by a slip schedule): targets are per sample,
    #: and the hand's turn counts as progress along the path (execute.knots).
    hand_turns: bool = False
    #: The friction cone's schedule a slip hand turns by (:class:`BoundedSlip`), else None.
    schedule = None

    def turn(self, btask) -> np.ndarray | None:
        """(N, 3, 3) how the hand turns from the start, base frame (``btask``: an
        ``execute.task.BaseTask``); None where it does not follow a turn."""
        return None

    def targets(self, base_R_turn: np.ndarray | None, base_R_tool0: np.ndarray, tool_slip_axis: np.ndarray):
        """The orientation targets along the path, from the start's tool rotation
        (``base_R_turn``: :meth:`turn`)."""
        return None

    def at(self, targets, samples):
        """The targets at ``samples`` (indices), in the form :meth:`DiffIK.track` takes."""
        return targets[samples] if self.hand_turns else targets

    def orientation_errors(self, base_R_tool: np.ndarray, targets, tool_slip_axis: np.ndarray) -> np.ndarray:
        """(N,) how far each tool rotation (N, 3, 3) misses what the strategy asks, rad."""
        return np.zeros(len(base_R_tool))

    def orientation_cost(self, orientation_tol: float, still_weight: float, tool_slip_axis: np.ndarray):
        """The QP's rotation term (:mod:`execute.qp`) for this strategy."""
        return WristStill(orientation_tol, still_weight)

    def world_slip_axis(self, world_R_base: np.ndarray, targets, tool_slip_axis: np.ndarray) -> np.ndarray | None:
        """The world axis the tool's slip axis is kept parallel to (slip only)."""
        return None

    def __repr__(self) -> str:
        return f"<strategy {self.name}>"


class Rigid(Strategy):
    name = "rigid"
    hand_turns = True

    def turn(self, btask):
        return btask.R_handle

    def targets(self, base_R_turn, base_R_tool0, tool_slip_axis):
        return base_R_turn @ base_R_tool0

    def orientation_errors(self, base_R_tool, targets, tool_slip_axis):
        relative = np.einsum("nji,njk->nik", targets, base_R_tool)
        cos = np.clip((np.trace(relative, axis1=1, axis2=2) - 1) / 2, -1, 1)
        return np.arccos(cos)

    def orientation_cost(self, orientation_tol, still_weight, tool_slip_axis):
        return RigidRotation(orientation_tol)


class Slip(Strategy):
    name = "slip"

    def targets(self, base_R_turn, base_R_tool0, tool_slip_axis):
        return base_R_tool0 @ tool_slip_axis

    def orientation_errors(self, base_R_tool, targets, tool_slip_axis):
        a = base_R_tool @ tool_slip_axis
        return np.arccos(np.clip(np.abs(a @ targets), -1, 1))

    def orientation_cost(self, orientation_tol, still_weight, tool_slip_axis):
        return SlipAxisAlignment(orientation_tol, still_weight, tool_slip_axis)

    def world_slip_axis(self, world_R_base, targets, tool_slip_axis):
        return world_R_base @ targets


class BoundedSlip(Slip):
    """Slip whose hand turns about the slip axis by ``schedule`` (an
    :class:`~execute.slip_schedule.SlipSchedule`: the least turn that keeps the pull within
    the friction cone), tracked in full like :class:`Rigid`; the handle turns in the fingers
    by the rest of the mechanism's turn."""

    hand_turns = True

    def __init__(self, schedule):
        self.schedule = schedule

    def turn(self, btask):
        return self.schedule.rotations(btask.base_R_world)

    targets = Rigid.targets
    orientation_errors = Rigid.orientation_errors
    orientation_cost = Rigid.orientation_cost

    def world_slip_axis(self, world_R_base, targets, tool_slip_axis):
        return world_R_base @ targets[0] @ tool_slip_axis


class HeldSlip(Slip):
    """Slip where the mechanism never turns the handle: the hand held still in full (module
    docstring), tracked like :class:`Rigid` with no turn."""

    hand_turns = True

    def turn(self, btask):
        return np.broadcast_to(np.eye(3), (len(btask.positions), 3, 3))

    targets = Rigid.targets
    orientation_errors = Rigid.orientation_errors
    orientation_cost = Rigid.orientation_cost
    world_slip_axis = BoundedSlip.world_slip_axis


class Free(Strategy):
    name = "free"


RIGID, SLIP, HELD_SLIP, FREE = Rigid(), Slip(), HeldSlip(), Free()

#: The strategies by name.
BY_NAME = {strategy.name: strategy for strategy in (RIGID, SLIP, FREE)}


def strategy_named(name: str) -> Strategy:
    """The :data:`BY_NAME` object for ``"rigid"``, ``"slip"`` or ``"free"``; an unknown name is an
    :class:`~execute.exceptions.ExecuteError` naming the key."""
    if name not in BY_NAME:
        raise ExecuteError(f"unknown strategy '{name}' (one of {', '.join(BY_NAME)})", key="strategy")
    return BY_NAME[name]


def strategy_for(name: str, task, settings) -> Strategy:
    """The strategy ``name`` plans ``task`` (an ``execute.task.Task``) with under ``settings``
    (``execute.settings.PlanSettings``): :func:`strategy_named`'s, except slip where no still hand
    holds the pull (:func:`execute.pull_cone.slip_schedule`) and ``settings.bounded_slip``:
    a :class:`BoundedSlip`; and slip where the handle never turns (no sweep,
    :func:`execute.pull_cone.still_hand_sweep`): :data:`HELD_SLIP`."""
    if name != "slip":
        return strategy_named(name)
    if still_hand_sweep(task, settings.grip) is None:
        return HELD_SLIP
    if settings.bounded_slip:
        schedule = slip_schedule(task, settings.grip, task_mu(task, settings.grip))
        if schedule is not None:
            return BoundedSlip(schedule)
    return SLIP

