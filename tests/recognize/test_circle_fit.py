"""Tests of recognize.circle_fit: the closed-form starts and the damped refinement,
each against an independent computation (least squares by numpy's SVD solver,
the generalised eigenproblem by scipy, finite differences, and the
refinement loop as it was before its convergence exit, written out here)."""

import numpy as np
import pytest
from scipy.linalg import eig

from recognize import circle_fit
from slipkit.core.rotations import orthonormal_basis, row_norms


def arc_points(rng, span_rad, radius, n, sigma, offset=(0.0, 0.0)):
    theta = rng.uniform(0.0, span_rad, n)
    xy = radius * np.column_stack([np.cos(theta), np.sin(theta)]) + np.asarray(offset)
    return xy + rng.normal(scale=sigma, size=(n, 2))


CASES = [(6.0, 0.3, 1e-3), (1.0, 0.5, 1e-3), (0.15, 0.4, 2e-3), (0.05, 2.0, 5e-4)]


@pytest.mark.parametrize("span, radius, sigma", CASES, ids=["wide", "door", "shallow", "rail"])
def test_kasa_is_the_weighted_algebraic_least_squares(span, radius, sigma):
    """x² + y² + Bx + Cy + D = 0 in weighted least squares, by numpy's lstsq on
    the uncentred design (the centred normal equations must give the same)."""
    rng = np.random.default_rng(1)
    xy = arc_points(rng, span, radius, 150, sigma, offset=(1.3, -0.8))
    w = rng.uniform(0.1, 1.0, len(xy))
    design = np.column_stack([xy, np.ones(len(xy))]) * np.sqrt(w)[:, None]
    b, c, d = np.linalg.lstsq(design, -(xy**2).sum(axis=1) * np.sqrt(w), rcond=None)[0]
    centre, fitted_radius = circle_fit.kasa(xy, w)
    np.testing.assert_allclose(centre, [-b / 2, -c / 2], rtol=0, atol=1e-9 * radius)
    assert fitted_radius == pytest.approx(np.sqrt(b * b / 4 + c * c / 4 - d), rel=1e-9)


@pytest.mark.parametrize("span, radius, sigma", CASES, ids=["wide", "door", "shallow", "rail"])
def test_pratt_is_the_smallest_non_negative_generalised_eigenvector(span, radius, sigma):
    """Newton's root of the characteristic quartic against scipy's generalised
    eigenproblem M v = η N v (Pratt's constraint N), on centred weighted data."""
    rng = np.random.default_rng(2)
    xy = arc_points(rng, span, radius, 200, sigma)
    w = rng.uniform(0.1, 1.0, len(xy))
    xy = xy - w @ xy / w.sum()
    design = np.column_stack([(xy**2).sum(axis=1), xy, np.ones(len(xy))])
    M = (design * w[:, None]).T @ design / w.sum()
    N = np.array([[0, 0, 0, -2.0], [0, 1, 0, 0], [0, 0, 1, 0], [-2.0, 0, 0, 0]])
    values, vectors = eig(M, N)
    values = values.real
    finite = np.isfinite(values) & (values > -1e-12 * np.nanmax(np.abs(values[np.isfinite(values)])))
    a, b, c, d = vectors[:, np.flatnonzero(finite)[np.argmin(values[finite])]].real
    expected_centre = np.array([-b, -c]) / (2 * a)
    centre, fitted_radius = circle_fit.pratt(xy, w)
    np.testing.assert_allclose(centre, expected_centre, rtol=0, atol=1e-7 * radius)
    assert fitted_radius == pytest.approx(np.sqrt(expected_centre @ expected_centre - d / a), rel=1e-7)


def test_pratt_of_collinear_points_is_a_line():
    x = np.linspace(-0.2, 0.2, 40)
    assert circle_fit.pratt(np.column_stack([x, 0.5 * x]), np.ones(40)) is None


def test_the_jacobian_is_the_derivative_of_the_distances():
    rng = np.random.default_rng(3)
    r = rng.normal(scale=0.3, size=(30, 3))
    centre, axis, radius = rng.normal(scale=0.1, size=3), np.array([0.2, -0.3, 0.93]), 0.4
    axis = axis / np.linalg.norm(axis)
    J = circle_fit._Offsets(r, centre, axis).jacobian_rows().T
    e1, e2 = orthonormal_basis(axis)
    h = 1e-7

    def distances(x):
        tilted = axis + x[3] * e1 + x[4] * e2
        return circle_fit.distances(r, centre + x[:3], tilted / np.linalg.norm(tilted), radius + x[5])

    numeric = np.column_stack([(distances(h * np.eye(6)[k]) - distances(-h * np.eye(6)[k])) / (2 * h)
                               for k in range(6)])
    np.testing.assert_allclose(J, numeric, rtol=0, atol=1e-6)


