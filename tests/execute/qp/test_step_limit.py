"""StepLimit: a step at its bound, timed at the slowest timing allowed, moves at exactly the velocity limit."""

import numpy as np

from execute.qp.step_limit import StepLimit


def test_a_step_at_the_bound_moves_at_the_velocity_limit(panda):
    dt = np.array([0.01, 0.02, 0.005])
    bound = StepLimit(panda.velocity_limits).bounds_along(dt, max_time_scale=10.0)
    assert bound.shape == (3, panda.nq)
    speed = bound / (10.0 * dt[:, None])             # the step over its slowest allowed duration
    assert np.allclose(speed, panda.velocity_limits)
