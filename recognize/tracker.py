"""How far a tracker's orientation departs from the rotation its positions imply.

A camera tracker measures a marker's position well and its orientation worse:
the reported rotation lags (filtering), is scaled (depth error on a small
marker) or offset. None of that is slip. On a door the positions imply the
door's rotation: the grasp point's angle ``θ(t)`` about the fitted hinge. A
rigid grasp turns the tongs by the same angle; a slipping grasp by visibly
less (the hand lags the door by tens of degrees). This module measures the
tongs' turn ``φ(t)`` about the hinge axis and fits

    φ(t) = scale · θ(t - lag) + bias

over lags within ±``tracker_max_lag_s`` (5 ms apart), by least squares.

The recognizer then models the tracker's error explicitly instead of widening
an error level until every model fits: it aligns the orientation stream by
``lag``, and, when the scale is within ``tracker_scale_tolerance`` of one (a
tracker's error, not a hand turning less than the door), takes the scale
error out of the orientations (``corrected``). The fitted scale is then
evidence of its own (``turn_probabilities``): rigid predicts a scale near
one, slip one well below it, free anything; the likelihoods of the measured
scale under each are the third probability set of the interaction, beside
the residuals' and the friction's. A scale further from one is not corrected:
it is what slip looks like.

Units: s, rad. Frames: world.
"""

from __future__ import annotations

import math

import numpy as np

from recognize.order_statistics import percentile, percentiles
from recognize.robust import median
from recognize.selection import blurred_uniform
from slipkit.core.rotations import ones_vector, orthonormal_frame, rotate_rows, rotations_about_axis, unwrapped

LAG_STEP_S = 0.005
MEASURED = ("lag_s", "scale", "bias_rad", "residual_rad", "departure_p95_rad", "door_turn_rad")  # measure's keys
EDGE_SOFTNESS = 0.02  # scale units: how sharply each interaction's range ends
SLIP_SCALE_LOW = -0.5  # a slipping hand may turn back a little against the door
FREE_SCALE_RANGE = (-1.0, 2.0)  # a ball joint: the tongs turn any way


