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

The recognizer then aligns the orientation stream by ``lag`` before it weighs
rigid, slip and free, and, when the scale is within
``tracker_scale_tolerance`` of one (a tracker's error, not a hand turning less
than the door), widens the orientation error level by what that scale error
makes of the tongs' turn. A scale further from one is left to the interaction
models: it is what slip looks like.

Units: s, rad. Frames: world.
"""

from __future__ import annotations

import numpy as np

from slipkit.core.rotations import orthonormal_basis

LAG_STEP_S = 0.005


def turn_about(world_R_tong: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Unwrapped turn (rad) of the tongs about the world ``axis`` since the
    first sample: the angle swept by a tong-frame vector perpendicular to the
    axis, projected onto the plane perpendicular to it."""
    e1, e2 = orthonormal_basis(axis)
    tong_u = world_R_tong[0].T @ e1  # the tong-frame vector that starts along e1
    u = world_R_tong @ tong_u
    return np.unwrap(np.arctan2(u @ e2, u @ e1))


def measure(t: np.ndarray, door_angle: np.ndarray, world_R_tong: np.ndarray, axis: np.ndarray,
            settings) -> dict:
    """Lag (s), scale, bias (rad) and what is left (rad) of ``φ`` against
    ``θ``; all on the same rows ``t`` (s). ``departure_p95_rad``: the 95th
    percentile of ``|φ - θ|`` about its median, before any fit."""
    phi = turn_about(world_R_tong, axis)
    theta = door_angle - door_angle[0]
    departure = phi - theta
    raw = float(np.percentile(np.abs(departure - np.median(departure)), 95))
    step = min(float(np.median(np.diff(t))), LAG_STEP_S)  # θ is interpolated between rows
    reach = np.floor(min(settings.tracker_max_lag_s, 0.25 * (t[-1] - t[0])) / step)
    lags = step * np.arange(-reach, reach + 1)
    # Rows that every lag can use, so that all lags are judged on the same samples.
    common = (t >= t[0] + lags[-1]) & (t <= t[-1] + lags[0])
    if common.sum() < 10:
        return {"lag_s": None, "scale": None, "bias_rad": None, "residual_rad": None, "departure_p95_rad": raw}
    x = np.interp(t[common][None, :] - lags[:, None], t, theta)  # (lags, rows): θ(t - lag)
    y = phi[common]
    x_mean, y_mean = x.mean(axis=1), y.mean()
    variance = np.maximum(((x - x_mean[:, None]) ** 2).mean(axis=1), 1e-18)
    scale = ((x - x_mean[:, None]) * (y - y_mean)).mean(axis=1) / variance
    bias = y_mean - scale * x_mean
    rms = np.sqrt((((y[None, :] - scale[:, None] * x - bias[:, None])) ** 2).mean(axis=1))
    best = int(np.argmin(rms))
    return {"lag_s": float(lags[best]), "scale": float(scale[best]), "bias_rad": float(bias[best]),
            "residual_rad": float(rms[best]), "departure_p95_rad": raw}


def scale_allowance(measured: dict, turn_rad: float, settings) -> float:
    """Orientation error (rad) that the tracker's scale error explains, or 0
    when the scale is too far from one to be a tracker's error."""
    scale = measured.get("scale")
    if scale is None or abs(scale - 1.0) > settings.tracker_scale_tolerance:
        return 0.0
    return abs(scale - 1.0) * turn_rad
