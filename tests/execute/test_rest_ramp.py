"""The rest-to-rest ramp (execute.rest_ramp) against integration and its closed form."""

import numpy as np
import pytest

from execute.rest_ramp import RAMP_TIME_S, REST_SPEED, at_rest_ends, ramp_bound, ramp_speed


def test_ramp_speed_is_constant_jerk_then_constant_acceleration():
    # Integrate a = min(J t, a_max) from rest and compare speed at equal travel.
    jerk, a_max, dt = 50.0, 5.0, 1e-5
    t = np.arange(0, 0.5, dt)
    acceleration = np.minimum(jerk * t, a_max)
    speed = np.cumsum(acceleration) * dt
    travel = np.cumsum(speed) * dt
    assert ramp_speed(travel[::1000], a_max, jerk) == pytest.approx(speed[::1000], rel=2e-3, abs=1e-6)


def test_ramp_bound_of_a_constant_speed_joint_is_the_jerk_limited_start():
    # One joint at 0.5 rad/s throughout: near each end s'^2 <= (v(p) / 0.5)^2 with
    # J = 4 v / T^2 and p the travel from that end; nowhere else a bound. The acceleration
    # limit is never reached within the ramp's travel (a^3 / 6 J^2 > v T).
    t = np.linspace(0.0, 2.0, 201)
    speed, acceleration = 0.5, np.array([20.0])
    Q = (speed * t)[:, None]
    dq = np.full_like(Q, speed)
    bound = ramp_bound(t, Q, dq, acceleration)
    jerk = 4 * speed / RAMP_TIME_S**2
    travel = np.minimum(speed * t, speed * (t[-1] - t))
    near = (t <= RAMP_TIME_S) | (t >= t[-1] - RAMP_TIME_S)
    expected = (np.cbrt(jerk) / 2 * np.cbrt(6 * travel) ** 2 / speed) ** 2
    np.testing.assert_allclose(bound[near], expected[near], rtol=1e-9, atol=1e-15)
    assert bound[0] == 0.0 and bound[-1] == 0.0
    assert np.all(np.isinf(bound[~near]))


def test_a_joint_at_rest_at_the_ends_is_not_held():
    # A minimum-jerk joint is at rest at both ends (speed below REST_SPEED there): no bound.
    t = np.linspace(0.0, 5.0, 501)
    b = t / 5.0
    Q = (0.4 * (10 * b**3 - 15 * b**4 + 6 * b**5))[:, None]
    dq = np.gradient(Q, t, axis=0)
    assert np.abs(dq[[0, -1]]).max() < REST_SPEED
    bound = ramp_bound(t, Q, dq, np.array([5.0]))
    assert np.all(bound >= 1.0)  # s'^2 <= 1 binds first: the demonstrated timing is kept


def test_at_rest_ends_zeroes_only_the_ends_reached_at_rest():
    qdd = np.arange(12.0).reshape(4, 3) + 1.0
    out = at_rest_ends(qdd, np.array([0.0, 0.5, 0.5, 0.25]))
    assert np.all(out[0] == 0.0) and np.array_equal(out[1:], qdd[1:])
    assert np.array_equal(at_rest_ends(qdd, np.array([0.1, 0.5, 0.5, 0.0]))[:-1], qdd[:-1])
    assert qdd[0, 0] == 1.0  # the input is not changed
