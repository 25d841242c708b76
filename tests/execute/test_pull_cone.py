"""execute.pull_cone against closed forms: a door turning D sweeps the pull D, a drawer 0, a
crank 360; the centred finger travel is D / 2 from the furthest pull; grasps are ranked by it."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from execute.grip import GripSettings
from execute.pull_cone import (
    TURNING_RATE,
    PullCone,
    centred,
    centred_finger_axis,
    cone_ranked,
    line_angles,
    pull_forces,
    pull_sweep,
    slip_schedule,
    slip_sweep,
    still_hand_can_hold,
    still_hand_sweep,
    turn_about,
    turning_samples,
)
from execute.slip_schedule import CONE_FRACTION, half_width
from execute.start_search import grasp_family
from slipkit.core.constraints import Hinge
from slipkit.core.rotations import rotations_about_axis

AXIS = np.array([0.0, 0.0, 1.0])
Y = np.array([0.0, 1.0, 0.0])


def door(degrees: float, n: int = 401, radius: float = 0.3, duration: float = 5.0):
    """Times, grasp points and handle rotations of a door (hinge on z) opened at constant speed."""
    hinge = Hinge(np.zeros(3), AXIS, radius, np.array([1.0, 0.0, 0.0]))
    angle = np.linspace(0.0, math.radians(degrees), n)
    return np.linspace(0.0, duration, n), hinge.point_at(angle), hinge.turn(angle), hinge.tangent_at(angle)


@pytest.mark.parametrize("degrees", [10.0, 45.0, 80.0, 150.0])
def test_a_door_turning_d_sweeps_the_pull_d_and_the_centred_finger_travel_is_d_over_2_from_its_ends(degrees):
    t, points, _, tangent = door(degrees)
    pulls = pull_forces(t, points, 10.0, 0.0)
    # central differences of a circle point along its tangent; the two ends lag half a step
    np.testing.assert_allclose(pulls[1:-1], 10.0 * tangent[1:-1], atol=1e-9)
    np.testing.assert_allclose(pulls[[0, -1]], 10.0 * tangent[[0, -1]], atol=10.0 * math.radians(degrees) / len(t))
    step = degrees / (len(t) - 1)          # the one-sided differences at the ends: half a step each
    assert math.degrees(pull_sweep(pulls, AXIS)) == pytest.approx(degrees - step, abs=1e-6)
    finger = centred_finger_axis(pulls, AXIS)
    assert abs(finger @ AXIS) < 1e-12
    assert math.degrees(line_angles(pulls, finger).max()) == pytest.approx((degrees - step) / 2, abs=1e-6)
    # the middle of the sweep: along the pull at half the opening
    middle = Hinge(np.zeros(3), AXIS, 0.3, np.array([1.0, 0.0, 0.0])).tangent_at(math.radians(degrees / 2))
    assert abs(finger @ middle) == pytest.approx(1.0, abs=1e-6)
    # no other finger travel about the axis does better (a grid)
    grid = np.radians(np.arange(0.0, 180.0, 0.5))
    others = np.stack([np.cos(grid), np.sin(grid), np.zeros_like(grid)], 1)
    best = min(line_angles(pulls, other).max() for other in others)
    assert line_angles(pulls, finger).max() <= best + 1e-9


def test_a_drawer_sweeps_nothing_and_a_crank_sweeps_360_deg_whatever_the_finger_travel():
    t = np.linspace(0.0, 4.0, 201)
    drawer = np.outer(0.3 * t / 4.0, [-1.0, 0.0, 0.0])
    pulls = pull_forces(t, drawer, 10.0, 0.5)
    assert pull_sweep(pulls, Y) == 0.0
    assert line_angles(pulls, centred_finger_axis(pulls, Y)).max() == pytest.approx(0.0, abs=1e-6)
    t, points, _, _ = door(360.0, n=721)
    pulls = pull_forces(t, points, 10.0, 0.0)
    assert math.degrees(pull_sweep(pulls, AXIS)) == pytest.approx(360.0 - 0.5, abs=1e-6)  # less a step
    for finger in (np.array([1.0, 0, 0]), Y, np.array([1.0, 1.0, 0]) / math.sqrt(2)):
        assert math.degrees(line_angles(pulls, finger).max()) == pytest.approx(90.0, abs=0.3)


def test_a_door_that_stops_and_turns_back_sweeps_its_line_once():
    angle = np.radians(np.r_[np.linspace(0, 50, 101), np.linspace(50, 20, 61)[1:]])
    hinge = Hinge(np.zeros(3), AXIS, 0.3, np.array([1.0, 0.0, 0.0]))
    t = np.linspace(0.0, 5.0, len(angle))
    pulls = pull_forces(t, hinge.point_at(angle), 10.0, 0.0)
    # within a step (0.5 deg) at the start and at the stop, where the differences are one-sided or zero;
    # the pull's vector flips there (by 180 deg), its line does not
    assert math.degrees(pull_sweep(pulls, AXIS)) == pytest.approx(50.0, abs=1.0)


def test_the_pull_is_the_load_along_the_tangent_plus_the_handles_inertia():
    """Uniform circular motion: ``F t + m a`` with ``a = -omega^2 R`` towards the centre."""
    omega, radius, m, load = 0.5, 0.3, 0.5, 10.0
    t = np.linspace(0.0, 2.0, 2001)
    points = radius * np.stack([np.cos(omega * t), np.sin(omega * t), np.zeros_like(t)], 1)
    tangent = np.stack([-np.sin(omega * t), np.cos(omega * t), np.zeros_like(t)], 1)
    expected = load * tangent - m * omega ** 2 * points
    np.testing.assert_allclose(pull_forces(t, points, load, m)[2:-2], expected[2:-2], atol=1e-5)


def test_at_rest_the_pull_lies_along_the_nearest_motion():
    t = np.linspace(0.0, 1.0, 11)
    points = np.zeros((11, 3))
    points[5:, 0] = np.linspace(0.0, 0.1, 6)      # still for half the time, then along x
    pulls = pull_forces(t, points, 10.0, 0.0)
    np.testing.assert_allclose(pulls[:4], np.tile([10.0, 0.0, 0.0], (4, 1)))


def test_line_angles_against_the_dot_product():
    pulls = np.array([[1.0, 0, 0], [-2.0, 0, 0], [0, 3.0, 0], [1.0, math.sqrt(3), 0], [0, 0, 0]])
    angles = np.degrees(line_angles(pulls, np.array([1.0, 0, 0])))
    np.testing.assert_allclose(angles, [0.0, 0.0, 90.0, 60.0, 0.0], atol=1e-9)


def test_turn_about_an_axis_is_the_twist_and_ignores_a_swing():
    angles = np.linspace(0.0, 3 * math.pi, 50)                  # past pi: unwrapped
    np.testing.assert_allclose(turn_about(rotations_about_axis(AXIS, angles), AXIS), angles, atol=1e-9)
    swing = rotations_about_axis(np.array([1.0, 0, 0]), np.linspace(0, 1.0, 10))
    np.testing.assert_allclose(turn_about(swing, AXIS), 0.0, atol=1e-12)


def test_turning_samples_by_the_rate_of_the_turn():
    t = np.linspace(0.0, 2.0, 201)
    turn = np.where(t < 1.0, math.radians(0.5) * t, math.radians(0.5) + math.radians(5.0) * (t - 1.0))
    turning = turning_samples(t, turn)
    assert not turning[t < 0.95].any() and turning[t > 1.05].all()


def test_a_turn_in_the_hand_within_the_orientation_tolerance_is_held_however_fast_it_jitters():
    """A hand held still jitters from sample to sample: 0.03 deg at 100 Hz reads as several deg/s,
    above TURNING_RATE at most samples, yet spans well under 1 deg in all: held. A turn at 5 deg/s
    that stops at 0.9 deg is held too; one that goes on to 2 deg turns while it runs."""
    t = np.linspace(0.0, 2.0, 201)
    jitter = math.radians(0.03) * np.random.default_rng(3).standard_normal(len(t))
    assert (np.abs(np.gradient(jitter, t)) > TURNING_RATE).mean() > 0.5
    assert np.degrees(np.ptp(jitter)) < 0.5 and not turning_samples(t, jitter).any()
    assert not turning_samples(t, np.minimum(math.radians(5.0) * t, math.radians(0.9))).any()
    turning = turning_samples(t, np.minimum(math.radians(5.0) * t, math.radians(2.0)))
    assert turning[t < 0.39].all() and not turning[t > 0.41].any()


def test_the_cone_is_atan_mu_and_only_where_the_handle_turns():
    angle = np.radians([10.0, 40.0, 40.0, 25.0])
    cone = PullCone(angle, np.array([True, True, False, True]), mu=0.6, sweep=0.0)
    assert cone.limit == pytest.approx(math.atan(0.6))
    np.testing.assert_array_equal(cone.outside, [False, True, False, False])
    assert cone.largest == (1, pytest.approx(math.radians(40.0)))
    assert PullCone(angle, np.zeros(4, bool), 0.6, 0.0).largest == (0, 0.0)


def test_centred_turns_the_grasp_about_the_handle_onto_the_finger_line_by_the_least_angle():
    rng = np.random.default_rng(3)
    for _ in range(20):
        psi = rng.uniform(-math.pi, math.pi)
        R = rotations_about_axis(AXIS, np.array([psi]))[0] @ np.array([[0, 0, 1.0], [0, 1.0, 0], [-1.0, 0, 0]])
        target = rotations_about_axis(AXIS, np.array([rng.uniform(-math.pi, math.pi)]))[0] @ Y
        turned = centred(R, AXIS, target, Y)
        assert abs(abs((turned @ Y) @ target) - 1.0) < 1e-12            # the finger travel on the line
        np.testing.assert_allclose(turned @ np.array([1.0, 0, 0]), R @ np.array([1.0, 0, 0]), atol=1e-12)
        relative = turned @ R.T
        assert np.arccos(np.clip((np.trace(relative) - 1) / 2, -1, 1)) <= math.pi / 2 + 1e-9


def _tasks(degrees: float):
    """A door's task and the same seen from a base at the world's origin (``base_task``'s fields)."""
    t, points, R_handle, _ = door(degrees, n=301)
    task = SimpleNamespace(t=t, tool_position=points, world_R_handle=R_handle, handle_axis=AXIS)
    return task, SimpleNamespace(positions=points, R_handle=R_handle, handle_axis=AXIS, dt=np.diff(t),
                                 base_R_world=np.eye(3))


def test_cone_ranked_puts_the_centred_grasps_first_then_the_family_within_the_cone_by_its_largest_angle():
    """A 40 deg door, which a still hand holds (within 2 alpha = 72 deg at mu 1): the centred grasps
    have the pull 20 deg off at the ends; then every grasp of the family within atan(mu) = 45 deg,
    by its largest angle, and none beyond (the cone check would refuse it)."""
    task, btask = _tasks(40.0)
    grasps = grasp_family([AXIS], np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    ranked = cone_ranked(grasps, task, btask, Y, GripSettings(), mu=1.0)
    t = np.r_[0.0, np.cumsum(btask.dt)]
    pulls = pull_forces(t, btask.positions, 10.0, 0.5)
    worst = [math.degrees(line_angles(pulls, R @ Y).max()) for R, _ in ranked]
    assert worst[0] == pytest.approx(20.0, abs=0.1)
    centred_count = sum(1 for w in worst if abs(w - worst[0]) < 1e-6)
    inside = [R for R, _ in grasps if math.degrees(line_angles(pulls, R @ Y).max()) <= 45.0]
    assert 0 < len(inside) < len(grasps)
    assert len(ranked) == centred_count + len(inside)                  # the family within the cone after them
    assert max(worst) <= 45.0 + 1e-6
    assert np.all(np.diff(worst[centred_count:]) >= -1e-4)             # then by the largest angle
    for R, tool_axis in ranked[:centred_count]:                        # still holding the handle
        assert abs(abs((R @ tool_axis) @ AXIS) - 1.0) < 1e-9


def test_cone_ranked_leaves_a_task_whose_handle_does_not_turn_as_it_is():
    t = np.linspace(0.0, 4.0, 201)
    task = SimpleNamespace(t=t, tool_position=np.outer(t, [-0.05, 0, 0]), world_R_handle=np.tile(np.eye(3), (201, 1, 1)),
                           handle_axis=Y)
    btask = SimpleNamespace(base_R_world=np.eye(3))
    grasps = grasp_family([Y], np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    assert cone_ranked(grasps, task, btask, Y, GripSettings(), mu=0.58) is grasps


@pytest.mark.parametrize("mu", [0.58, 1.0])
def test_cone_ranked_leaves_the_family_as_it_is_for_a_still_hand_that_cannot_keep_the_cone(mu):
    """A 70 deg door: its centred grasp has the pull 35 deg off, beyond atan(0.58) = 30.1 deg but
    within atan(1) = 45 deg. A hand kept still (``bounded=False``) holds it at mu 1 only."""
    task, btask = _tasks(70.0)
    grasps = grasp_family([AXIS], np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    ranked = cone_ranked(grasps, task, btask, Y, GripSettings(), mu=mu, bounded=False)
    assert (ranked is not grasps) is (mu == 1.0)


@pytest.mark.parametrize("degrees", [70.0, 120.0, 360.0])
def test_cone_ranked_turns_the_grasps_onto_the_slip_schedules_start_where_a_still_hand_cannot_hold(degrees):
    """Where the hand turns by the schedule, the first grasps' finger travel keeps the pull within
    alpha of it all along, turned by the schedule: the pull as that hand meets it, by closed forms
    (the door's tangent against the finger travel turned about the hinge)."""
    task, btask = _tasks(degrees)
    grip = GripSettings(handle_mass_kg=0.0)
    grasps = grasp_family([AXIS], np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    ranked = cone_ranked(grasps, task, btask, Y, grip, mu=0.58)
    schedule = slip_schedule(task, grip, 0.58)
    assert ranked is not grasps and schedule is not None
    _, _, _, tangent = door(degrees, n=301)
    fingers = rotations_about_axis(AXIS, schedule.hand_turn) @ (ranked[0][0] @ Y)
    angles = np.degrees(np.arccos(np.clip(np.abs(np.sum(tangent * fingers, axis=1)), 0.0, 1.0)))
    alpha = math.degrees(half_width(0.58))
    assert angles.max() == pytest.approx(alpha, abs=0.7)        # the one-sided differences at the ends
    assert slip_sweep(task, grip, 0.58).best <= math.radians(alpha) + 0.01


@pytest.mark.parametrize("degrees", [90.0, 120.0, 360.0])
def test_the_slip_schedule_of_a_door_turns_the_hand_d_minus_2_alpha(degrees):
    task, _ = _tasks(degrees)
    grip = GripSettings(handle_mass_kg=0.0)               # the pull along the tangent: closed form
    schedule = slip_schedule(task, grip, 0.58)
    alpha = half_width(0.58)
    swept = math.radians(degrees) * (1 - 1 / 300)        # the one-sided differences at the ends lag a half step
    assert schedule.alpha == alpha
    assert abs(schedule.hand_turn[-1]) == pytest.approx(swept - 2 * alpha, abs=1e-6)
    assert schedule.total_turn == pytest.approx(swept - 2 * alpha, abs=1e-6)
    assert schedule.sweep == pytest.approx(min(swept, 2 * math.pi - math.radians(degrees) / 300), abs=1e-6)


def test_no_slip_schedule_where_a_still_hand_holds_or_the_handle_does_not_turn():
    task, _ = _tasks(40.0)
    assert slip_schedule(task, GripSettings(), 0.58) is None
    assert slip_sweep(task, GripSettings(), 0.58) is still_hand_sweep(task, GripSettings())
    t = np.linspace(0.0, 5.0, 101)
    drawer = SimpleNamespace(t=t, tool_position=np.outer(t, [0.05, 0.0, 0.0]),
                             world_R_handle=np.broadcast_to(np.eye(3), (101, 3, 3)), handle_axis=AXIS)
    assert slip_schedule(drawer, GripSettings(), 0.01) is None and slip_sweep(drawer, GripSettings(), 0.01) is None


@pytest.mark.parametrize("degrees, mu, holds", [(45.0, 0.58, True), (48.0, 0.58, True), (48.5, 0.58, False),
                                                 (60.0, 0.58, False), (70.0, 0.58, False), (70.0, 1.0, True),
                                                 (360.0, 1.0, False)])
def test_a_still_hand_holds_a_door_whose_half_opening_is_within_the_schedules_alpha(degrees, mu, holds):
    """The closed form: the centred grasp has the pull D / 2 off at the ends, so a still hand
    holds a door of D deg while D / 2 <= alpha = CONE_FRACTION atan(mu), the margin the bounded
    schedule keeps (2 alpha = 48.2 deg at mu 0.58, 72 at mu 1): the benchmark's 60 deg doors, at
    the cone's very edge (2 atan(mu) = 60.2 deg), are the schedule's; a crank's pull turns all the
    way round, so none holds it."""
    t, points, turns, _ = door(degrees)
    task = SimpleNamespace(t=t, tool_position=points, world_R_handle=turns, handle_axis=AXIS)
    assert still_hand_can_hold(task, GripSettings(), mu) is holds
    assert (math.radians(degrees) / 2 <= CONE_FRACTION * math.atan(mu)) is holds
    assert (slip_schedule(task, GripSettings(), mu) is None) is holds


def test_a_still_hand_can_hold_a_handle_that_does_not_turn():
    t = np.linspace(0.0, 5.0, 101)
    task = SimpleNamespace(t=t, tool_position=np.outer(t, [0.05, 0.0, 0.0]),
                           world_R_handle=np.broadcast_to(np.eye(3), (101, 3, 3)), handle_axis=AXIS)
    assert still_hand_can_hold(task, GripSettings(), 0.01)


def test_cone_ranked_from_a_turned_base_ranks_the_same_grasps_turned():
    """The sweep is the world task's, kept once per task; a base turned by R sees every
    ranked grasp turned by R^T, as a ranking of the base-frame task itself would."""
    task, world = _tasks(50.0)
    R = Rotation.from_rotvec([0.3, -0.5, 1.1]).as_matrix()   # world_R_base
    turned = SimpleNamespace(base_R_world=R.T)
    grasps = grasp_family([AXIS], np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    expected = cone_ranked(grasps, task, world, Y, GripSettings(), mu=0.58)
    ranked = cone_ranked([(R.T @ G, axis) for G, axis in grasps], task, turned, Y, GripSettings(), mu=0.58)
    assert len(ranked) == len(expected)
    for (G, axis), (E, expected_axis) in zip(ranked, expected):
        np.testing.assert_allclose(G, R.T @ E, atol=1e-9)
        np.testing.assert_array_equal(axis, expected_axis)


def test_the_sweep_is_kept_for_the_last_task_and_grip_only():
    task, _ = _tasks(50.0)
    first = still_hand_sweep(task, GripSettings())
    assert still_hand_sweep(task, GripSettings()) is first                     # asked again: kept
    heavier = still_hand_sweep(task, GripSettings(handle_mass_kg=5.0))         # another grip: computed
    assert heavier is not first
    again, _ = _tasks(50.0)
    assert still_hand_sweep(again, GripSettings()) is not first                # another task: computed
    assert still_hand_sweep(again, GripSettings()).best == pytest.approx(first.best, abs=1e-12)
