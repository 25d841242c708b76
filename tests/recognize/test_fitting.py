"""Tests of recognize.fitting: closed-form starts and IRLS recover known models.

Synthetic demonstrations with seeded noise; the geometric fits are compared with
the truth and with scipy's least_squares on the same geometric residuals (a second
method), and single-frame glitches must end with zero weight without biasing the fit.
"""

import numpy as np
import pytest
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from recognize import circle_fit, fitting
from recognize.models import Arc
from slipkit.core.rotations import orthonormal_basis

SIGMA_M = 0.5e-3  # position noise, m
SIGMA_RAD = np.radians(0.5)  # orientation noise, rad


def unit(v):
    return np.asarray(v, float) / np.linalg.norm(v)


def rot(axis, angle):
    return Rotation.from_rotvec(np.asarray(axis) * angle).as_matrix()


def angle_deg(a, b):
    return np.degrees(np.arccos(np.clip(unit(a) @ unit(b), -1.0, 1.0)))


def random_arc(rng, radius):
    axis = unit(rng.normal(size=3))
    zero = unit(np.cross(axis, rng.normal(size=3)))
    return Arc(center=rng.normal(scale=0.5, size=3), axis=axis, radius=radius, zero_direction=zero)


def arc_samples(arc, span_deg, n, rng, sigma=SIGMA_M):
    theta = np.radians(np.linspace(0.0, span_deg, n))
    return theta, arc.point_at(theta) + rng.normal(scale=sigma, size=(n, 3))


def scipy_circle(r, centre0, axis0, radius0):
    """Unweighted geometric circle fit (distances [h, rho - R]) by scipy's least_squares."""
    e1 = unit(np.cross(axis0, [0.3, -0.5, 0.8]))
    e2 = np.cross(axis0, e1)

    def unpack(x):
        return x[:3], unit(axis0 + x[3] * e1 + x[4] * e2), x[5]

    def residuals(x):
        c, n, radius = unpack(x)
        q = r - c
        h = q @ n
        rho = np.linalg.norm(q - np.outer(h, n), axis=1)
        return np.concatenate([h, rho - radius])

    x = least_squares(residuals, np.r_[centre0, 0.0, 0.0, radius0], xtol=1e-14, ftol=1e-14).x
    return unpack(x)


def arc_sum_of_squares(arc, r):
    return float(np.sum(arc.constraints(r) ** 2))


def glitch(r, rows, size_m, rng):
    out = r.copy()
    out[rows] += size_m * np.stack([unit(v) for v in rng.normal(size=(len(rows), 3))])
    return out


# --- arcs ----------------------------------------------------------------------------------

@pytest.mark.parametrize("span_deg, radius, seed", [(40.0, 0.35, 0), (360.0, 0.12, 1), (25.0, 0.30, 2)],
                         ids=["door-40deg", "crank-full-circle", "arc-25deg"])
