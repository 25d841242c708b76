"""Fitting a circle in 3-D to grasp-point positions: closed-form starts and
a damped geometric refinement that never accepts a worse circle.

Decision where the paper is vague ("fitted by IRLS"): a door opened 8 deg or
a rail bent by 4 deg is a very shallow arc, and on such arcs Kasa's algebraic
fit, the usual start, is biased towards small circles while a Gauss-Newton step
on (centre, axis, radius) is nearly singular along the line that moves the
centre and the radius together. So the arc is started from several closed
forms and the geometric refinement is a Levenberg-Marquardt loop that only
takes steps that lower the weighted squared distance:

- Kasa's fit in the plane of the principal axes (well-posed for wide arcs);
- Pratt's fit in that plane, whose parameters (A, B, C, D) of
  ``A (x^2 + y^2) + B x + C y + D = 0`` with ``B^2 + C^2 - 4 A D = 1``
  include the straight line (A = 0) continuously, so it is unbiased on
  shallow arcs;
- the line's limit (``line_limit``): a circle of radius 10^6 times the
  motion's extent tangent to the principal line, whose distances differ from
  the line's by less than a micrometre in a metre of travel. It makes the
  arc's cost never exceed the line's (``recognize.nesting``).

Units: m. ``r`` ``(N, 3)`` world frame; ``weights`` ``(N,)``.
"""

from __future__ import annotations

import numpy as np

from slipkit.core import small_linalg
from slipkit.core.rotations import cross, ones_vector, orthonormal_frame

LINE_LIMIT_RADIUS_FACTOR = 1e6
MAX_REFINE_STEPS = 4
PRATT_NEWTON_STEPS = 20  # Newton from zero converges in a handful; more means it wanders
CONVERGED = 1e-10  # the refinement stops at a relative gain in cost no larger than this
# A relative gain in cost that a step cannot be told to make: ten times the cost's
# rounding (a sum of 2N squares, seen at 1e-14 of it).
ROUNDING = 1e-13
# The inverse of Pratt's constraint matrix N = [[0, 0, 0, -2], [0, 1, 0, 0], [0, 0, 1, 0], [-2, 0, 0, 0]].
_IDENTITY_6 = np.eye(6)  # made once, for the damping
_IDENTITY_6.flags.writeable = False
_PRATT_CONSTRAINT_INVERSE = np.array([[0, 0, 0, -0.5], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [-0.5, 0, 0, 0]])


def principal_axes(r, weights):
    """Weighted centroid and eigenvectors of the scatter (ascending eigenvalues)."""
    centroid = weights @ r / weights.sum()
    centred = r - centroid
    scatter = (centred * weights[:, None]).T @ centred
    _, vectors = small_linalg.eigh(scatter)
    return centroid, vectors


def distances(r, centre, axis, radius):
    """Geometric residuals ``[h, rho - radius]`` (m), ``(2N,)``: the offset
    along the axis and the in-plane offset from the circle."""
    return _Offsets(r, centre, axis).distances(radius)


class _Offsets:
    """``r - centre`` in the frame ``(e1, e2, axis)`` of ``orthonormal_basis(axis)``:
    ``local`` ``(3, N)`` (one row per frame axis), ``rho`` the in-plane distance
    from the axis (m). One product with the frame gives what the residuals and
    the Jacobian of a circle both need; as rows, every later operation runs
    along contiguous memory (columns of an ``(N, 3)`` array are strided)."""

    def __init__(self, r, centre, axis):
        self.frame = orthonormal_frame(axis)  # rows e1, e2, axis
        self.local = self.frame @ (r - centre).T
        self.rho = np.hypot(self.local[0], self.local[1])

    def distances(self, radius):
        return np.concatenate([self.local[2], self.rho - radius])

    def jacobian_rows(self, out=None):
        """The transposed Jacobian: d distances / d (centre (3), axis tilt along e1
        and e2, radius) as rows, ``(6, 2N)`` (tilt: ``axis + a e1 + b e2``
        normalised); ``out``: an earlier one of the same points to write it into
        (its constant row is kept)."""
        n = self.rho.size
        xy, h = self.local[:2], self.local[2]
        u = xy / np.maximum(self.rho, 1e-12)  # in-plane unit direction, (e1, e2) coordinates, (2, N)
        J_rows = out
        if J_rows is None:
            J_rows = np.empty((6, 2 * n))
            J_rows[5, :n], J_rows[5, n:] = 0.0, -1.0
        J_rows[:3, :n], J_rows[3:5, :n] = -self.frame[2][:, None], xy
        J_rows[:3, n:], J_rows[3:5, n:] = -self.frame[:2].T @ u, -h * u
        return J_rows


