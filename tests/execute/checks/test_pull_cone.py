"""PullConeCheck: a slip plan whose pull leaves atan(mu) of the finger travel fails, where it first
does and saying by how much; a narrow door's centred slip grasp and any rigid plan pass."""

import math

import numpy as np
import pinocchio as pin
import pytest
from candidates import DOOR, door_candidate

from execute.checks.pull_cone import PullConeCheck, plan_cone

NARROW = dict(DOOR, degrees=40)   # within 2 atan(0.58) = 60 deg


def independent_angles(candidate) -> np.ndarray:
    """(N,) deg between the door's tangent (closed form) and the finger travel by the URDF's FK."""
    arm, task = candidate.problem.arm, candidate.problem.task
    data = arm.model.createData()
    world_R_base = candidate.problem.world_T_base.rotation
    fingers = []
    for q in candidate.fine.Q:
        pin.framesForwardKinematics(arm.model, data, q)
        fingers.append(world_R_base @ data.oMf[arm.tool_frame_id].rotation @ arm.tool_finger_axis)
    tangent = task.constraint.tangent_at(task.coordinate)
    return np.degrees(np.arccos(np.clip(np.abs(np.sum(tangent * np.array(fingers), axis=1)), 0, 1)))


def test_a_door_wider_than_twice_atan_mu_fails_where_the_pull_first_leaves_the_cone(panda):
    candidate = door_candidate(panda)                    # 90 deg
    [failure] = PullConeCheck().failures(candidate)
    limit = math.degrees(math.atan(candidate.grip.mu))
    angles = independent_angles(candidate)
    assert angles[failure.sample] > limit - 0.5          # the load's inertia tilts the pull a little
    assert np.all(angles[:failure.sample] < limit + 0.5)
    cone = plan_cone(candidate)
    assert math.degrees(cone.sweep) == pytest.approx(90.0, abs=1.0)
    assert f"lies {math.degrees(cone.angle[failure.sample]):.1f} deg from the finger travel" in failure.why
    assert f"beyond atan(mu) = {limit:.1f} deg (mu {candidate.grip.mu:.3g}, default)" in failure.why
    worst, angle = cone.largest
    assert f"up to {math.degrees(angle):.1f} deg, at {100 * worst / (len(angles) - 1):.0f}% of the path" in failure.why
    assert "% of the path" in failure.where


def test_a_narrow_doors_centred_slip_grasp_keeps_the_pull_in_the_cone(panda):
    candidate = door_candidate(panda, door=NARROW, environment=False)
    assert PullConeCheck().failures(candidate) == []
    limit = math.degrees(math.atan(candidate.grip.mu))
    angles = independent_angles(candidate)
    assert angles.max() < limit
    assert angles.max() == pytest.approx(20.0, abs=2.0)  # centred: half the opening at both ends


def test_rigid_plans_are_not_judged_by_the_cone(panda):
    """The rigid hand turns with the door, so the pull keeps its angle to the finger travel (here
    beyond atan(mu)); the handle does not turn in the hand and static friction holds any direction."""
    candidate = door_candidate(panda, "rigid")
    angles = independent_angles(candidate)
    assert np.ptp(angles) < 1.0 and angles.min() > math.degrees(math.atan(candidate.grip.mu))
    assert PullConeCheck().failures(candidate) == []


def test_a_wide_doors_bounded_slip_plan_keeps_the_pull_within_alpha_of_the_turning_finger_travel(panda):
    """The 90 deg door, beyond a still hand: the hand turns by the schedule, so the pull (the door's
    tangent, closed form) stays within alpha = CONE_FRACTION atan(mu) of the finger travel (FK of the
    URDF) to the fine pass's tolerance, inside atan(mu); the handle still turns in the fingers."""
    from execute.checks.pull_cone import turn_in_hand
    from execute.slip_schedule import half_width

    candidate = door_candidate(panda, environment=False, bounded=True)
    assert PullConeCheck().failures(candidate) == []
    alpha = math.degrees(half_width(candidate.grip.mu))
    angles = independent_angles(candidate)
    assert angles.max() < alpha + 1.5 < math.degrees(math.atan(candidate.grip.mu))
    assert angles.max() > alpha - 1.5                    # on the cone's edge while the hand follows
    slip = np.degrees(np.ptp(turn_in_hand(candidate)))
    assert slip == pytest.approx(2 * alpha, abs=3.0)      # the handle turns 2 alpha in the fingers