def test_fit_arc_recovers_the_circle(span_deg, radius, seed):
    rng = np.random.default_rng(seed)
    arc = random_arc(rng, radius)
    n = 200
    _, r = arc_samples(arc, span_deg, n, rng)
    fit, weights, iterations = fitting.fit_arc(r, np.ones(n), 1e-5, 10)
    assert 1 <= iterations <= 10
    assert weights.shape == (n,) and np.all((weights >= 0) & (weights <= 1))
    # Against scipy's least-squares geometric fit started from the truth (a second method):
    # Tukey weights on Gaussian noise move the estimate by a fraction of its own error only.
    c_ls, n_ls, radius_ls = scipy_circle(r, arc.center, arc.axis, arc.radius)
    if np.dot(n_ls, fit.axis) < 0:
        n_ls = -n_ls
    spread = 1e-4 if span_deg > 180 else 3e-3  # m: the statistical error of the centre at this span
    assert np.linalg.norm(fit.center - c_ls) < 0.3 * spread
    assert abs(fit.radius - radius_ls) < 0.3 * spread
    assert angle_deg(fit.axis, n_ls) < 0.2
    assert arc_sum_of_squares(fit, r) <= 1.02 * arc_sum_of_squares(
        Arc(c_ls, n_ls, radius_ls, fit.zero_direction), r)
    # ... and against the truth, within the statistical error.
    assert np.linalg.norm(fit.center - arc.center) < 3 * spread
    assert abs(fit.radius - radius) < 3 * spread
    assert angle_deg(fit.axis, arc.axis) < (0.2 if span_deg > 180 else 2.0)
    # Residual per sample: two noise components, rms sqrt(2) sigma.
    rms = np.sqrt(arc_sum_of_squares(fit, r) / n)
    assert 0.8 * np.sqrt(2) * SIGMA_M < rms < 1.2 * np.sqrt(2) * SIGMA_M


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_fit_arc_axis_makes_the_demonstrated_angle_increase(sign):
    rng = np.random.default_rng(3)
    arc = random_arc(rng, 0.3)
    n = 120
    theta = sign * np.radians(np.linspace(0.0, 40.0, n))
    r = arc.point_at(theta) + rng.normal(scale=SIGMA_M, size=(n, 3))
    weights = np.ones(n)
    weights[0] = 0.0  # the first inlier defines zero_direction
    fit, _, _ = fitting.fit_arc(r, weights, 1e-5, 10)
    assert angle_deg(fit.axis, sign * arc.axis) < 2.0
    angles = np.unwrap(fit.coordinate(r[1:]))
    assert angles[-1] - angles[0] > np.radians(35)
    assert abs(angles[0]) < 0.01  # zero_direction: centre -> the first inlier
    expected_zero = r[1] - fit.center
    expected_zero -= (expected_zero @ fit.axis) * fit.axis
    np.testing.assert_allclose(fit.zero_direction, unit(expected_zero), atol=1e-12)


@pytest.mark.parametrize("span_deg", [40.0, 360.0])
def test_fit_arc_ignores_glitches(span_deg):
    rng = np.random.default_rng(4)
    arc = random_arc(rng, 0.3)
    n = 200
    _, r = arc_samples(arc, span_deg, n, rng)
    clean, _, _ = fitting.fit_arc(r, np.ones(n), 1e-5, 10)
    rows = np.array([17, 60, 111, 150])
    bad = glitch(r, rows, 0.05, rng)  # 5 cm single-frame glitches, full initial weight
    fit, weights, _ = fitting.fit_arc(bad, np.ones(n), 1e-5, 10)
    assert np.all(weights[rows] < 1e-12)
    assert np.median(np.delete(weights, rows)) > 0.5
    assert np.linalg.norm(fit.center - clean.center) < 2e-4
    assert abs(fit.radius - clean.radius) < 2e-4
    assert angle_deg(fit.axis, clean.axis) < 0.05


def test_fit_arc_keeps_zero_weight_samples_out():
    rng = np.random.default_rng(5)
    arc = random_arc(rng, 0.3)
    n = 150
    _, r = arc_samples(arc, 60.0, n, rng)
    weights = np.ones(n)
    r[[30, 31]] += 0.2  # glitches already found: weight 0 from the start
    weights[[30, 31]] = 0.0
    fit, final, _ = fitting.fit_arc(r, weights, 1e-5, 10)
    assert np.all(final[[30, 31]] == 0.0)
    assert np.linalg.norm(fit.center - arc.center) < 3e-3


# --- lines and planes ------------------------------------------------------------------------

def test_fit_line_recovers_a_six_centimetre_drawer():
    rng = np.random.default_rng(6)
    direction, origin = unit(rng.normal(size=3)), rng.normal(size=3)
    n = 150
    travel = np.linspace(0.0, 0.06, n)
    r = origin + np.outer(travel, direction) + rng.normal(scale=SIGMA_M, size=(n, 3))
    fit, weights, _ = fitting.fit_line(r, np.ones(n), 1e-5, 10)
    # Direction error ~ sigma / (travel spread sqrt(n)) ~ 0.5 mm / (1.7 cm * 12) ~ 0.14 deg.
    assert angle_deg(fit.direction, direction) < 0.5 or angle_deg(fit.direction, -direction) < 0.5
    # Origin: the first sample's projection on the line.
    np.testing.assert_allclose(fit.origin, fit.closest_point(r[:1])[0], atol=1e-12)
    assert np.linalg.norm(fit.origin - origin) < 3 * SIGMA_M
    # Second method: the total-least-squares line by SVD of the centred points.
    _, _, vt = np.linalg.svd(r - r.mean(axis=0))
    assert angle_deg(fit.direction, vt[0]) < 0.1 or angle_deg(fit.direction, -vt[0]) < 0.1
    rms = np.sqrt(np.mean(np.sum(fit.constraints(r) ** 2, axis=1)))
    assert 0.8 * np.sqrt(2) * SIGMA_M < rms < 1.2 * np.sqrt(2) * SIGMA_M


