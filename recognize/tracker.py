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

from recognize.rotations import orthonormal_basis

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
    reach = np.floor(settings.tracker_max_lag_s / step)
    lags = step * np.arange(-reach, reach + 1)
    best = None
    for lag in lags:
        inside = (t - lag >= t[0]) & (t - lag <= t[-1])
        if inside.sum() < 10:
            continue
        shifted = np.interp(t[inside] - lag, t, theta)
        design = np.column_stack([shifted, np.ones(inside.sum())])
        (scale, bias), *_ = np.linalg.lstsq(design, phi[inside], rcond=None)
        rms = float(np.sqrt(np.mean((phi[inside] - design @ [scale, bias]) ** 2)))
        if best is None or rms < best[3] - 1e-12:
            best = (float(lag), float(scale), float(bias), rms)
    if best is None:
        return {"lag_s": None, "scale": None, "bias_rad": None, "residual_rad": None, "departure_p95_rad": raw}
    lag, scale, bias, rms = best
    return {"lag_s": lag, "scale": scale, "bias_rad": bias, "residual_rad": rms, "departure_p95_rad": raw}


def scale_allowance(measured: dict, turn_rad: float, settings) -> float:
    """Orientation error (rad) that the tracker's scale error explains, or 0
    when the scale is too far from one to be a tracker's error."""
    scale = measured.get("scale")
    if scale is None or abs(scale - 1.0) > settings.tracker_scale_tolerance:
        return 0.0
    return abs(scale - 1.0) * turn_rad
