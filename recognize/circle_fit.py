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

from slipkit.core.rotations import cross, orthonormal_basis, row_norms

LINE_LIMIT_RADIUS_FACTOR = 1e6
MAX_REFINE_STEPS = 4


def principal_axes(r, weights):
    """Weighted centroid and eigenvectors of the scatter (ascending eigenvalues)."""
    centroid = weights @ r / weights.sum()
    centred = r - centroid
    scatter = (centred * weights[:, None]).T @ centred
    _, vectors = np.linalg.eigh(scatter)
    return centroid, vectors


def distances(r, centre, axis, radius):
    """Geometric residuals ``[h, rho - radius]`` (m), ``(2N,)``: the offset
    along the axis and the in-plane offset from the circle."""
    q = r - centre
    h = q @ axis
    rho = row_norms(q - np.outer(h, axis))
    return np.concatenate([h, rho - radius])


def _plane_frame(r, weights):
    centroid, axes = principal_axes(r, weights)
    normal = axes[:, 0]
    e1 = axes[:, 2]
    return centroid, normal, e1, cross(normal, e1)


def kasa(xy, w):
    """Kasa's circle fit in 2-D: centre and radius by linear least squares."""
    design = np.column_stack([xy, np.ones(len(xy))])
    target = -(xy**2).sum(axis=1)
    sw = np.sqrt(w)
    solution = np.linalg.lstsq(design * sw[:, None], target * sw, rcond=None)[0]
    centre = -0.5 * solution[:2]
    return centre, float(np.sqrt(max(centre @ centre - solution[2], 1e-12)))


def pratt(xy, w):
    """Pratt's circle fit in 2-D (centred data): centre and radius, or None
    when the best fit is a straight line (A = 0)."""
    z = (xy**2).sum(axis=1)
    design = np.column_stack([z, xy, np.ones(len(xy))])
    moments = (design * w[:, None]).T @ design / w.sum()
    constraint = np.array([[0, 0, 0, -2.0], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [-2.0, 0, 0, 0]])
    # M v = eta N v: with N's inverse, the eigenvector of the smallest non-negative eta.
    values, vectors = np.linalg.eig(np.linalg.solve(constraint, moments))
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


def line_limit(r, weights):
    """The circle of radius ``LINE_LIMIT_RADIUS_FACTOR`` times the extent that
    touches the weighted principal line at its centroid, bending towards the
    second principal axis: (centre, axis, radius)."""
    centroid, axes = principal_axes(r, weights)
    extent = float(np.ptp((r - centroid) @ axes[:, 2])) or 1.0
    radius = LINE_LIMIT_RADIUS_FACTOR * extent
    return centroid + radius * axes[:, 1], axes[:, 0], radius


def starts(r, weights):
    """The closed-form starts (centre, axis, radius) of a weighted arc fit."""
    centroid, normal, e1, e2 = _plane_frame(r, weights)
    xy = np.column_stack([(r - centroid) @ e1, (r - centroid) @ e2])
    found = [kasa(xy, weights), pratt(xy, weights)]
    return [(centroid + c[0] * e1 + c[1] * e2, normal, radius) for c, radius in filter(None, found)]


def _jacobian(r, centre, axis, radius):
    e1, e2 = orthonormal_basis(axis)
    q = r - centre
    h = q @ axis
    in_plane = q - np.outer(h, axis)
    u = in_plane / np.maximum(row_norms(in_plane), 1e-12)[:, None]
    n = len(r)
    J = np.zeros((2 * n, 6))
    J[:n, :3], J[:n, 3], J[:n, 4] = -axis, q @ e1, q @ e2
    J[n:, :3], J[n:, 3], J[n:, 4], J[n:, 5] = -u, -h * (u @ e1), -h * (u @ e2), -1.0
    return J, e1, e2


def refine(r, w, circle, steps=MAX_REFINE_STEPS):
    """Levenberg-Marquardt steps on the weighted geometric distances from
    ``circle`` = (centre, axis, radius); a step is taken only if it lowers
    the cost, so the result is never worse than the start."""
    centre, axis, radius = circle
    ww = np.concatenate([w, w])
    cost = float(ww @ distances(r, centre, axis, radius) ** 2)
    damping = 1e-6
    for _ in range(steps):
        J, e1, e2 = _jacobian(r, centre, axis, radius)
        e = distances(r, centre, axis, radius)
        JtW = J.T * ww
        H, g = JtW @ J, JtW @ e
        scale = np.diag(H).copy() + 1e-30
        while damping < 1e8:
            step = np.linalg.solve(H + damping * np.diag(scale), -g)
            new_axis = axis + step[3] * e1 + step[4] * e2
            candidate = (centre + step[:3], new_axis / np.linalg.norm(new_axis), radius + step[5])
            new_cost = float(ww @ distances(r, *candidate) ** 2)
            if new_cost <= cost:
                break
            damping *= 10.0
        else:
            break
        improvement = cost - new_cost
        centre, axis, radius = candidate
        cost, damping = new_cost, max(damping / 10.0, 1e-9)
        if improvement <= 1e-10 * max(cost, 1e-30):
            break
    return centre, axis, abs(radius)
