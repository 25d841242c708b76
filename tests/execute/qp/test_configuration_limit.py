"""ConfigurationLimit: the step bounds land exactly on the guarded joint limits."""

import numpy as np

from execute.qp.configuration_limit import ConfigurationLimit


def test_a_step_at_either_bound_lands_on_the_guarded_limit(panda):
    limit = ConfigurationLimit(panda, guard=1e-4)
    assert np.allclose(limit.q_min - panda.lower_limits, 1e-4)
    assert np.allclose(panda.upper_limits - limit.q_max, 1e-4)
    q = np.random.default_rng(0).uniform(limit.q_min, limit.q_max)
    low, high = limit.bounds(q)
    assert np.all(low < 0) and np.all(high > 0)      # inside: standing still is allowed
    assert np.allclose(q + low, limit.q_min) and np.allclose(q + high, limit.q_max)
