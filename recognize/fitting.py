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
from slipkit.core.rotations import (
    angle_between,
    chordal_mean,
    orthonormal_basis,
    rotations_about_axis,
    row_norms,
)

# IRLS stops when no weight moves by more than this: a Tukey weight that changes by
# one percent moves a fit by a small fraction of its own noise, and the slip axis's
# weights otherwise dither at 1e-3 for all ten iterations.
WEIGHTS_CONVERGED = 1e-2

def _irls(refit, residual, weights, floor, iterations):
    """Alternate ``part = refit(w)`` and ``w = tukey(residual(part))``.

    Samples with zero initial weight (glitches) stay out; every other sample
    may lose and regain weight as the fit moves.
    """
    allowed = weights > 0
    part = refit(weights)
    for iteration in range(1, iterations + 1):
        errors = residual(part)
        new_weights = tukey_weights(errors, robust_scale(errors[allowed], floor)) * allowed
        if new_weights.sum() < 3:
            return part, weights, iteration
        converged = np.max(np.abs(new_weights - weights)) < WEIGHTS_CONVERGED
        weights = new_weights
        part = refit(weights)
        if converged:
            return part, weights, iteration
    return part, weights, iterations


def fit_line(r, weights, floor_m, iterations):
    def refit(w):
        centroid, axes = principal_axes(r, w)
        direction = axes[:, 2]
        return Line(origin=centroid + ((r[0] - centroid) @ direction) * direction, direction=direction)

    return _irls(refit, lambda line: row_norms(line.constraints(r)), weights, floor_m, iterations)


def _keep_cheapest(fit, special, residual, allowed, floor):
    """``fit`` = (part, weights, iterations), or one of the ``special``
    candidate parts if it costs less on the ``allowed`` rows
    (``recognize.nesting``; the scale is the first special one's), with
    Tukey weights of its own residuals."""
    part, weights, iterations = fit
    if not special:
        return fit
    scale = nesting.common_scale(residual(special[0]), allowed, floor)
    best = nesting.cheapest([part, *special], residual, allowed, scale)
    if best is part:
        return fit
    errors = residual(best)
    return best, tukey_weights(errors, robust_scale(errors[allowed > 0], floor)) * (allowed > 0), iterations


def fit_plane(r, weights, floor_m, iterations, special=()):
    """Plane by weighted principal axes and IRLS; ``special``: planes that
    hold the line or the arc (``planes_holding``), kept if they cost less."""
    def refit(w):
        centroid, axes = principal_axes(r, w)
        return Plane(origin=centroid, normal=axes[:, 0])

    def residual(plane):
        return np.abs(plane.constraints(r)[:, 0])

    return _keep_cheapest(_irls(refit, residual, weights, floor_m, iterations), list(special), residual, weights,
                          floor_m)


def planes_holding(r, weights, line, arc) -> list:
    """The arc's plane and the plane through the line closest to the points:
    the planar base's special cases."""
    centred = r - line.origin
    off_line = centred - np.outer(centred @ line.direction, line.direction)
    scatter = (off_line * weights[:, None]).T @ off_line
    _, vectors = np.linalg.eigh(scatter + 1e-12 * np.outer(line.direction, line.direction))
    normal = next(v for v in vectors.T if abs(v @ line.direction) < 0.5)  # smallest spread across the line
    return [Plane(origin=line.origin, normal=normal), Plane(origin=arc.center, normal=arc.axis)]


def arc_from(r, w, centre, axis, radius):
    """An ``Arc`` with ``zero_direction`` at the first inlier and the axis sign
    chosen so that the demonstrated angle increases overall."""
    first = np.flatnonzero(w > 0)[0]
    zero = Arc(center=centre, axis=axis, radius=radius, zero_direction=None).in_plane_direction(r[[first]])[0]
    arc = Arc(center=centre, axis=axis, radius=radius, zero_direction=zero)
    steps = np.diff(arc.coordinate(r[w > 0]))
    if np.sum((steps + np.pi) % (2.0 * np.pi) - np.pi) < 0:  # the net turn, unwrapped
        arc = Arc(center=centre, axis=-axis, radius=radius, zero_direction=zero)
    return arc


