"""The plan's metrics: the hand's turn summed sample to sample, and the metrics of a real plan
against independent computations."""

import math

import numpy as np
import pytest
from candidates import door_candidate
from scipy.spatial.transform import Rotation

from execute.metrics import hand_turn, plan_metrics


def test_hand_turn_counts_a_full_circle():
    """A hand that turns a crank once ends where it began but has turned 360 deg."""
    angles = np.linspace(0.0, 2.0 * np.pi, 721)
    R_tool = Rotation.from_rotvec(np.outer(angles, [0.0, 0.0, 1.0])).as_matrix()
    total, twist = hand_turn(R_tool, np.array([0.0, 0.0, 1.0]))
    assert np.degrees(total) == pytest.approx(360.0, abs=0.1)
    assert np.degrees(twist) == pytest.approx(360.0, abs=0.1)


def test_turn_about_an_axis_is_signed_and_the_total_ignores_the_sign():
    angles = np.linspace(0.0, -math.pi / 2, 91)
    R_tool = Rotation.from_rotvec(np.outer(angles, [1.0, 0.0, 0.0])).as_matrix()
    total, twist = hand_turn(R_tool, np.array([1.0, 0.0, 0.0]))
    assert total == pytest.approx(math.pi / 2) and twist == pytest.approx(-math.pi / 2)
    assert hand_turn(R_tool, None)[1] is None


def test_a_plans_metrics_match_independent_computations(panda):
    candidate = door_candidate(panda)
    fine, timing = candidate.fine, candidate.timing
    metrics = plan_metrics(candidate, fine.R, None, self_collision_checks=7)
    assert metrics["position_error_max_mm"] == pytest.approx(1e3 * fine.position_error.max())
    assert metrics["joint_path_length_rad"] == pytest.approx(np.abs(np.diff(fine.Q, axis=0)).sum())
    peak = np.max(np.abs(np.diff(fine.Q, axis=0)) / np.diff(timing.t)[:, None] / panda.velocity_limits)
    assert metrics["peak_speed_fraction"] == pytest.approx(peak, rel=0.05)   # the timing's qd vs differences
    margin = np.minimum(fine.Q - panda.lower_limits, panda.upper_limits - fine.Q).min()
    assert metrics["joint_limit_margin_min_rad"] == pytest.approx(margin)
    assert metrics["timing"]["duration_s"] == pytest.approx(timing.t[-1])
    assert metrics["self_collision_checks"] == 7 and metrics["knots"] == len(fine.knots)
