"""execute.slip_schedule against closed forms: a door turning D > 2 alpha turns the hand D - 2 alpha
and never has the pull beyond alpha; a crank 2 pi - 2 alpha; D <= 2 alpha keeps the hand still."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from execute.slip_schedule import (
    CONE_FRACTION,
    SlipSchedule,
    half_width,
    hand_schedule,
    lazy_follower,
    line_angles_about,
)
from slipkit.core.rotations import rotations_about_axis

AXIS = np.array([0.0, 0.0, 1.0])
ALPHA = half_width(0.58)


def travel(h: np.ndarray) -> float:
    return float(np.abs(np.diff(h)).sum())


def test_alpha_is_the_cone_fraction_of_atan_mu():
    assert ALPHA == pytest.approx(CONE_FRACTION * math.atan(0.58))
    assert 0.5 < CONE_FRACTION < 1.0          # inside the cone, with a margin


@pytest.mark.parametrize("degrees", [70.0, 90.0, 120.0, 170.0])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_a_door_wider_than_2_alpha_turns_the_hand_d_minus_2_alpha_and_the_pull_stays_within_alpha(degrees, sign):
    phi = 0.3 + sign * np.linspace(0.0, math.radians(degrees), 801)
    h = hand_schedule(phi, ALPHA)
    assert np.abs(phi - h).max() == pytest.approx(ALPHA, abs=1e-12)
    assert sign * (h[-1] - h[0]) == pytest.approx(math.radians(degrees) - 2 * ALPHA, abs=1e-12)
    assert travel(h) == pytest.approx(math.radians(degrees) - 2 * ALPHA, abs=1e-12)   # one way only
    # the handle turns 2 alpha in the fingers, first, before the hand moves
    slip = (phi - h) - (phi[0] - h[0])
    assert abs(slip[-1]) == pytest.approx(2 * ALPHA, abs=1e-12)
    still = np.flatnonzero(np.abs(np.diff(h)) > 0)[0]
    assert abs(phi[still + 1] - phi[0]) >= 2 * ALPHA - 1e-12
    # it starts at the edge that leaves the most room in the turning direction
    assert h[0] == pytest.approx(phi[0] + sign * ALPHA)


def test_a_crank_turns_the_hand_2_pi_minus_2_alpha():
    phi = np.linspace(0.0, 2 * math.pi, 1001)
    h = hand_schedule(phi, ALPHA)
    assert h[-1] - h[0] == pytest.approx(2 * math.pi - 2 * ALPHA, abs=1e-12)
    assert np.abs(phi - h).max() <= ALPHA + 1e-12


@pytest.mark.parametrize("degrees", [0.0, 20.0, 45.0, math.degrees(2 * ALPHA)])
def test_a_door_within_2_alpha_keeps_the_hand_still_in_the_middle_of_the_sweep(degrees):
    phi = np.linspace(0.0, math.radians(degrees), 201)
    h = hand_schedule(phi, ALPHA)
    assert np.ptp(h) == 0.0
    assert h[0] == pytest.approx(math.radians(degrees) / 2)
    assert np.abs(phi - h).max() <= ALPHA + 1e-12


def test_a_door_opened_and_closed_again_turns_the_hand_the_least_both_ways():
    """Out D and back: from the leading edge the hand turns D - 2 alpha each way; from the other
    edge it would turn D out (it follows at once) and D - 2 alpha back."""
    D = math.radians(100.0)
    phi = np.r_[np.linspace(0.0, D, 401), np.linspace(D, 0.0, 401)[1:]]
    h = hand_schedule(phi, ALPHA)
    assert travel(h) == pytest.approx(2 * (D - 2 * ALPHA), abs=1e-12)
    assert travel(lazy_follower(phi, ALPHA, phi[0] - ALPHA)) == pytest.approx(2 * D - 2 * ALPHA, abs=1e-12)


@given(st.lists(st.floats(-3.0, 3.0), min_size=2, max_size=60), st.floats(0.05, 0.8))
def test_the_follower_keeps_the_pull_within_alpha_and_moves_only_when_it_must(steps, alpha):
    phi = np.cumsum(np.r_[0.0, np.asarray(steps) * 0.1])
    h = lazy_follower(phi, alpha, phi[0])
    assert np.all(np.abs(phi - h) <= alpha + 1e-12)
    moved = np.abs(np.diff(h)) > 1e-12
    # where it moves, the pull is on the cone's edge: it moved no further than it had to
    assert np.allclose(np.abs(phi[1:] - h[1:])[moved], alpha)


def test_line_angles_about_unwrap_a_turning_line_and_ignore_its_sign():
    angles = np.linspace(0.0, 2 * math.pi, 300)
    pulls = np.stack([np.cos(angles), np.sin(angles), np.full_like(angles, 0.4)], axis=1)
    pulls[::2] *= -1.0                                           # a line and its reverse are one
    phi = line_angles_about(pulls, AXIS)
    np.testing.assert_allclose(phi - phi[0], angles, atol=1e-9)
    pulls[5] = AXIS                                              # along the axis: the angle before
    assert line_angles_about(pulls, AXIS)[5] == pytest.approx(line_angles_about(pulls, AXIS)[4])


def test_a_schedule_turns_the_hand_about_its_axis_in_any_frame():
    schedule = SlipSchedule(AXIS, np.linspace(0.0, 1.0, 5), ALPHA, 2.0)
    base_R_world = rotations_about_axis(np.array([1.0, 0.0, 0.0]), np.array([0.7]))[0]
    R = schedule.rotations(base_R_world)
    np.testing.assert_allclose(R[-1] @ (base_R_world @ AXIS), base_R_world @ AXIS, atol=1e-12)
    assert math.acos((np.trace(R[-1]) - 1) / 2) == pytest.approx(1.0)
    assert schedule.total_turn == pytest.approx(1.0)
    # the pulls as the turning hand sees them: turned back by its turn
    pull = np.array([[1.0, 0.0, 0.0]] * 5)
    seen = schedule.counter_rotated(rotations_about_axis(AXIS, schedule.hand_turn) @ pull[0], np.arange(5))
    np.testing.assert_allclose(seen, pull, atol=1e-12)