def _refine_without_exit(r, w, circle, steps):
    """The refinement as it was before it stopped at a rounding-level gain."""
    centre, axis, radius = circle
    ww = np.concatenate([w, w])
    cost = float(ww @ circle_fit.distances(r, centre, axis, radius) ** 2)
    damping = 1e-6
    for _ in range(steps):
        e1, e2 = orthonormal_basis(axis)
        q = r - centre
        h = q @ axis
        u = (q - np.outer(h, axis)) / row_norms(q - np.outer(h, axis))[:, None]
        n = len(r)
        J = np.zeros((2 * n, 6))
        J[:n, :3], J[:n, 3], J[:n, 4] = -axis, q @ e1, q @ e2
        J[n:, :3], J[n:, 3], J[n:, 4], J[n:, 5] = -u, -h * (u @ e1), -h * (u @ e2), -1.0
        e = circle_fit.distances(r, centre, axis, radius)
        H, g = (J.T * ww) @ J, (J.T * ww) @ e
        while damping < 1e8:
            step = np.linalg.solve(H + damping * np.diag(np.diag(H) + 1e-30), -g)
            new_axis = axis + step[3] * e1 + step[4] * e2
            candidate = (centre + step[:3], new_axis / np.linalg.norm(new_axis), radius + step[5])
            new_cost = float(ww @ circle_fit.distances(r, *candidate) ** 2)
            if new_cost <= cost:
                break
            damping *= 10.0
        else:
            break
        improvement = cost - new_cost
        centre, axis, radius = candidate
        cost, damping = new_cost, max(damping / 10.0, 1e-9)
        if improvement <= 1e-10 * cost:
            break
    return centre, axis, abs(radius)


@pytest.mark.parametrize("span, radius, sigma", CASES, ids=["wide", "door", "shallow", "rail"])
def test_refinement_that_stops_at_rounding_lands_where_the_full_loop_does(span, radius, sigma):
    """From each closed-form start, four steps with the exit against four without:
    the circles agree (the exit skips only steps whose predicted gain is within
    the cost's rounding), and the cost is not higher."""
    rng = np.random.default_rng(4)
    xy = arc_points(rng, span, radius, 120, sigma)
    r = np.column_stack([xy, rng.normal(scale=sigma, size=len(xy))]) @ np.linalg.qr(rng.normal(size=(3, 3)))[0]
    w = rng.uniform(0.2, 1.0, len(r))
    starts = circle_fit.starts(r, w)
    for start in starts:
        got = circle_fit.refined(r, w, start, steps=4)[:3]
        expected = _refine_without_exit(r, w, start, steps=4)
        ww = np.concatenate([w, w])
        got_cost = ww @ circle_fit.distances(r, *got) ** 2
        expected_cost = ww @ circle_fit.distances(r, *expected) ** 2
        assert got_cost <= expected_cost * (1 + 1e-9)
        np.testing.assert_allclose(got[0], expected[0], rtol=0, atol=1e-8 * radius)
        assert abs(got[1] @ expected[1]) == pytest.approx(1.0, abs=1e-14)
        assert got[2] == pytest.approx(expected[2], rel=1e-8)


def test_refined_gives_the_distances_of_the_circle_it_returns():
    rng = np.random.default_rng(5)
    xy = arc_points(rng, 1.2, 0.4, 80, 1e-3)
    r = np.column_stack([xy, np.zeros(len(xy))])
    w = np.ones(len(r))
    centre, axis, radius, distances, offsets = circle_fit.refined(r, w, circle_fit.starts(r, w)[0])
    np.testing.assert_allclose(distances, circle_fit.distances(r, centre, axis, radius), atol=1e-15)
    # Going on from there with its offsets is going on from there afresh.
    w2 = np.linspace(0.2, 1.0, len(r))
    again = circle_fit.refined(r, w2, (centre, axis, radius), offsets=offsets)
    fresh = circle_fit.refined(r, w2, (centre, axis, radius))
    for got, expected in zip(again[:4], fresh[:4]):
        np.testing.assert_array_equal(got, expected)


def test_kasa_of_collinear_points_is_the_least_norm_solution():
    """Exactly collinear points leave C free: the least-norm solution (C = 0),
    as lstsq gives on the whole design, not a singular-matrix error."""
    x = np.linspace(0.0, 0.4, 50)
    xy, w = np.column_stack([x, np.zeros(50)]), np.ones(50)
    b, c, d = np.linalg.lstsq(np.column_stack([xy, np.ones(50)]), -(xy**2).sum(axis=1), rcond=None)[0]
    centre, radius = circle_fit.kasa(xy, w)
    np.testing.assert_allclose(centre, [-b / 2, -c / 2], atol=1e-12)
    assert radius == pytest.approx(np.sqrt(max(b * b / 4 + c * c / 4 - d, 1e-12)), rel=1e-9)
