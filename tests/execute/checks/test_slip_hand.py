"""SlipHandCheck: a slip plan's hand follows its planned turn about the slip axis (none for a still
hand, the friction cone's schedule for a bounded one) within 5 deg, failing where it first leaves
it; a slip plan whose handle never turns in the fingers is refused as rigid; rigid plans are not judged."""

from dataclasses import replace

import numpy as np
import pytest
from candidates import DOOR, door_candidate

from execute.checks.slip_hand import HAND_TURN_TOLERANCE_DEG, SlipHandCheck
from execute.pull_cone import turn_about
from execute.slip_schedule import SlipSchedule
from execute.strategies import BoundedSlip
from slipkit.core.rotations import rotations_about_axis


@pytest.fixture(scope="module")
def bounded(panda):
    """The 90 deg door's slip plan whose hand turns by the cone's schedule (no still hand holds it)."""
    return door_candidate(panda, environment=False, bounded=True)


def test_a_still_hand_passes(panda):
    candidate = door_candidate(panda, door=dict(DOOR, degrees=40), environment=False)
    assert SlipHandCheck().failures(candidate) == []


def test_a_hand_that_turns_about_the_slip_axis_fails_where_it_passes_the_tolerance(panda):
    candidate = door_candidate(panda, door=dict(DOOR, degrees=40), environment=False)
    R = candidate.fine.R
    axis = R[0] @ candidate.start.tool_slip_axis
    turn = np.linspace(0.0, np.radians(12.0), len(R))           # 12 deg over the path
    turned = rotations_about_axis(axis, turn) @ R[0]
    [failure] = SlipHandCheck().failures(replace(candidate, fine=replace(candidate.fine, R=turned)))
    assert failure.sample == int(np.flatnonzero(np.degrees(turn) > HAND_TURN_TOLERANCE_DEG)[0])
    assert failure.why.startswith("the hand turns 12.0 deg about the slip axis")


def test_a_bounded_hand_follows_its_schedule_and_passes(bounded):
    assert SlipHandCheck().failures(bounded) == []
    schedule = bounded.problem.strategy.schedule
    R = bounded.fine.R
    axis = R[0] @ bounded.start.tool_slip_axis
    # the planned hand's turn (FK of the plan) is the schedule's, about the handle axis, within the tolerance
    sign = np.sign(axis @ (bounded.problem.btask.base_R_world @ schedule.axis))
    off = np.degrees(np.abs(sign * turn_about(R, axis) - schedule.hand_turn))
    assert off.max() < HAND_TURN_TOLERANCE_DEG
    assert np.degrees(np.ptp(schedule.hand_turn)) > 30.0        # it does turn: 90 deg less 2 alpha


def test_a_bounded_plan_whose_hand_keeps_still_fails_where_the_schedule_turns_it(bounded):
    R = bounded.fine.R
    still = np.broadcast_to(R[0], R.shape).copy()
    [failure] = SlipHandCheck().failures(replace(bounded, fine=replace(bounded.fine, R=still)))
    axis = R[0] @ bounded.start.tool_slip_axis
    planned = np.degrees(np.abs(turn_about(bounded.targets, axis)))
    assert failure.sample == int(np.flatnonzero(planned > HAND_TURN_TOLERANCE_DEG)[0])
    assert "where the slip schedule turns it" in failure.why


def test_a_slip_plan_whose_hand_turns_with_the_handle_all_the_way_is_refused_as_rigid(bounded):
    """A schedule that turns the hand by the door's whole turn: the hand follows it, so the first
    test passes, and the handle never turns in the fingers."""
    btask = bounded.problem.btask
    axis = bounded.problem.task.handle_axis
    door_turn = turn_about(bounded.problem.task.world_R_handle, axis)
    rigid = BoundedSlip(SlipSchedule(axis, door_turn, 0.4, float(np.ptp(door_turn))))
    targets = rigid.targets(rigid.turn(btask), bounded.start.base_R_tool, bounded.start.tool_slip_axis)
    problem = replace(bounded.problem, strategy=rigid)
    candidate = replace(bounded, problem=problem, targets=targets, fine=replace(bounded.fine, R=targets))
    [failure] = SlipHandCheck().failures(candidate)
    assert failure.why.startswith("the handle never turns in the fingers")


def test_rigid_plans_are_not_judged(panda):
    assert SlipHandCheck().failures(door_candidate(panda, "rigid")) == []
