"""Time-optimal retiming (execute.timing) against closed forms and finite differences."""

import numpy as np
import pytest

from execute.timing import REST_SPEED, retime, uniform_scale


def _min_jerk(n, duration):
    t = np.linspace(0.0, duration, n)
    s = t / duration
    return t, 10 * s**3 - 15 * s**4 + 6 * s**5


def _finite_differences(t, Q):
    h = np.diff(t)
    velocity = np.diff(Q, axis=0) / h[:, None]
    acceleration = 2 * np.diff(velocity, axis=0) / (h[1:] + h[:-1])[:, None]
    return velocity, acceleration


def test_bang_bang_line_matches_the_closed_form():
    # One joint along a straight line, demonstrated far too fast: the fastest
    # rest-to-rest motion is accelerate at a, cruise at v, brake at a:
    # T = L / v + v / a (when L > v^2 / a).
    length, v, a = 2.0, 1.0, 4.0
    t_demo = np.linspace(0.0, 0.5, 501)
    Q = (length * t_demo / t_demo[-1])[:, None]
    timing = retime(t_demo, Q, np.array([v]), np.array([a]), margin=0.0)
    assert timing.method == "toppra"
    assert timing.duration_s == pytest.approx(length / v + v / a, rel=0.01)


def test_slow_demonstration_keeps_its_timing():
    t_demo, b = _min_jerk(501, 5.0)
    Q = np.column_stack([0.3 * b, -0.2 * b])
    timing = retime(t_demo, Q, np.array([2.0, 2.0]), np.array([10.0, 10.0]))
    # The demonstration starts and ends at rest: its timing is kept throughout.
    assert timing.duration_s == pytest.approx(5.0, abs=1e-6)
    assert np.allclose(timing.t, t_demo, atol=1e-6) and np.all(timing.path_speed > 0.99999)
    assert timing.kept_fraction == pytest.approx(1.0)


def test_a_demonstration_ending_in_motion_is_brought_to_rest():
    t_demo = np.linspace(0.0, 2.0, 201)
    Q = np.column_stack([0.2 * t_demo])          # 0.2 rad/s from start to end
    timing = retime(t_demo, Q, np.array([1.0]), np.array([1.0]))
    assert timing.qd[0, 0] == 0.0 and timing.qd[-1, 0] == 0.0
    # Accelerating to 0.2 rad/s at up to 0.97 rad/s^2 and braking again: at
    # least 2 x 0.2 / 0.97 / 2 = 0.21 s longer than the demonstration.
    assert timing.duration_s >= 2.0 + 0.2 / 0.97 - 1e-3


@pytest.mark.parametrize("acceleration", [30.0, 3.0, 0.5])
def test_limits_hold_by_finite_differences_and_no_longer_than_uniform(acceleration):
    t_demo, b = _min_jerk(501, 5.0)
    Q = np.column_stack([np.sin(3 * k * b + 0.3) for k in range(1, 8)])
    velocity_limit, acceleration_limit = np.full(7, 2.0), np.full(7, acceleration)
    timing = retime(t_demo, Q, velocity_limit, acceleration_limit)
    velocity, accel = _finite_differences(timing.t, Q)
    assert np.all(np.abs(velocity) <= velocity_limit * 1.001)
    assert np.all(np.abs(accel) <= acceleration_limit * 1.01)
    # Uniform scaling, computed here from finite differences of the demonstration.
    demo_velocity, demo_accel = _finite_differences(t_demo, Q)
    scale = max(1.0, np.max(np.abs(demo_velocity) / velocity_limit),
                np.sqrt(np.max(np.abs(demo_accel) / acceleration_limit)))
    assert timing.duration_s <= scale * 5.0
    assert timing.uniform_scaling_duration_s == pytest.approx(scale * 5.0, rel=0.05)
    # Never faster than demonstrated.
    assert np.all(np.diff(timing.t) >= np.diff(t_demo) * (1 - 1e-9))


def test_reported_velocity_and_acceleration_match_finite_differences():
    t_demo, b = _min_jerk(501, 5.0)
    Q = np.column_stack([np.sin(2 * b), np.cos(3 * b)])
    timing = retime(t_demo, Q, np.full(2, 1.0), np.full(2, 2.0))
    velocity, accel = _finite_differences(timing.t, Q)
    midpoint_qd = (timing.qd[1:] + timing.qd[:-1]) / 2
    assert np.allclose(velocity, midpoint_qd, atol=0.01 * 1.0)
    assert np.allclose(accel, timing.qdd[1:-1], atol=0.1 * 2.0)
    assert np.abs(timing.qd[[0, -1]]).max() <= REST_SPEED  # rest to rest


def test_uniform_scale_closed_form():
    dq = np.array([[2.0, 0.5]])
    ddq = np.array([[1.0, 16.0]])
    # Speed asks 2x, acceleration sqrt(16 / 4) = 2x as well; limits (1, 1), (1, 4).
    assert uniform_scale(dq, ddq, np.array([1.0, 1.0]), np.array([1.0, 4.0])) == pytest.approx(2.0)
    assert uniform_scale(dq / 10, ddq / 100, np.ones(2), np.full(2, 4.0)) == 1.0