def kasa(xy, w):
    """Kasa's circle fit in 2-D: centre and radius by weighted linear least
    squares, solved by its normal equations on the points taken about their
    weighted mean (the fit moves with the points). There the design's
    columns ``(x, y)`` are orthogonal to the constant one, so the centre
    solves a 2x2 system as well conditioned as the points' own spread and
    the constant follows from the mean."""
    total = w.sum()
    mean = w @ xy / total
    p = xy - mean
    z = np.square(p) @ ones_vector(p.shape[1])
    weighted = p.T * w
    # x² + y² + B x + C y + D = 0 in least squares: [B, C] from the centred 2x2 system, D = -mean z.
    normal = weighted @ p
    (a, b), (_, c) = normal.tolist()
    if a * c - b * b > 1e-24 * (a + c) ** 2:  # the spreads' ratio above 1e-12: a 2x2 solve resolves it
        bc = small_linalg.solve(normal, -(weighted @ z))
    else:  # collinear points: the least-norm solution of the weighted design, as lstsq gives it
        root = np.sqrt(w)
        bc = np.linalg.lstsq(p * root[:, None], -z * root, rcond=None)[0]
    centre = -0.5 * bc
    return centre + mean, float(np.sqrt(max(centre @ centre + float(w @ z) / total, 1e-12)))


def pratt(xy, w):
    """Pratt's circle fit in 2-D: centre and radius, or None when the best
    fit is a straight line (A = 0).

    The generalised eigenproblem ``M v = η N v`` of the weighted moments ``M``
    and Pratt's constraint ``N``, at its smallest non-negative ``η``: that
    ``η`` is the first root above zero of ``det(M - η N)``, a quartic whose
    coefficients are the moments about the weighted centroid; Newton's method
    from zero reaches it (Chernov, "Circular and Linear Regression", 2010,
    §5.6), and the centre follows in closed form. Where Newton's method
    leaves that root (a step away from it, a negative root), the
    eigenproblem is solved as such (``_pratt_by_eigenvectors``).
    """
    total = w.sum()
    mean = w @ xy / total
    p = xy - mean
    z = np.square(p) @ ones_vector(p.shape[1])
    F = np.empty((len(p), 3))  # columns x, y, z (np.column_stack's wrapper costs more than the copy)
    F[:, :2], F[:, 2] = p, z
    (mxx, mxy, mxz), (_, myy, myz), (_, _, mzz) = ((F.T * w) @ F / total).tolist()
    mz = mxx + myy
    cov_xy = mxx * myy - mxy * mxy
    a2 = 4.0 * cov_xy - 3.0 * mz * mz - mzz
    a1 = mzz * mz + 4.0 * cov_xy * mz - mxz * mxz - myz * myz - mz * mz * mz
    a0 = mxz * mxz * myy + myz * myz * mxx - mzz * cov_xy - 2.0 * mxz * myz * mxy + mz * mz * cov_xy
    x, y = 0.0, np.inf
    for _ in range(PRATT_NEWTON_STEPS):
        y_old, y = y, a0 + x * (a1 + x * (a2 + 4.0 * x * x))
        slope = a1 + x * (2.0 * a2 + 16.0 * x * x)
        if abs(y) > abs(y_old) or slope == 0.0:
            return _pratt_by_eigenvectors(xy, w)
        x_old, x = x, x - y / slope
        if x < 0.0:
            return _pratt_by_eigenvectors(xy, w)
        if abs(x - x_old) <= 1e-12 * abs(x):
            break
    det = 2.0 * (x * x - x * mz + cov_xy)
    numerator = (mxz * (myy - x) - myz * mxy, myz * (mxx - x) - mxz * mxy)
    if max(abs(numerator[0]), abs(numerator[1])) >= 0.5e12 * abs(det):  # (near) collinear: a straight line
        return None
    centre = np.array(numerator) / det
    radius_sq = centre @ centre + mz + 2.0 * x
    return (centre + mean, float(np.sqrt(radius_sq))) if radius_sq > 0 else None