def test_fit_line_ignores_glitches():
    rng = np.random.default_rng(7)
    direction, origin = unit(rng.normal(size=3)), rng.normal(size=3)
    n = 150
    r = origin + np.outer(np.linspace(0.0, 0.06, n), direction) + rng.normal(scale=SIGMA_M, size=(n, 3))
    clean, _, _ = fitting.fit_line(r, np.ones(n), 1e-5, 10)
    rows = np.array([20, 70, 130])
    fit, weights, _ = fitting.fit_line(glitch(r, rows, 0.04, rng), np.ones(n), 1e-5, 10)
    assert np.all(weights[rows] < 1e-12)
    assert angle_deg(fit.direction, clean.direction) < 0.05 or angle_deg(fit.direction, -clean.direction) < 0.05
    assert np.linalg.norm(fit.origin - clean.origin) < 1e-4


def test_fit_plane_recovers_the_plane_and_ignores_glitches():
    rng = np.random.default_rng(8)
    normal, origin = unit(rng.normal(size=3)), rng.normal(size=3)
    e1 = unit(np.cross(normal, [1.0, 0.0, 0.0]))
    e2 = np.cross(normal, e1)
    n = 200
    uv = rng.uniform(-0.1, 0.1, (n, 2))
    r = origin + uv @ np.stack([e1, e2]) + rng.normal(scale=SIGMA_M, size=(n, 3))
    clean, _, _ = fitting.fit_plane(r, np.ones(n), 1e-5, 10)
    assert min(angle_deg(clean.normal, normal), angle_deg(clean.normal, -normal)) < 0.5
    assert abs((clean.origin - origin) @ normal) < 3 * SIGMA_M
    rms = np.sqrt(np.mean(clean.constraints(r) ** 2))
    assert 0.8 * SIGMA_M < rms < 1.2 * SIGMA_M
    rows = np.array([5, 90, 170])
    bad = r.copy()
    bad[rows] += 0.05 * normal  # off the plane: glitches that matter
    fit, weights, _ = fitting.fit_plane(bad, np.ones(n), 1e-5, 10)
    assert np.all(weights[rows] < 1e-12)
    assert min(angle_deg(fit.normal, clean.normal), angle_deg(fit.normal, -clean.normal)) < 0.05
    assert abs((fit.origin - clean.origin) @ clean.normal) < 1e-4


# --- orientations ----------------------------------------------------------------------------

def noisy(A, rng, sigma=SIGMA_RAD):
    return Rotation.from_rotvec(rng.normal(scale=sigma, size=(len(A), 3))).as_matrix() @ A


def slip_demonstration(rng, n, span_deg):
    world_axis, tong_axis = unit(rng.normal(size=3)), unit(rng.normal(size=3))
    C = Rotation.align_vectors([world_axis], [tong_axis])[0].as_matrix()
    psi = np.radians(np.linspace(0.0, span_deg, n))
    return world_axis, tong_axis, np.stack([rot(world_axis, p) @ C for p in psi])


def test_fit_slip_axis_recovers_the_axes():
    rng = np.random.default_rng(9)
    s, s_bar, A = slip_demonstration(rng, 200, 60.0)
    fit, weights, _ = fitting.fit_slip_axis(noisy(A, rng), np.ones(200), 1e-4, 10)
    sign = np.sign(fit.world_axis @ s)
    assert angle_deg(fit.world_axis, sign * s) < 0.5
    assert angle_deg(fit.tong_axis, sign * s_bar) < 0.5
    # The pair is consistent: the fitted tong axis lands on the fitted world axis.
    assert np.all((A @ fit.tong_axis) @ fit.world_axis > np.cos(np.radians(1.0)))


