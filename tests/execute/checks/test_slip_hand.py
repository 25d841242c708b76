"""SlipHandStillCheck: a slip plan whose hand turns about the slip axis beyond 5 deg fails where it
first does; a still hand passes, and rigid plans are not judged."""

from dataclasses import replace

import numpy as np
from candidates import DOOR, door_candidate

from execute.checks.slip_hand import HAND_STILL_TOLERANCE_DEG, SlipHandStillCheck
from slipkit.core.rotations import rotations_about_axis


def test_a_still_hand_passes(panda):
    candidate = door_candidate(panda, door=dict(DOOR, degrees=40), environment=False)
    assert SlipHandStillCheck().failures(candidate) == []


def test_a_hand_that_turns_about_the_slip_axis_fails_where_it_passes_the_tolerance(panda):
    candidate = door_candidate(panda, door=dict(DOOR, degrees=40), environment=False)
    R = candidate.fine.R
    axis = R[0] @ candidate.start.tool_slip_axis
    turn = np.linspace(0.0, np.radians(12.0), len(R))           # 12 deg over the path
    turned = rotations_about_axis(axis, turn) @ R[0]
    [failure] = SlipHandStillCheck().failures(replace(candidate, fine=replace(candidate.fine, R=turned)))
    assert failure.sample == int(np.flatnonzero(np.degrees(turn) > HAND_STILL_TOLERANCE_DEG)[0])
    assert failure.why.startswith("the hand turns 12.0 deg about the slip axis")


def test_rigid_plans_are_not_judged(panda):
    assert SlipHandStillCheck().failures(door_candidate(panda, "rigid")) == []