def _pratt_by_eigenvectors(xy, w):
    """``pratt`` by the eigenvectors of ``N⁻¹ M`` (centred data)."""
    z = (xy**2).sum(axis=1)
    design = np.column_stack([z, xy, np.ones(len(xy))])
    moments = (design * w[:, None]).T @ design / w.sum()
    # M v = eta N v: with N's inverse, the eigenvector of the smallest non-negative eta.
    values, vectors = np.linalg.eig(_PRATT_CONSTRAINT_INVERSE @ moments)
    values, vectors = values.real, vectors.real
    usable = np.flatnonzero(values > -1e-12 * max(abs(values).max(), 1e-300))
    if usable.size == 0:
        return None
    a, b, c, d = vectors[:, usable[np.argmin(values[usable])]]
    if abs(a) < 1e-12 * max(abs(b), abs(c), 1e-300):
        return None
    centre = np.array([-b, -c]) / (2.0 * a)
    radius_sq = centre @ centre - d / a
    return (centre, float(np.sqrt(radius_sq))) if radius_sq > 0 else None


def line_limit(r, weights, frame=None):
    """The circle of radius ``LINE_LIMIT_RADIUS_FACTOR`` times the extent that
    touches the weighted principal line at its centroid, bending towards the
    second principal axis: (centre, axis, radius). ``frame``:
    ``principal_axes(r, weights)`` when computed already."""
    centroid, axes = principal_axes(r, weights) if frame is None else frame
    travel = (r - centroid) @ axes[:, 2]
    extent = float(travel.max() - travel.min()) or 1.0  # np.ptp, without its wrapper
    radius = LINE_LIMIT_RADIUS_FACTOR * extent
    return centroid + radius * axes[:, 1], axes[:, 0], radius


def starts(r, weights, frame=None):
    """The closed-form starts (centre, axis, radius) of a weighted arc fit;
    ``frame``: ``principal_axes(r, weights)`` when computed already."""
    centroid, axes = principal_axes(r, weights) if frame is None else frame
    normal, e1 = axes[:, 0], axes[:, 2]
    e2 = cross(normal, e1)
    xy = (r - centroid) @ np.array([e1, e2]).T
    found = [kasa(xy, weights), pratt(xy, weights)]
    return [(centroid + c[0] * e1 + c[1] * e2, normal, radius) for c, radius in filter(None, found)]


def refined(r, w, circle, steps=MAX_REFINE_STEPS, offsets=None, start_distances=None):
    """Levenberg-Marquardt steps on the weighted geometric distances from
    ``circle`` = (centre, axis, radius); a step is taken only if it lowers
    the cost, so the result is never worse than the start. Returns the
    refined (centre, axis, radius), the ``distances`` of ``r`` from that
    circle and its offsets (``_Offsets``), which the refinement computed
    already; ``offsets`` and ``start_distances``: those of the start, when a
    refinement with other weights ended there."""
    centre, axis, radius = circle
    ww = np.concatenate([w, w])
    offsets = _Offsets(r, centre, axis) if offsets is None else offsets
    e = offsets.distances(radius) if start_distances is None else start_distances
    cost = float(ww @ (e * e))
    damping = 1e-6
    J_rows = None
    for _ in range(steps):
        J_rows = offsets.jacobian_rows(J_rows)
        JtW = J_rows * ww
        H, g = JtW @ J_rows.T, JtW @ e
        # Marquardt's: each parameter damped by its own curvature (a diagonal matrix
        # as a row times the identity: np.diag's wrapper costs more than the product)
        scale = (H.diagonal() + 1e-30) * _IDENTITY_6
        minus_g = -g
        accepted = False
        while damping < 1e8:
            step = small_linalg.solve(H + damping * scale, minus_g)
            if -(2.0 * (g @ step) + step @ H @ step) <= ROUNDING * cost:
                # The linearised gain of this step (more damping only shrinks it) is
                # within the cost's own rounding: no step can lower the cost measurably,
                # and the comparison with rounding noise would otherwise reject step
                # after step up to the largest damping.
                break
            new_axis = axis + step[3:5] @ offsets.frame[:2]
            new_axis = new_axis / np.sqrt(new_axis @ new_axis)
            candidate = _Offsets(r, centre + step[:3], new_axis)
            new_e = candidate.distances(radius + step[5])
            new_cost = float(ww @ (new_e * new_e))
            if new_cost <= cost:
                accepted = True
                break
            damping *= 10.0
        if not accepted:
            break
        improvement = cost - new_cost
        centre, axis, radius, offsets, e = centre + step[:3], new_axis, radius + step[5], candidate, new_e
        cost, damping = new_cost, max(damping / 10.0, 1e-9)
        if improvement <= CONVERGED * max(cost, 1e-30):
            break
    if radius < 0:  # the same circle; its distances with the radius as returned
        radius = -radius
        e = offsets.distances(radius)
    return centre, axis, radius, e, offsets
