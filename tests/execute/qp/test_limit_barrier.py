"""LimitBarrier: inside the zone near a limit it adds ``weight (dq - gain push)^2`` (finite differences
of H and f), pushing the joint away from the limit; away from the limits it adds nothing."""

import numpy as np

from execute.qp.limit_barrier import LimitBarrier

LOWER, UPPER = np.array([-1.0, -2.0, -3.0]), np.array([1.0, 2.0, 3.0])


def _barrier():
    return LimitBarrier(LOWER, UPPER, LOWER, UPPER, weight=0.1, gain=0.2)


def test_away_from_the_limits_it_adds_nothing():
    H, f = np.eye(3), np.zeros(3)
    _barrier().add_to(H, f, np.zeros(3))
    assert np.array_equal(H, np.eye(3)) and np.array_equal(f, np.zeros(3))


def test_near_a_limit_it_adds_the_cost_of_pushing_back_into_the_zone():
    barrier = _barrier()
    q = np.array([-0.95, 0.0, 2.9])     # joint 0 near its lower limit, joint 2 near its upper
    push = np.clip(q, barrier.zone_low, barrier.zone_high) - q
    assert push[0] > 0 and push[1] == 0 and push[2] < 0
    H, f = np.zeros((3, 3)), np.zeros(3)
    barrier.add_to(H, f, q)

    def cost(dq):
        near = push != 0
        return 0.5 * np.sum(0.1 * near * (dq - 0.2 * push) ** 2)

    h = 1e-5
    gradient = [(cost(h * e) - cost(-h * e)) / (2 * h) for e in np.eye(3)]
    curvature = [(cost(h * e) - 2 * cost(0 * e) + cost(-h * e)) / h ** 2 for e in np.eye(3)]
    assert np.allclose(f, gradient, atol=1e-10)
    assert np.allclose(np.diag(H), curvature, atol=1e-6) and np.count_nonzero(H - np.diag(np.diag(H))) == 0
    step = -f / np.maximum(np.diag(H), 1e-300)
    assert step[0] > 0 and step[2] < 0        # away from each limit


def test_the_zone_is_a_tenth_of_the_range_at_most_0_3_rad():
    barrier = _barrier()
    assert np.allclose(barrier.zone_low - LOWER, [0.2, 0.3, 0.3])
    assert np.allclose(UPPER - barrier.zone_high, [0.2, 0.3, 0.3])
