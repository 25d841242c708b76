"""Fitting every model to a recording: closed-form starts, then IRLS.

The paper fits each model by iteratively reweighted least squares (its
eq. 10). No fit here depends on a random start: each begins from a closed
form (weighted principal axes for the line and plane, an algebraic circle
fit, an SVD for the slip axis, a chordal mean for fixed orientations) and
IRLS then refines it with Tukey weights (``recognize.robust``).

Decision where the paper is vague: IRLS minimises geometric residuals (the
distance to the constraint, the angle to the allowed orientation) rather than
the raw Φ, whose components mix units; both vanish on the same poses, and the
geometric form makes the robust scale a physical noise level.

Inputs: ``r`` grasp-point positions ``(N, 3)`` (m) and ``A`` world_R_tong
``(N, 3, 3)``, only valid rows; ``weights`` ``(N,)`` initial weights (0 for
glitches). Every fit returns ``(part, weights, iterations)``.
"""

from __future__ import annotations

import numpy as np

from recognize import circle_fit, nesting
from recognize.circle_fit import line_limit, principal_axes
from recognize.models import Arc, FixedOrientation, Line, Plane, RigidAxial, SlipAxis
from recognize.robust import robust_scale, tukey_weights
from slipkit.core import small_linalg
from slipkit.core.rotations import (
    angle_between,
    chordal_mean,
    nearest_rotation,
    orthonormal_basis,
    orthonormal_frame,
    rotate_rows,
    row_norms,
    skew,
)
from slipkit.core.small_linalg import einsum

# IRLS stops when no weight moves by more than this: a Tukey weight that changes by
# one percent moves a fit by a small fraction of its own noise, and the slip axis's
# weights otherwise dither at 1e-3 for all ten iterations.
WEIGHTS_CONVERGED = 1e-2

_IDENTITY = np.eye(3)  # made once: np.eye costs more than the 3x3 arithmetic it serves
_IDENTITY.flags.writeable = False

def _irls(refit, residual, weights, floor, iterations):
    """Alternate ``part = refit(w)`` and ``w = tukey(residual(part))``.

    Samples with zero initial weight (glitches) stay out; every other sample
    may lose and regain weight as the fit moves.
    """
    allowed = weights > 0
    every = bool(allowed.all())  # no glitch left out: no row to mask
    part = refit(weights)
    for iteration in range(1, iterations + 1):
        errors = residual(part)
        new_weights = tukey_weights(errors, robust_scale(errors if every else errors[allowed], floor))
        if not every:
            new_weights *= allowed
        if new_weights.sum() < 3:
            return part, weights, iteration
        converged = np.abs(new_weights - weights).max() < WEIGHTS_CONVERGED
        weights = new_weights
        part = refit(weights)
        if converged:
            return part, weights, iteration
    return part, weights, iterations


def _axes(r, w, weights, frame):
    """``principal_axes(r, w)``, or ``frame`` where ``w`` is the initial ``weights``
    whose principal axes it is (the line, arc and plane fits all start from them)."""
    return frame if frame is not None and w is weights else principal_axes(r, w)


def fit_line(r, weights, floor_m, iterations, frame=None):
    """Line by weighted principal axes and IRLS; ``frame``: ``principal_axes(r,
    weights)`` when computed already."""
    def refit(w):
        centroid, axes = _axes(r, w, weights, frame)
        # The way the handle went, first sample to last: an eigenvector's sign is LAPACK's
        # whim, and a rounding-level change of the scatter would flip the result's direction.
        direction = axes[:, 2] if (r[-1] - r[0]) @ axes[:, 2] >= 0 else -axes[:, 2]
        return Line(origin=centroid + ((r[0] - centroid) @ direction) * direction, direction=direction)

    return _irls(refit, lambda line: row_norms(line.constraints(r)), weights, floor_m, iterations)


def _keep_cheapest(fit, special, residuals, allowed, floor, bounds=()):
    """``fit`` = (part, weights, iterations), or one of the ``special``
    candidate parts if it costs less on the ``allowed`` rows
    (``recognize.nesting``; the scale is the first special one's), with
    Tukey weights of its own residuals. ``residuals(parts)``: the per-row
    residuals of each part, ``(k, N)``. ``bounds``: ``nesting.Bound`` of the
    special models, each under its own scale; the cheapest candidate (by the
    common scale) that meets them all is kept, the cheapest of all where none does."""
    part, weights, iterations = fit
    if not special:
        return fit
    candidates = [part, *special]
    errors = residuals(candidates)
    # Tukey's loss is bounded, so one scale can rank the candidates otherwise than a special
    # model's own scale does (under a small scale a glitch costs every candidate the ceiling
    # c^2/6, under a large one it costs each by its distance): the ranking by the common scale
    # is checked against each special model's bound.
    order = np.argsort(nesting.costs(errors, allowed, nesting.common_scale(errors[1], allowed, floor)), kind="stable")
    best = next((int(k) for k in order if all(bound.holds(errors[k], allowed) for bound in bounds)), int(order[0]))
    if best == 0:
        return fit
    errors = errors[best]
    return candidates[best], tukey_weights(errors, robust_scale(errors[allowed > 0], floor)) * (allowed > 0), iterations