def test_fit_slip_axis_ignores_orientation_glitches():
    rng = np.random.default_rng(10)
    s, s_bar, A = slip_demonstration(rng, 200, 60.0)
    A = noisy(A, rng)
    clean, _, _ = fitting.fit_slip_axis(A, np.ones(200), 1e-4, 10)
    rows = np.array([10, 80, 150])
    bad = A.copy()
    for i in rows:  # 30 deg about an axis perpendicular to the slip axis: the tong axis leaves it
        tilt = unit(np.cross(s, rng.normal(size=3)))
        bad[i] = rot(tilt, np.radians(30)) @ bad[i]
    fit, weights, _ = fitting.fit_slip_axis(bad, np.ones(200), 1e-4, 10)
    assert np.all(weights[rows] < 1e-12)
    sign = np.sign(fit.world_axis @ clean.world_axis)
    assert angle_deg(fit.world_axis, sign * clean.world_axis) < 0.05
    assert angle_deg(fit.tong_axis, sign * clean.tong_axis) < 0.05


def test_fit_fixed_orientation_recovers_the_mean_and_ignores_glitches():
    rng = np.random.default_rng(11)
    B = Rotation.random(random_state=5).as_matrix()
    n = 200
    A = noisy(np.broadcast_to(B, (n, 3, 3)), rng, sigma=np.radians(1.0))
    clean, _, _ = fitting.fit_fixed_orientation(A, np.ones(n), 1e-4, 10)
    error = Rotation.from_matrix(clean.world_R_fixed.T @ B).magnitude()
    assert error < 4 * np.radians(1.0) / np.sqrt(n)
    rows = np.array([3, 99, 180])
    without = np.ones(n)
    without[rows] = 0.0  # the clean fit of the same samples, glitch rows left out
    clean, _, _ = fitting.fit_fixed_orientation(A, without, 1e-4, 10)
    bad = A.copy()
    bad[rows] = Rotation.from_rotvec(np.radians(40) * np.stack([unit(v) for v in rng.normal(size=(3, 3))])
                                     ).as_matrix() @ bad[rows]
    fit, weights, _ = fitting.fit_fixed_orientation(bad, np.ones(n), 1e-4, 10)
    assert np.all(weights[rows] < 1e-12)
    assert Rotation.from_matrix(fit.world_R_fixed.T @ clean.world_R_fixed).magnitude() < np.radians(0.005)


def door_demonstration(rng, n, span_deg, sign=1.0):
    arc = random_arc(rng, 0.35)
    door_R_tong = Rotation.random(random_state=rng.integers(1 << 30)).as_matrix()
    theta = sign * np.radians(np.linspace(0.0, span_deg, n))
    A = np.stack([rot(arc.axis, t) @ door_R_tong for t in theta])
    return arc, door_R_tong, theta, arc.point_at(theta), A


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_fit_rigid_axial_recovers_the_door(sign):
    rng = np.random.default_rng(12)
    n = 200
    arc, door_R_tong, theta, r, A = door_demonstration(rng, n, 40.0, sign)
    r_noisy, A_noisy = r + rng.normal(scale=SIGMA_M, size=r.shape), noisy(A, rng)
    fit, weights, _ = fitting.fit_rigid_axial(r_noisy, A_noisy, np.ones(n), SIGMA_M, SIGMA_RAD, 10)
    # The axis comes from the tongs' rotation: precise to ~ sigma_q / sqrt(n) / spread.
    assert angle_deg(fit.arc.axis, sign * arc.axis) < 0.3
    assert np.linalg.norm(fit.arc.center - arc.center) < 2e-3
    assert abs(fit.arc.radius - arc.radius) < 2e-3
    # At the first sample the door is at angle 0: door_R_tong is the first orientation.
    assert Rotation.from_matrix(fit.door_R_tong.T @ door_R_tong).magnitude() < np.radians(0.3)
    # The noise-free poses are (nearly) consistent with the fitted model.
    phi = fit.constraints(r, A)
    assert np.max(np.linalg.norm(phi[:, :3], axis=1)) < 3e-3
    # The demonstrated angle increases about the fitted axis.
    angles = fit.angles(r, A)
    assert np.unwrap(angles)[-1] - np.unwrap(angles)[0] > np.radians(38)


