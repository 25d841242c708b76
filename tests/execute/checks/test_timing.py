"""TimingCheck: a path that needs more than the allowed time scale fails, naming the joint; one within passes."""

from dataclasses import replace

import numpy as np
import pytest
from candidates import door_candidate

from execute.checks.timing import TimingCheck


@pytest.fixture(scope="module")
def candidate(panda):
    return door_candidate(panda)


def test_a_path_within_the_time_scale_passes(candidate):
    assert candidate.timing.time_scale <= candidate.problem.settings.max_time_scale
    assert TimingCheck().failures(candidate) == []


def test_speed_beyond_the_cap_names_the_joint_that_needs_most(candidate, panda):
    cap = 0.5 * candidate.timing.required_scale   # the demonstrated timing needs twice the cap
    tight = replace(candidate, problem=replace(candidate.problem,
                                               settings=replace(candidate.problem.settings, max_time_scale=cap)))
    [failure] = TimingCheck().failures(tight)
    speed_needed = candidate.timing.speed_needed
    k, i = np.unravel_index(np.argmax(speed_needed), speed_needed.shape)
    assert failure.sample == k + 1
    assert failure.why.startswith(f"joint {panda.joint_names[i]} velocity limit")
    assert f"{candidate.timing.required_scale:.1f}x the demonstrated time" in failure.why


def test_a_time_optimal_timing_beyond_the_cap_names_the_acceleration_limit(candidate):
    # Speed alone fits the cap; the timing, acceleration-limited, does not.
    cap = (candidate.timing.required_scale + candidate.timing.time_scale) / 2
    assert candidate.timing.required_scale < cap < candidate.timing.time_scale
    tight = replace(candidate, problem=replace(candidate.problem,
                                               settings=replace(candidate.problem.settings, max_time_scale=cap)))
    [failure] = TimingCheck().failures(tight)
    assert "acceleration limit" in failure.why