def fit_arc(r, weights, floor_m, iterations, line=None):
    """Circle in 3-D (``recognize.circle_fit``): the closed-form starts on all
    rows and on the robust line's inliers, each refined, the best by robust
    cost; then IRLS with damped geometric steps. The limit of the robust line
    competes at the end, so the arc never costs more than the line
    (``recognize.nesting``). ``line``: the line fit (part, weights,
    iterations) of the same rows, when made already."""
    allowed = weights
    line_part, line_weights, _ = fit_line(r, weights, floor_m, iterations) if line is None else line
    line = line_limit(r, line_weights)
    scale = nesting.common_scale(row_norms(line_part.constraints(r)), line_weights, floor_m)
    starts = circle_fit.starts(r, weights) + circle_fit.starts(r, line_weights)
    # The closed forms ranked as they are (refining each first changes the order of
    # none but costs four times as much), the line's limit among them.
    best = min([*starts, line], key=lambda c: nesting.circle_cost(r, c, allowed, scale))
    state = [circle_fit.refine(r, weights, best, steps=2) if best is not line else line]

    def refit(w):
        state[0] = circle_fit.refine(r, w, state[0], steps=2)
        return Arc(center=state[0][0], axis=state[0][1], radius=state[0][2], zero_direction=None)

    def residual(arc):
        return row_norms(arc.constraints(r))

    arc, weights, iterations = _irls(refit, residual, weights, floor_m, iterations)
    fitted = (arc.center, arc.axis, arc.radius)
    if nesting.circle_cost(r, line, allowed, scale) < nesting.circle_cost(r, fitted, allowed, scale):
        fitted, weights = line, line_weights
    return arc_from(r, weights, *fitted), weights, iterations


def fit_slip_axis(A, weights, floor_rad, iterations, special=()):
    """World axis ``s`` and tong axis ``s̄`` maximising ``Σ w (A s̄)·s``:
    the leading singular pair of ``Σ w A`` (closed form at every iteration)."""
    def refit(w):
        U, _, Vt = np.linalg.svd(np.einsum("n,nij->ij", w, A))
        return SlipAxis(tong_axis=Vt[0], world_axis=U[:, 0])

    def residual(part):
        return np.arccos(np.clip((A @ part.tong_axis) @ part.world_axis, -1.0, 1.0))

    return _keep_cheapest(_irls(refit, residual, weights, floor_rad, iterations), list(special), residual, weights,
                          floor_rad)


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


def _pivot(r, A, weights, tong_axis):
    """Centre ``d`` and tong-frame vector ``l̄`` ⊥ ``tong_axis`` minimising
    ``Σ w |r + A l̄ - d|²`` (paper eq. 1): linear least squares."""
    e1, e2 = orthonormal_basis(tong_axis)
    design = np.zeros((len(r), 3, 5))
    design[:, :, :3] = -np.eye(3)
    design[:, :, 3], design[:, :, 4] = A @ e1, A @ e2
    normal = np.einsum("n,nki,nkj->ij", weights, design, design)
    rhs = np.einsum("n,nki,nk->i", weights, design, -r)
    x = np.linalg.solve(normal + 1e-12 * np.eye(5), rhs)
    return x[:3], x[3] * e1 + x[4] * e2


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
    def refit(w):
        axis_fit = fit_slip_axis(A, w, orientation_scale_rad, 0)[0]
        centre, l_bar = _pivot(r, A, w, axis_fit.tong_axis)
        axis = axis_fit.world_axis
        radius = float(np.linalg.norm(l_bar))
        arc = arc_from(r, w, centre, axis, radius)
        theta = arc.coordinate(r - np.outer((r - centre) @ arc.axis, arc.axis))
        door_R_tong = chordal_mean(np.swapaxes(rotations_about_axis(arc.axis, theta), 1, 2) @ A, w)
        return RigidAxial(arc, door_R_tong, position_scale_m, orientation_scale_rad)

    def residual(part):
        return row_norms(part.constraints(r, A)[:, :3])

    return _irls(refit, residual, weights, position_scale_m, iterations)


def arc_about(r, weights, axis):
    """The circle about a given world ``axis`` closest to the points: centre
    and radius by Kasa's fit in the plane across the axis, refined with the
    axis held (the rigid door's hinge when the tongs' rotation gives its axis)."""
    e1, e2 = orthonormal_basis(axis)
    along = float(weights @ (r @ axis) / weights.sum())
    xy = np.column_stack([r @ e1, r @ e2])
    centre_2d, radius = circle_fit.kasa(xy, weights)
    for _ in range(3):  # Gauss-Newton on the in-plane distances, axis fixed
        offset = xy - centre_2d
        rho = np.maximum(row_norms(offset), 1e-12)
        J = np.column_stack([-offset / rho[:, None], -np.ones(len(xy))])
        step = np.linalg.lstsq(J * np.sqrt(weights)[:, None], -(rho - radius) * np.sqrt(weights), rcond=None)[0]
        centre_2d, radius = centre_2d + step[:2], radius + step[2]
    centre = centre_2d[0] * e1 + centre_2d[1] * e2 + along * axis
    return arc_from(r, weights, centre, axis, abs(float(radius)))


def door_orientation(arc, r, A, weights, position_scale_m, orientation_scale_rad):
    """The rigid axial model on a given ``arc``: the tongs' orientation in the
    door frame is the chordal mean of ``Rot(axis, θ_i)ᵀ A_i`` at the door
    angles of the grasp positions."""
    theta = arc.coordinate(r)
    door_R_tong = chordal_mean(np.swapaxes(rotations_about_axis(arc.axis, theta), 1, 2) @ A, weights)
    return RigidAxial(arc, door_R_tong, position_scale_m, orientation_scale_rad)
