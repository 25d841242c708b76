"""GripCheck: a grip beyond the gripper's rating, or no grip window, fails; the planned grip passes."""

from dataclasses import replace

import numpy as np
from candidates import door_candidate

from execute.checks.grip import GripCheck
from execute.grip import grip_profile


def test_the_planned_grip_passes(panda):
    candidate = door_candidate(panda)
    assert candidate.grip.window_ok and candidate.grip.within_rating
    assert GripCheck().failures(candidate) == []


def test_a_grip_over_the_rating_fails_where_it_first_is(panda):
    candidate = door_candidate(panda)
    grip = candidate.grip
    rating = 0.5 * float(grip.force_N.max())
    world_positions = candidate.fine.P   # the base at the world origin
    weak = grip_profile("slip", candidate.t, world_positions, candidate.problem.task.mu_k,
                        replace(candidate.problem.settings.grip, min_force_N=panda.limits.grip_min_N,
                                max_force_N=rating))
    assert np.allclose(weak.force_N, grip.force_N) and not weak.within_rating
    [failure] = GripCheck().failures(replace(candidate, grip=weak))
    assert failure.sample == int(np.flatnonzero(grip.force_N > rating)[0])
    assert f"more than the gripper's {rating:g} N continuous rating" in failure.why


def test_no_window_fails(panda):
    candidate = door_candidate(panda)
    closed = replace(candidate, grip=replace(candidate.grip, window_ok=False))
    [failure] = GripCheck().failures(closed)
    assert failure.why.startswith("no grip force both holds the handle and lets it turn")