def fit_plane(r, weights, floor_m, iterations, special=(), frame=None):
    """Plane by weighted principal axes and IRLS; ``special``: planes that
    hold the line or the arc, each with the line's or the arc's
    ``nesting.Bound`` (``planes_holding``), kept if they cost less; ``frame``:
    ``principal_axes(r, weights)`` when computed already."""
    def refit(w):  # (origin, normal): a Plane, whose in-plane axes cost a frame, only at the end
        centroid, axes = _axes(r, w, weights, frame)
        return centroid, axes[:, 0]

    def residuals(planes):  # |n·(r - o)| of each plane, (k, N)
        normals = np.array([plane.normal for plane in planes])
        offsets = einsum("ij,ij->i", normals, np.array([plane.origin for plane in planes]))
        return np.abs(normals @ r.T - offsets[:, None])

    def residual(plane):
        origin, normal = plane
        return np.abs((r - origin) @ normal)

    (origin, normal), fitted_weights, fitted_iterations = _irls(refit, residual, weights, floor_m, iterations)
    fit = Plane(origin=origin, normal=normal), fitted_weights, fitted_iterations
    return _keep_cheapest(fit, [plane for plane, _ in special], residuals, weights, floor_m,
                          [bound for _, bound in special])


def planes_holding(r, weights, line, arc, floor_m) -> list:
    """The plane through the line closest to the points and the arc's plane
    (the planar base's special cases), each with the ``nesting.Bound`` of its
    path: the distances of the points from the line or the arc (m)."""
    centred = r - line.origin
    off_line = centred - np.outer(centred @ line.direction, line.direction)
    scatter = (off_line * weights[:, None]).T @ off_line
    _, vectors = small_linalg.eigh(scatter + 1e-12 * np.outer(line.direction, line.direction))
    normal = next(v for v in vectors.T if abs(v @ line.direction) < 0.5)  # smallest spread across the line
    planes = [Plane(origin=line.origin, normal=normal), Plane(origin=arc.center, normal=arc.axis)]
    return [(plane, nesting.Bound.of(row_norms(path.closest_point(r) - r), weights, floor_m))
            for plane, path in zip(planes, (line, arc))]


def arc_from(r, w, centre, axis, radius):
    """An ``Arc`` with ``zero_direction`` at the first inlier and the axis sign
    chosen so that the demonstrated angle increases overall."""
    return _oriented_arc(r, w, centre, axis, radius)[0]


def _oriented_arc(r, w, centre, axis, radius):
    """``arc_from``'s arc and the angle (rad) of every row of ``r`` on it."""
    inlier = w > 0
    offset = r[int(inlier.argmax())] - centre
    radial = offset - (offset @ axis) * axis
    arc = Arc(center=centre, axis=axis, radius=radius, zero_direction=radial / np.sqrt(radial @ radial))
    theta = arc.coordinate(r)
    inliers = theta[inlier]
    steps = inliers[1:] - inliers[:-1]
    if ((steps + np.pi) % (2.0 * np.pi) - np.pi).sum() < 0:  # the net turn, unwrapped
        # About the reversed axis every angle changes sign.
        return Arc(center=centre, axis=-axis, radius=radius, zero_direction=arc.zero_direction), -theta
    return arc, theta


