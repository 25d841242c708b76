"""Check: a slip plan's hand follows its slip schedule about the slip axis, and the handle does slip."""

from __future__ import annotations

import numpy as np

from execute.checks.pull_cone import turn_in_hand
from execute.problem import Candidate
from execute.pull_cone import turn_about, turning_samples
from execute.trajectory import Failure

#: How far (deg) a slip plan's hand may leave its planned turn about the slip axis (the
#: rollout's tolerance, execute.physics.settings): none where the hand keeps still, the slip
#: schedule's (execute.slip_schedule) where it turns. Further, the hand turns the handle with
#: it at a slip plan's grip, which passes less than the handle's torque (execute.grip), or
#: turns the finger travel out of the friction cone.
HAND_TURN_TOLERANCE_DEG = 5.0


def slip_axis_turn(candidate: Candidate) -> tuple[np.ndarray, np.ndarray]:
    """((N,) rad the hand's turn about the slip axis since the start, that axis (3,), base frame,
    unit: the tool's slip axis at the start); derived once per candidate (the check and the
    slip metrics both ask)."""
    return candidate.once("slip_axis_turn", derive_slip_axis_turn)


def derive_slip_axis_turn(candidate: Candidate) -> tuple[np.ndarray, np.ndarray]:
    """:func:`slip_axis_turn`, computed."""
    R = candidate.fine.R
    axis = R[0] @ np.asarray(candidate.start.tool_slip_axis, float)
    axis = axis / np.linalg.norm(axis)
    return turn_about(R, axis), axis


def planned_hand_turn(candidate: Candidate, axis: np.ndarray) -> np.ndarray:
    """(N,) rad: the slip plan's own turn of the hand about ``axis`` (base frame, unit): its
    targets' where the strategy turns the hand (:class:`~execute.strategies.BoundedSlip`), else 0."""
    if candidate.problem.strategy.hand_turns:
        return turn_about(candidate.targets, axis)
    return np.zeros(len(candidate.fine.R))


class SlipHandCheck:
    """Slip plans only: the tool's turn about the slip axis (base frame, from the start) within
    :data:`HAND_TURN_TOLERANCE_DEG` of the plan's own (0 for a still hand) at every sample; and,
    where the mechanism turns the handle, the handle turns in the fingers somewhere (faster than
    :data:`~execute.pull_cone.TURNING_RATE`): a slip plan whose hand turns with the handle all the
    way is a rigid plan at a slip plan's grip, and is refused as one."""

    def failures(self, candidate: Candidate) -> list[Failure]:
        if candidate.problem.strategy.name != "slip":
            return []
        task, t = candidate.problem.task, candidate.t
        turn, axis = slip_axis_turn(candidate)
        planned = planned_hand_turn(candidate, axis)
        off = np.degrees(np.abs(turn - planned))
        beyond = np.flatnonzero(off > HAND_TURN_TOLERANCE_DEG)
        if len(beyond):
            k = int(beyond[0])
            if candidate.problem.strategy.schedule is None:
                why = (f"the hand turns {np.degrees(np.abs(turn)).max():.1f} deg about the slip axis (steering "
                       f"clear or following the handle); a slip plan keeps it within "
                       f"{HAND_TURN_TOLERANCE_DEG:g} deg, so that the handle turns in the fingers")
            else:
                why = (f"the hand turns {np.degrees(turn[k]):.1f} deg about the slip axis where the slip "
                       f"schedule turns it {np.degrees(planned[k]):.1f} deg (off by up to {off.max():.1f} deg, "
                       f"tolerance {HAND_TURN_TOLERANCE_DEG:g} deg): the pull leaves the friction cone")
            return [Failure(k, float(t[k]), task.describe_sample(k), why)]
        handle_turns = turning_samples(t, turn_about(candidate.problem.btask.R_handle, axis)).any()
        if handle_turns and not turning_samples(t, turn_in_hand(candidate)).any():
            return [Failure(0, float(t[0]), task.describe_sample(0),
                            "the handle never turns in the fingers (the hand turns with it all the way): "
                            "a rigid plan at a slip plan's grip, which passes less than the handle's torque")]
        return []
