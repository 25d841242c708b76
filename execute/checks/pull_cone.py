"""Check: a slip plan's pull stays within atan(mu) of the finger travel wherever the handle turns in the hand."""

from __future__ import annotations

import math

import numpy as np

from execute.problem import Candidate
from execute.pull_cone import PullCone, line_angles, pull_forces, pull_sweep, turn_about, turning_samples
from execute.slip_schedule import half_width
from execute.trajectory import Failure


def plan_cone(candidate: Candidate) -> PullCone:
    """The pull against the finger travel along ``candidate``'s timed path (:mod:`execute.pull_cone`),
    derived once per candidate (:meth:`~execute.problem.Candidate.once`): the check and the metrics
    both ask. See :func:`derive_cone`."""
    return candidate.once("pull_cone", derive_cone)


def derive_cone(candidate: Candidate) -> PullCone:
    """The pull against the finger travel along ``candidate``'s timed path (:mod:`execute.pull_cone`).

    Base frame throughout: the pull from the task's path (the mechanism's motion; the fine
    pass follows it within the tolerance, and its sub-millimetre misses would be taken for
    turns of the tangent where the hand comes to rest) at the plan's times; the finger
    travel from the fine pass's tool rotations; the handle's turn in the hand
    is the twist about the tool's slip axis of ``tool_R_handle[k] = R_tool[k]^T
    R_handle[k] R_tool[0]`` (the handle held along the slip axis at the start).
    """
    problem, fine, grip = candidate.problem, candidate.fine, candidate.grip
    arm, settings = problem.arm, problem.settings.grip
    tool_slip_axis = np.asarray(candidate.start.tool_slip_axis, float)
    turning = turning_samples(candidate.t, turn_in_hand(candidate))
    pulls = pull_forces(candidate.t, problem.btask.positions, settings.load_force_N, settings.handle_mass_kg)
    angle = line_angles(pulls, fine.R @ arm.tool_finger_axis)
    sweep = pull_sweep(pulls[turning], fine.R[0] @ tool_slip_axis)
    return PullCone(angle, turning, grip.mu, sweep)


def turn_in_hand(candidate: Candidate) -> np.ndarray:
    """(N,) rad: the handle's turn in the hand about the tool's slip axis since the start, the
    twist of ``tool_R_handle[k] = R_tool[k]^T R_handle[k] R_tool[0]`` (base frame rotations of
    the fine pass and the task; the handle held along the slip axis at the start); derived once
    per candidate."""
    return candidate.once("turn_in_hand", derive_turn_in_hand)


def derive_turn_in_hand(candidate: Candidate) -> np.ndarray:
    """:func:`turn_in_hand`, computed."""
    fine = candidate.fine
    tool_R_handle = fine.R.transpose(0, 2, 1) @ candidate.problem.btask.R_handle @ fine.R[0]
    return turn_about(tool_R_handle, np.asarray(candidate.start.tool_slip_axis, float))


def _what_holds(candidate: Candidate, cone: PullCone) -> str:
    """The end of the cone's refusal: what would hold the pull."""
    schedule = candidate.problem.strategy.schedule
    if schedule is None:
        return (f"the pull sweeps {math.degrees(cone.sweep):.0f} deg, a still hand holds at most "
                f"2 atan(mu) = {math.degrees(2 * cone.limit):.0f} deg and is planned for at most "
                f"2 alpha = {math.degrees(2 * half_width(cone.mu)):.0f} deg")
    return (f"the hand turns by the slip schedule, which keeps the pull within {math.degrees(schedule.alpha):.1f} "
            f"deg of the finger travel of a grasp turned onto the schedule's start, and this grasp is not")


class PullConeCheck:
    """Slip plans only: a rigid grasp does not let the handle turn, so static friction holds
    a pull in any direction up to the grip's rating (:class:`~execute.checks.grip.GripCheck`)."""

    def failures(self, candidate: Candidate) -> list[Failure]:
        if candidate.problem.strategy.name != "slip":
            return []
        cone = plan_cone(candidate)
        outside = np.flatnonzero(cone.outside)
        if len(outside) == 0:
            return []
        k, task, (worst, angle) = int(outside[0]), candidate.problem.task, cone.largest
        percent = 100.0 * worst / max(len(cone.angle) - 1, 1)
        why = (f"the pull on the turning handle lies {math.degrees(cone.angle[k]):.1f} deg from the finger "
               f"travel (up to {math.degrees(angle):.1f} deg, at {percent:.0f}% of the path), beyond "
               f"atan(mu) = {math.degrees(cone.limit):.1f} deg (mu {cone.mu:.3g}, {candidate.grip.mu_source}): "
               f"flat pads let it slide out; {_what_holds(candidate, cone)}")
        return [Failure(k, float(candidate.t[k]), task.describe_sample(k), why)]