def fit_arc(r, weights, floor_m, iterations, line=None, frame=None):
    """Circle in 3-D (``recognize.circle_fit``): the closed-form starts on all
    rows and on the robust line's inliers, each refined, the best by robust
    cost; then IRLS with damped geometric steps. The limit of the robust line
    competes at the end, so the arc never costs more than the line
    (``recognize.nesting``). ``line``: the line fit (part, weights,
    iterations) of the same rows, when made already; ``frame``: ``principal_axes(r,
    weights)`` likewise."""
    allowed = weights
    line_part, line_weights, _ = fit_line(r, weights, floor_m, iterations, frame) if line is None else line
    line_frame = principal_axes(r, line_weights)
    line = line_limit(r, line_weights, line_frame)
    scale = nesting.common_scale(row_norms(line_part.constraints(r)), line_weights, floor_m)
    starts = circle_fit.starts(r, weights, frame) + circle_fit.starts(r, line_weights, line_frame)
    # The closed forms ranked as they are (refining each first changes the order of
    # none but costs four times as much), the line's limit among them.
    candidates = [*starts, line]
    start_costs = nesting.costs(nesting.circle_distances(r, candidates), allowed, scale)
    line_cost = float(start_costs[-1])
    best = candidates[int(np.argmin(start_costs))]
    state = [circle_fit.refined(r, weights, best, steps=2) if best is not line else (*line, None, None)]

    def refit(w):  # from where the last refinement ended, with its offsets
        state[0] = circle_fit.refined(r, w, state[0][:3], steps=2, offsets=state[0][4], start_distances=state[0][3])
        return Arc(center=state[0][0], axis=state[0][1], radius=state[0][2], zero_direction=None)

    n = len(r)

    def residual(arc):  # |Φ| of the arc (eqs. 5-6) from the last refinement's [h, rho - R]
        h, in_plane = state[0][3][:n], state[0][3][n:]
        return np.hypot(h, np.hypot(in_plane + arc.radius, h) - arc.radius)

    arc, weights, iterations = _irls(refit, residual, weights, floor_m, iterations)
    fitted = (arc.center, arc.axis, arc.radius)
    if line_cost < nesting.cost(np.hypot(state[0][3][:n], state[0][3][n:]), allowed, scale):
        fitted, weights = line, line_weights
    return arc_from(r, weights, *fitted), weights, iterations


def fit_slip_axis(A, weights, floor_rad, iterations, special=()):
    """World axis ``s`` and tong axis ``s̄`` maximising ``Σ w (A s̄)·s``:
    the leading singular pair of ``Σ w A`` (closed form at every iteration)."""
    flat = A.reshape(-1, 9)

    def refit(w):
        return _slip_axis((w @ flat).reshape(3, 3))

    def residuals(parts):  # angle of A s̄ from s, (k, N): (A s̄)·s = Σ_ij A_ij s_i s̄_j
        pairs = np.array([np.outer(part.world_axis, part.tong_axis).ravel() for part in parts])
        return np.arccos(np.minimum(np.maximum(pairs @ flat.T, -1.0), 1.0))

    def residual(part):
        return np.arccos(np.minimum(np.maximum(rotate_rows(A, part.tong_axis) @ part.world_axis, -1.0), 1.0))

    return _keep_cheapest(_irls(refit, residual, weights, floor_rad, iterations), list(special), residuals, weights,
                          floor_rad)


def _slip_axis(weighted_sum):
    """The slip axis of ``Σ w A`` ``(3, 3)``: its leading singular pair."""
    U, _, Vt = small_linalg.svd(weighted_sum)
    return SlipAxis(tong_axis=Vt[0], world_axis=U[:, 0])


def slips_holding(fixed: FixedOrientation | None = None, door: RigidAxial | None = None) -> list:
    """Slip axes that a fixed orientation (each of its axes) and a rigid door
    (its hinge) keep: the slip model's special cases."""
    special = []
    if door is not None:
        special.append(SlipAxis(tong_axis=door.door_R_tong.T @ door.arc.axis, world_axis=door.arc.axis))
    if fixed is not None:
        special += [SlipAxis(tong_axis=np.eye(3)[k], world_axis=fixed.world_R_fixed[:, k]) for k in range(3)]
    return special


def fit_fixed_orientation(A, weights, floor_rad, iterations):
    def refit(w):
        return FixedOrientation(world_R_fixed=chordal_mean(A, w))

    return _irls(refit, lambda part: angle_between(A, part.world_R_fixed), weights, floor_rad, iterations)


def _pivot(weighted_sums, tong_axis):
    """Centre ``d`` and tong-frame vector ``l̄`` ⊥ ``tong_axis`` minimising
    ``Σ w |r + A l̄ - d|²`` (paper eq. 1): linear least squares, in closed
    form from ``weighted_sums`` = (Σ w, Σ w r, Σ w A, Σ w Aᵀ r).

    With ``l̄ = α e1 + β e2`` and ``a = A e1``, ``b = A e2`` (unit and
    orthogonal, A being a rotation) the normal equations are
    ``W d - α u - β v = Σ w r``, ``α = (u·d - e1·P) / W``, ``β = (v·d - e2·P) / W``
    with ``u = (Σ w A) e1``, ``v = (Σ w A) e2``, ``P = Σ w Aᵀ r``; so ``d``
    solves ``(W I - (u uᵀ + v vᵀ) / W) d = Σ w r - (u e1·P + v e2·P) / W``.
    """
    total, first, S, P = weighted_sums
    E = orthonormal_frame(tong_axis)[:2]  # rows e1, e2
    UV = E @ S.T  # rows u, v
    p = E @ P
    normal = (total + 1e-12) * _IDENTITY - UV.T @ UV / total
    centre = small_linalg.solve(normal, first - UV.T @ p / total)
    return centre, ((UV @ centre - p) / total) @ E