def test_fit_rigid_axial_ignores_glitches():
    rng = np.random.default_rng(13)
    n = 200
    arc, _, _, r, A = door_demonstration(rng, n, 40.0)
    r, A = r + rng.normal(scale=SIGMA_M, size=r.shape), noisy(A, rng)
    clean, _, _ = fitting.fit_rigid_axial(r, A, np.ones(n), SIGMA_M, SIGMA_RAD, 10)
    rows = np.array([25, 100, 160])
    r_bad, A_bad = glitch(r, rows, 0.05, rng), A.copy()
    A_bad[[60, 140]] = rot(unit(rng.normal(size=3)), np.radians(30)) @ A_bad[[60, 140]]
    fit, weights, _ = fitting.fit_rigid_axial(r_bad, A_bad, np.ones(n), SIGMA_M, SIGMA_RAD, 10)
    assert np.all(weights[np.r_[rows, 60, 140]] < 1e-12)
    assert angle_deg(fit.arc.axis, clean.arc.axis) < 0.05
    assert np.linalg.norm(fit.arc.center - clean.arc.center) < 2e-4
    assert abs(fit.arc.radius - clean.arc.radius) < 2e-4


# --- closed forms against the computations they replace ------------------------------------

def test_pivot_in_closed_form_is_the_least_squares_of_eq_1():
    """Centre d and l̄ ⊥ the tong axis minimising Σ w |r + A l̄ - d|², against
    numpy's lstsq on the stacked 3N x 5 design [-I, A e1, A e2]."""
    rng = np.random.default_rng(21)
    n = 150
    _, _, _, r, A = door_demonstration(rng, n, 35.0)
    r, A = r + rng.normal(scale=SIGMA_M, size=r.shape), noisy(A, rng)
    w = rng.uniform(0.2, 1.0, n)
    tong_axis = unit(rng.normal(size=3))
    e1, e2 = orthonormal_basis(tong_axis)
    design = np.concatenate([np.broadcast_to(-np.eye(3), (n, 3, 3)), (A @ e1)[:, :, None], (A @ e2)[:, :, None]],
                            axis=2)
    x = np.linalg.lstsq((design * np.sqrt(w)[:, None, None]).reshape(-1, 5),
                        -(r * np.sqrt(w)[:, None]).ravel(), rcond=None)[0]
    sums = (w.sum(), w @ r, np.einsum("n,nij->ij", w, A), np.einsum("n,nji,nj->i", w, A, r))
    centre, l_bar = fitting._pivot(sums, tong_axis)
    np.testing.assert_allclose(centre, x[:3], atol=1e-9)
    np.testing.assert_allclose(l_bar, x[3] * e1 + x[4] * e2, atol=1e-9)


def test_door_orientation_by_three_sums_is_the_chordal_mean_of_the_turned_back_poses():
    rng = np.random.default_rng(22)
    _, _, theta, _, A = door_demonstration(rng, 120, 60.0)
    A = noisy(A, rng, np.radians(3.0))
    axis, w = unit(rng.normal(size=3)), rng.uniform(0.0, 1.0, len(A))
    turned_back = np.stack([rot(axis, t).T @ a for t, a in zip(theta, A)])
    expected = Rotation.from_matrix(turned_back).mean(weights=w).as_matrix()
    np.testing.assert_allclose(fitting._door_R_tong(A, w, axis, theta), expected, atol=1e-10)


