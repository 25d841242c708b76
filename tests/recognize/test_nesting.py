"""Property tests of recognize.nesting through recognize.fitting: a general
model never fits worse than its special case, by the robust cost of
recognize.nesting with the special model's scale, on random paths (lines,
arcs from 2 deg to a full turn, lines with a bent approach, noise from 0.1 to
3 mm, glitches) and random orientation streams."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from recognize import circle_fit, fitting, nesting
from recognize.robust import TUKEY_C
from slipkit.core.rotations import row_norms

RELATIVE = 1e-5  # the line's limit is a circle of 10^6 extents: its distances differ by < 1 um per m


def _unit(v):
    return v / np.linalg.norm(v)


@st.composite
def paths(draw):
    seed = draw(st.integers(0, 2**31 - 1))
    kind = draw(st.sampled_from(["line", "arc", "bent approach", "glitched arc"]))
    rng = np.random.default_rng(seed)
    n = int(rng.integers(12, 300))
    length = rng.uniform(0.03, 0.6)
    direction, side = _unit(rng.normal(size=3)), _unit(rng.normal(size=3))
    side = _unit(side - (side @ direction) * direction)
    s = np.linspace(0.0, length, n)
    if kind in ("arc", "glitched arc"):
        radius = length / np.radians(rng.uniform(2.0, 360.0))
        r = np.outer(radius * np.sin(s / radius), direction) + np.outer(radius * (1 - np.cos(s / radius)), side)
    else:
        r = np.outer(s, direction)
    if kind == "bent approach":
        k = n // 4
        r[:k] += np.outer(np.linspace(rng.uniform(0.02, 0.08), 0.0, k), side)
    r = r + rng.normal(scale=rng.uniform(1e-4, 3e-3), size=r.shape) + rng.normal(size=3)
    weights = np.ones(n)
    if kind == "glitched arc":
        rows = rng.choice(n, size=max(1, n // 30), replace=False)
        r[rows] += rng.normal(scale=0.05, size=(len(rows), 3))
        weights[rows[: len(rows) // 2]] = 0.0  # glitches the noise screen caught
    return r, weights


def _costs(r, weights, special_residual, general_residual):
    scale = nesting.common_scale(special_residual, weights, 1e-5)
    return nesting.cost(special_residual, weights, scale), nesting.cost(general_residual, weights, scale)


@settings(max_examples=60, deadline=None)
@given(paths())
def test_the_arc_never_costs_more_than_the_line(path):
    r, weights = path
    line, line_weights, _ = fitting.fit_line(r, weights, 1e-5, 10)
    arc, _, _ = fitting.fit_arc(r, weights, 1e-5, 10)
    # The scale is the robust line's (its inliers), as the arc fit uses it.
    scale = nesting.common_scale(row_norms(line.constraints(r)), line_weights, 1e-5)
    special = nesting.cost(row_norms(line.closest_point(r) - r), weights, scale)
    general = nesting.cost(row_norms(arc.closest_point(r) - r), weights, scale)
    assert general <= special * (1 + RELATIVE) + 1e-9


#: An arc of 0.2 m radius with a glitch of 8 cm at row 2 that no screen caught (found by
#: hypothesis): the IRLS plane, tilted by the glitch, cost less than the arc's plane under the
#: scale of the line's plane (8 mm) but 13.9 against the arc's 6.8 under the arc's own (3.6 mm).
GLITCHED_ARC = np.array([
    [-0.21013834, -1.27714428, -0.07258232], [-0.21449551, -1.28760004, -0.07120798],
    [-0.12642447, -1.28589728, -0.0427235], [-0.23397179, -1.31391204, -0.08533706],
    [-0.24376583, -1.32170369, -0.09350403], [-0.26082154, -1.33853303, -0.09242733],
    [-0.266611, -1.34414056, -0.09846956], [-0.28186184, -1.35981491, -0.10066221],
    [-0.29137444, -1.36340905, -0.10454955], [-0.30535841, -1.37153602, -0.10515168],
    [-0.31735695, -1.37763531, -0.10899708], [-0.33807376, -1.38405789, -0.10613697],
    [-0.34915204, -1.39066648, -0.1111036], [-0.36577349, -1.39020908, -0.10792789]])


@settings(max_examples=40, deadline=None)
@given(paths())
@example((GLITCHED_ARC, np.ones(len(GLITCHED_ARC))))
def test_the_plane_never_costs_more_than_the_line_or_the_arc(path):
    r, weights = path
    line = fitting.fit_line(r, weights, 1e-5, 10)[0]
    arc = fitting.fit_arc(r, weights, 1e-5, 10)[0]
    plane = fitting.fit_plane(r, weights, 1e-5, 10, fitting.planes_holding(r, weights, line, arc, 1e-5))[0]
    off_plane = np.abs(plane.constraints(r)[:, 0])
    for special in (line, arc):
        distance = row_norms(special.closest_point(r) - r)
        # Each special path lies in a plane, so its distance bounds the distance off that plane.
        special_cost, general_cost = _costs(r, weights, distance, off_plane)
        assert general_cost <= special_cost * (1 + RELATIVE) + 1e-9


@st.composite
def orientation_streams(draw):
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    n = int(rng.integers(12, 300))
    start = Rotation.random(random_state=rng)
    axis = _unit(rng.normal(size=3))
    turn = np.radians(rng.uniform(0.0, 120.0)) * np.linspace(0, 1, n)
    drift = rng.normal(scale=np.radians(rng.uniform(0.1, 8.0)), size=(n, 3))
    A = (Rotation.from_rotvec(drift) * Rotation.from_rotvec(np.outer(turn, axis)) * start).as_matrix()
    return A, np.ones(n)


@settings(max_examples=60, deadline=None)
@given(orientation_streams())
def test_the_slip_axis_never_costs_more_than_the_fixed_orientation(stream):
    A, weights = stream
    fixed = fitting.fit_fixed_orientation(A, weights, 1e-4, 10)[0]
    slip = fitting.fit_slip_axis(A, weights, 1e-4, 10, fitting.slips_holding(fixed))[0]
    fixed_error = np.arccos(np.clip((np.trace(np.swapaxes(A, 1, 2) @ fixed.world_R_fixed, axis1=1, axis2=2) - 1) / 2,
                                    -1, 1))
    slip_error = np.arccos(np.clip((A @ slip.tong_axis) @ slip.world_axis, -1.0, 1.0))
    special_cost, general_cost = _costs(None, weights, fixed_error, slip_error)
    assert general_cost <= special_cost * (1 + RELATIVE) + 1e-9


def test_circle_distances_of_several_circles_are_each_circles_own():
    """One product for all candidates against circle_fit.distances one by one, and
    ``costs`` against ``cost`` (the line's limit, a circle of 10^5 m, among them)."""
    rng = np.random.default_rng(7)
    r = rng.normal(scale=0.3, size=(60, 3)) + [0.4, -1.1, 0.9]
    circles = [(rng.normal(size=3), _unit(rng.normal(size=3)), float(rng.uniform(0.1, 1.0))) for _ in range(3)]
    circles.append(circle_fit.line_limit(r, np.ones(len(r))))
    distances = nesting.circle_distances(r, circles)
    weights = rng.uniform(0.0, 1.0, len(r)) * (rng.uniform(size=len(r)) > 0.2)
    for k, circle in enumerate(circles):
        expected = row_norms(circle_fit.distances(r, *circle).reshape(2, -1).T)
        # (atol: the line's limit is a circle of ~10^6 m, whose distances both ways carry ~1e-10 m of rounding)
        np.testing.assert_allclose(distances[k], expected, rtol=1e-12, atol=1e-9)
        assert nesting.costs(distances, weights, 0.01)[k] == pytest.approx(nesting.cost(expected, weights, 0.01),
                                                                              rel=1e-12)


def test_tukey_loss_is_the_bisquare_rho_function():
    # Tukey's rho, c²/6 (1 - (1 - (r / c s)²)³) inside |r| < c s and c²/6 outside, written
    # here with Python floats and a cubic power; NaN stays NaN, the input is left alone.
    scale = 0.002
    residuals = np.array([0.0, 1e-4, -3e-3, 9.3e-3, -9.4e-3, 0.5, np.nan])
    kept = residuals.copy()
    c = TUKEY_C

    def rho(r):
        x = min(abs(r) / (c * scale), 1.0)
        return c * c / 6.0 * (1.0 - (1.0 - x * x) ** 3)

    loss = nesting.tukey_loss(residuals, scale)
    np.testing.assert_allclose(loss[:-1], [rho(r) for r in residuals[:-1]], rtol=1e-14, atol=0)
    assert loss[-2] == pytest.approx(c * c / 6.0, rel=1e-15) and np.isnan(loss[-1])
    np.testing.assert_array_equal(residuals, kept)
    stacked = nesting.tukey_loss(np.vstack([residuals[:-1], -residuals[:-1]]), scale)
    np.testing.assert_allclose(stacked, np.vstack([loss[:-1], loss[:-1]]), rtol=1e-15, atol=0)
