"""EnvironmentClearanceCheck: an arm through an obstacle fails; the planned path and no environment pass."""

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
from candidates import door_candidate, with_path

from execute.checks.environment import EnvironmentClearanceCheck
from execute.checks.self_collision import SelfCollisionCheck
from execute.environment import Environment, Obstacle
from execute.environment_check import EnvironmentCheck


def test_the_planned_path_is_clear_of_the_door(panda):
    candidate = door_candidate(panda)
    check = EnvironmentClearanceCheck(0.05)
    assert check.failures(candidate) == [] and check.checks >= 2


def test_no_environment_passes_with_no_checks(panda):
    check = EnvironmentClearanceCheck(0.05)
    assert check.failures(door_candidate(panda, environment=False)) == [] and check.checks == 0


def test_a_box_on_the_tool_path_fails_where_the_arm_reaches_it(panda):
    candidate = door_candidate(panda)
    k = len(candidate.fine.Q) - 1   # the door's end, 0.42 m from its start
    world_p_tool = candidate.fine.P[k]   # base at the world origin: base frame = world frame
    box = Obstacle("test box", np.array([0.03, 0.03, 0.03]), pin.SE3(np.eye(3), world_p_tool).homogeneous)
    contact = EnvironmentCheck(panda, Environment([box], np.array([-1.0, 0, 0]), "test"),
                               candidate.problem.world_T_base)
    Q = candidate.fine.Q.copy()
    Q[:k] = Q[0]          # the arm waits at the start, clear of the box, then jumps onto it
    assert not contact.in_contact(Q[0], 0)
    moved = with_path(candidate, Q)
    moved = replace(moved, problem=replace(moved.problem, contact=contact))
    [failure] = EnvironmentClearanceCheck(0.05).failures(moved)
    assert failure.sample == k
    assert failure.why.endswith("would touch the test box (closer than 10 mm)")



@pytest.mark.parametrize("fraction", [0.3, 0.6, 1.0])
def test_with_no_obstacle_moving_it_checks_the_self_collision_checks_samples_with_the_same_verdict(panda, fraction):
    """A box grazing the tool's path (its centre 4 cm off it): the check on the samples the
    self-collision check derived finds what a walk of its own finds, at the same sample."""
    candidate = door_candidate(panda, "rigid")
    k = int(fraction * (len(candidate.fine.Q) - 1))
    centre = candidate.fine.P[k] + np.array([0.0, 0.0, 0.04])
    box = Obstacle("test box", np.array([0.02, 0.02, 0.02]), pin.SE3(np.eye(3), centre).homogeneous)
    contact = EnvironmentCheck(panda, Environment([box], np.array([-1.0, 0, 0]), "test"),
                               candidate.problem.world_T_base)
    candidate = replace(candidate, problem=replace(candidate.problem, contact=contact))
    own = contact.first_along(candidate.fine.Q, 0.05)                  # its own walk
    SelfCollisionCheck(0.05).failures(candidate)                       # derives the joint samples
    check = EnvironmentClearanceCheck(0.05)
    failures = check.failures(candidate)
    assert ("joint_samples", 0.05) in candidate.derived and check.checks == own[2]
    assert [failure.sample for failure in failures] == ([] if own[0] is None else [own[0]])
