"""Knots spaced by task progress, their refinement, and the joint path between them."""

import numpy as np

from execute.knots import interpolate, knot_indices, progress, refine


def test_progress_counts_travel_turn_and_time():
    positions = np.array([[0, 0, 0], [0.03, 0, 0], [0.03, 0.04, 0]], float)
    turn = np.array([np.eye(3), np.eye(3), [[0, -1, 0], [1, 0, 0], [0, 0, 1]]])  # 90 deg last
    x = progress(positions, np.array([0.5, 0.5]), length_m=0.01, period_s=0.5,
                 rotations=turn, angle_rad=np.pi / 4)
    assert np.allclose(x, [0.0, 3.0 + 1.0, 4.0 + 4.0 + 1.0 + 2.0])


def test_knots_fall_where_progress_crosses_whole_numbers():
    x = np.array([0.0, 0.4, 0.9, 1.2, 1.3, 2.5, 2.6])
    assert knot_indices(x).tolist() == [0, 3, 5, 6]
    assert knot_indices(x, spacing=2.0).tolist() == [0, 5, 6]


def test_refine_splits_only_intervals_with_a_bad_sample():
    x = np.arange(31, dtype=float)
    knots = np.array([0, 10, 20, 30])
    finer = refine(knots, x, np.array([14]))
    assert finer.tolist() == [0, 10, 14, 17, 20, 30]  # thirds of (10, 20]; others untouched


def test_interpolation_meets_the_knots_and_does_not_overshoot_them():
    x = np.linspace(0, 10, 101)
    knots = knot_indices(x, 2.0)
    Q_knots = np.column_stack([np.sin(x[knots]), np.minimum(x[knots], 4.0)])
    Q = interpolate(x, knots, Q_knots)
    assert np.allclose(Q[knots], Q_knots)
    # Flat from the knot at 4 on: a monotone cubic stays flat (no overshoot past 4).
    assert Q[:, 1].max() <= 4.0 + 1e-12
    assert np.all(np.diff(Q[:, 1]) >= -1e-12)
