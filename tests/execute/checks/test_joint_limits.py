"""JointLimitCheck: positions, speeds and accelerations past the arm's limits fail; the planned path passes."""

from dataclasses import replace

import numpy as np
import pytest
from candidates import door_candidate, with_path

from execute.checks.joint_limits import JointLimitCheck


@pytest.fixture(scope="module")
def candidate(panda):
    return door_candidate(panda)


def test_the_planned_timed_path_passes(candidate):
    assert JointLimitCheck().failures(candidate) == []


def test_a_joint_past_its_upper_limit_fails_at_that_sample(candidate, panda):
    Q = candidate.fine.Q.copy()
    Q[250, 3] = panda.upper_limits[3] + 0.01
    [failure, *_] = JointLimitCheck().failures(with_path(candidate, Q))
    assert failure.sample == 250
    assert failure.why.startswith(f"joint {panda.joint_names[3]} outside its position limits")


def test_the_same_path_in_half_the_time_exceeds_a_speed_limit(candidate, panda):
    timing = candidate.timing
    fast = replace(candidate, timing=replace(timing, t=timing.t / 3))   # 3x the speed, 9x the acceleration
    failures = JointLimitCheck().failures(fast)
    whats = {what for what in ("velocity", "acceleration") if any(what in f.why for f in failures)}
    assert whats == {"velocity", "acceleration"}
    velocity = np.abs(np.diff(candidate.fine.Q, axis=0)) / np.diff(timing.t / 3)[:, None]
    assert (velocity / panda.velocity_limits).max() > 1   # independently: the speeds are past the limits