def turn_about(world_R_tong: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Unwrapped turn (rad) of the tongs about the world ``axis`` since the
    first sample: the angle swept by a tong-frame vector perpendicular to the
    axis, projected onto the plane perpendicular to it."""
    plane = orthonormal_frame(axis)[:2]  # rows e1, e2
    tong_u = world_R_tong[0].T @ plane[0]  # the tong-frame vector that starts along e1
    u = rotate_rows(world_R_tong, tong_u) @ plane.T
    return unwrapped(np.arctan2(u[:, 1], u[:, 0]))


def measure(t: np.ndarray, door_angle: np.ndarray, world_R_tong: np.ndarray, axis: np.ndarray,
            settings) -> dict:
    """Lag (s), scale, bias (rad) and what is left (rad) of ``φ`` against
    ``θ``; all on the same rows ``t`` (s). ``departure_p95_rad``: the 95th
    percentile of ``|φ - θ|`` about its median, before any fit;
    ``door_turn_rad``: how far the door turns (2nd to 98th percentile of θ)."""
    phi = turn_about(world_R_tong, axis)
    theta = door_angle - door_angle[0]
    departure = phi - theta
    raw = percentile(np.abs(departure - median(departure)), 95)
    step = min(median(t[1:] - t[:-1]), LAG_STEP_S)  # θ is interpolated between rows
    reach = math.floor(min(settings.tracker_max_lag_s, 0.25 * (t[-1] - t[0])) / step)
    lags = step * np.arange(-reach, reach + 1)
    # Rows that every lag can use, so that all lags are judged on the same samples.
    common = (t >= t[0] + lags[-1]) & (t <= t[-1] + lags[0])
    low, high = percentiles(theta, (2, 98))
    door_turn = high - low
    if np.count_nonzero(common) < 10:
        return {"lag_s": None, "scale": None, "bias_rad": None, "residual_rad": None, "departure_p95_rad": raw,
                "door_turn_rad": door_turn}
    x = np.interp(t[common][None, :] - lags[:, None], t, theta)  # (lags, rows): θ(t - lag)
    y = phi[common]
    # Least squares of y on x at every lag from the moments: the residual's mean square is
    # var(y) - cov(x, y)² / var(x). (The door's turn, about a radian, against a residual of
    # milliradians: the difference keeps ten digits, the rms five or more.)
    count = len(y)
    x_mean, y_mean = x @ ones_vector(count) / count, float(y.sum()) / count
    variance = np.maximum(np.einsum("ij,ij->i", x, x) / count - x_mean**2, 1e-18)
    covariance = x @ y / count - x_mean * y_mean
    scale = covariance / variance
    bias = y_mean - scale * x_mean
    rms = np.sqrt(np.maximum(float(y @ y) / count - y_mean**2 - covariance * scale, 0.0))
    best = int(np.argmin(rms))
    return {"lag_s": float(lags[best]), "scale": float(scale[best]), "bias_rad": float(bias[best]),
            "residual_rad": float(rms[best]), "departure_p95_rad": raw, "door_turn_rad": door_turn}


def within_tolerance(measured: dict | None, settings) -> bool:
    """Whether the fitted scale is a tracker's error (within
    ``tracker_scale_tolerance`` of one), not a hand turning less than the door."""
    return (measured is not None and measured.get("scale") is not None
            and abs(measured["scale"] - 1.0) <= settings.tracker_scale_tolerance)


def corrected(world_R_tong: np.ndarray, door_angle: np.ndarray, axis: np.ndarray, scale: float) -> np.ndarray:
    """The orientations with the tracker's scale error taken out: each turned
    back about the hinge ``axis`` by ``(scale - 1)`` times the door's turn
    since the first row (``door_angle`` in rad, on the same rows)."""
    back = -(scale - 1.0) * (door_angle - door_angle[0])
    return rotations_about_axis(axis, back) @ world_R_tong


def turn_probabilities(measured: dict | None, settings) -> dict | None:
    """P(m | the tongs' turn), from the fitted scale ``s`` of the tongs' turn
    against the door's, or None where it says nothing (no orientation, the door
    turns less than ``hand_turn_min_deg``, or the tongs' turn is no scaled copy
    of the door's: residual above a quarter of the turn).

    Each interaction predicts ``s``: a rigid grasp (or a marker on the front)
    turns with the door up to the tracker's error, ``s`` uniform within
    ``tracker_scale_tolerance`` of one; a slipping hand turns much less than
    the door, uniform from ``-0.5`` (turning back a little) to the rigid
    range's lower edge; a ball joint lets the tongs turn any way, uniform over
    ``[-1, 2]``. Each uniform is blurred by the scale's own uncertainty (the
    fit's residual over the turn) and 0.02 for the edges' softness, and the
    likelihoods are normalised with equal priors.
    """
    if measured is None or measured.get("scale") is None:
        return None
    turn_rad = measured["door_turn_rad"]
    if turn_rad < math.radians(settings.hand_turn_min_deg) or measured["residual_rad"] > 0.25 * turn_rad:
        return None
    scale, tolerance = measured["scale"], settings.tracker_scale_tolerance
    sigma = float(np.hypot(measured["residual_rad"] / turn_rad, EDGE_SOFTNESS))
    ranges = {"rigid": (1.0 - tolerance, 1.0 + tolerance), "slip": (SLIP_SCALE_LOW, 1.0 - tolerance),
              "free": FREE_SCALE_RANGE}
    likelihood = {m: blurred_uniform(scale, *ranges[m], sigma) for m in ranges}
    total = sum(likelihood.values())
    if not total > 0:
        return None
    return {m: float(likelihood[m] / total) for m in ("rigid", "slip", "free")}