def test_arc_about_refines_as_gauss_newton_by_least_squares_does():
    """The centred 2x2 step against the 3-column step by numpy's lstsq (the
    circle about a held axis, three steps from Kasa's start, on a shallow arc)."""
    rng = np.random.default_rng(23)
    arc = random_arc(rng, 0.45)
    _, r = arc_samples(arc, 12.0, 150, rng, sigma=1e-3)
    w = rng.uniform(0.3, 1.0, len(r))
    axis = unit(arc.axis + rng.normal(scale=0.01, size=3))
    e1, e2 = orthonormal_basis(axis)
    xy = np.column_stack([r @ e1, r @ e2])
    centre_2d, radius = circle_fit.kasa(xy, w)
    for _ in range(3):
        offset = xy - centre_2d
        rho = np.linalg.norm(offset, axis=1)
        J = np.column_stack([-offset / rho[:, None], -np.ones(len(xy))])
        step = np.linalg.lstsq(J * np.sqrt(w)[:, None], -(rho - radius) * np.sqrt(w), rcond=None)[0]
        centre_2d, radius = centre_2d + step[:2], radius + step[2]
    got = fitting.arc_about(r, w, axis)
    along = w @ (r @ axis) / w.sum()
    np.testing.assert_allclose(got.center, centre_2d[0] * e1 + centre_2d[1] * e2 + along * axis, atol=1e-8)
    assert got.radius == pytest.approx(abs(radius), rel=1e-8)


def test_the_arc_of_exactly_collinear_points_is_the_lines_limit():
    travel = np.linspace(0.0, 0.4, 50)
    r = np.column_stack([travel, 0.3 * travel, -0.2 * travel]) + 0.7
    arc, _, _ = fitting.fit_arc(r, np.ones(len(r)), 1e-5, 10)
    assert arc.radius > 1e5 * 0.4
    np.testing.assert_allclose(np.abs(arc.constraints(r)).max(), 0.0, atol=1e-6)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_a_fitted_line_points_the_way_the_handle_went(sign):
    """A line's direction is an eigenvector, whose sign LAPACK picks; the fit turns it along
    the motion (first sample to last), for a path walked either way."""
    rng = np.random.default_rng(3)
    s = np.linspace(0.0, 0.3, 200)[:: int(sign)]
    way = np.array([0.6, -0.8, 0.0])
    r = s[:, None] * way + 1e-4 * rng.normal(size=(200, 3))
    line, _, _ = fitting.fit_line(r, np.ones(200), 1e-4, 5)
    assert line.direction @ (r[-1] - r[0]) > 0
    assert abs(line.direction @ way) == pytest.approx(1.0, abs=1e-6)


def test_the_fits_given_their_first_principal_axes_are_the_fits_that_compute_them():
    """The recognizer computes the principal axes of the evaluation rows once, for the
    line, the arc's first starts and the plane (``frame``): each fit answers exactly as
    it does when it computes them itself, glitches and all."""
    rng = np.random.default_rng(31)
    theta = np.radians(np.linspace(0.0, 35.0, 120))
    r = np.column_stack([0.4 * np.cos(theta), 0.4 * np.sin(theta), 0.02 * theta]) + rng.normal(0, SIGMA_M, (120, 3))
    r = glitch(r, np.array([10, 60]), 0.05, rng)
    weights = np.ones(len(r))
    frame = circle_fit.principal_axes(r, weights)
    line, line_given = fitting.fit_line(r, weights, 1e-5, 10), fitting.fit_line(r, weights, 1e-5, 10, frame)
    arc = fitting.fit_arc(r, weights, 1e-5, 10, line)
    arc_given = fitting.fit_arc(r, weights, 1e-5, 10, line_given, frame)
    plane, plane_given = fitting.fit_plane(r, weights, 1e-5, 10), fitting.fit_plane(r, weights, 1e-5, 10, (), frame)
    for (part, w, iterations), (given, w_given, iterations_given) in ((line, line_given), (arc, arc_given),
                                                                         (plane, plane_given)):
        assert iterations == iterations_given
        np.testing.assert_array_equal(w, w_given)
        for name, value in vars(part).items():
            if isinstance(value, np.ndarray):
                np.testing.assert_array_equal(value, vars(given)[name])
    assert arc[0].radius == arc_given[0].radius and abs(arc[0].radius - 0.4) < 0.01