def _door_R_tong(A, weights, axis, theta):
    """The chordal mean of ``Rot(axis, θ_i)ᵀ A_i``: with Rodrigues'
    ``Rot = I + sin θ K + (1 - cos θ) K²`` (``K = [axis]x``), the weighted sum
    is ``Σ w A - K Σ w sin θ A + K² Σ w (1 - cos θ) A``: three weighted
    sums of the orientations, no rotation per sample."""
    rows = np.empty((3, len(theta)))  # w, w sin θ, w (1 - cos θ), written in place (np.array of a list copies)
    rows[0] = weights
    np.multiply(weights, np.sin(theta), out=rows[1])
    np.subtract(1.0, np.cos(theta), out=rows[2])
    rows[2] *= weights
    sums = rows @ A.reshape(-1, 9)
    K = skew(axis)
    return nearest_rotation(sums[0].reshape(3, 3) + K @ (K @ sums[2].reshape(3, 3) - sums[1].reshape(3, 3)))


def fit_rigid_axial(r, A, weights, position_scale_m, orientation_scale_rad, iterations):
    """Tongs fixed to a door (paper eqs. 1–4), from position and orientation
    together, with a hinge of its own (the recognizer checks it against the
    chosen arc's, see ``recognize.recognizer._rigid_axial``).

    The hinge axis is the world axis that a tong-frame axis stays on (the
    slip-axis SVD); centre and ``l̄`` then solve eq. 1 by linear least squares
    with ``l̄`` ⊥ the axis (eq. 2 fixes the gauge along it). Using the
    orientation this way makes the rigid model's axis as precise as the
    tongs' rotation, not only as the arc's shape.
    """
    flat = A.reshape(-1, 9)
    stacked = A.reshape(-1, 3)  # rows (sample, j) of A[:, j, :]

    def refit(w):
        S = (w @ flat).reshape(3, 3)
        axis_fit = _slip_axis(S)
        weighted_sums = (float(w.sum()), w @ r, S, (w[:, None] * r).ravel() @ stacked)
        centre, l_bar = _pivot(weighted_sums, axis_fit.tong_axis)
        arc, theta = _oriented_arc(r, w, centre, axis_fit.world_axis, float(np.sqrt(l_bar @ l_bar)))
        return RigidAxial(arc, _door_R_tong(A, w, arc.axis, theta), position_scale_m, orientation_scale_rad)

    def residual(part):  # the grasp point's miss of eq. 1, |r + A l̄ - d|
        return row_norms(r + rotate_rows(A, part.l_bar) - part.arc.center)

    return _irls(refit, residual, weights, position_scale_m, iterations)


def arc_about(r, weights, axis):
    """The circle about a given world ``axis`` closest to the points: centre
    and radius by Kasa's fit in the plane across the axis, refined with the
    axis held (the rigid door's hinge when the tongs' rotation gives its axis)."""
    e1, e2 = orthonormal_basis(axis)
    total = float(weights.sum())
    along = float(weights @ (r @ axis) / total)
    xy = r @ np.array([e1, e2]).T
    centre_2d, radius = circle_fit.kasa(xy, weights)
    for _ in range(3):  # Gauss-Newton on the in-plane distances, axis fixed
        offset = xy - centre_2d
        rho = np.maximum(row_norms(offset), 1e-12)
        # Distances' Jacobian [-offset / rho, -1]: the radius step is the weighted mean of
        # what the centre's step leaves, so the centre's solves the centred 2x2 problem.
        U, miss = -offset / rho[:, None], rho - radius
        U_mean, miss_mean = weights @ U / total, float(weights @ miss) / total
        Uc = U - U_mean
        weighted = Uc.T * weights
        normal = weighted @ Uc
        step = small_linalg.solve(normal + 1e-15 * (normal[0, 0] + normal[1, 1] + 1e-300) * np.eye(2),
                               -(weighted @ (miss - miss_mean)))
        centre_2d, radius = centre_2d + step, radius + float(U_mean @ step) + miss_mean
    centre = centre_2d[0] * e1 + centre_2d[1] * e2 + along * axis
    return arc_from(r, weights, centre, axis, abs(float(radius)))


def door_orientation(arc, r, A, weights, position_scale_m, orientation_scale_rad):
    """The rigid axial model on a given ``arc``: the tongs' orientation in the
    door frame is the chordal mean of ``Rot(axis, θ_i)ᵀ A_i`` at the door
    angles of the grasp positions."""
    door_R_tong = _door_R_tong(A, weights, arc.axis, arc.coordinate(r))
    return RigidAxial(arc, door_R_tong, position_scale_m, orientation_scale_rad)
