"""Where along a path the planner takes its QP steps, and the joint path between them.

A QP step costs the same whether the tool moves 1 mm or 2 cm, and its error
grows with how far the tool moves in it, not with time. So knots are spaced
by task progress rather than by time: the progress from sample k to k+1 is

    |p_{k+1} - p_k| / length  +  turn(R_k, R_{k+1}) / angle  +  (t_{k+1} - t_k) / period

(tool travel, the handle's turn when the hand must turn with it, and time so
that a pause still gets a knot now and then), and a knot falls wherever the
running total crosses a whole number. A minimum-jerk door opening then gets
few knots where it starts and stops and many where it moves fast.

Between knots the joint path is interpolated against that progress, with
PCHIP (monotone cubic, no overshoot: joint limits that hold at the knots hold
between them).
"""

from __future__ import annotations

import numpy as np


def progress(positions: np.ndarray, dt: np.ndarray, length_m: float, period_s: float,
             rotations: np.ndarray | None = None, angle_rad: float = 1.0) -> np.ndarray:
    """Cumulative progress at each sample (N,), from 0, strictly increasing.

    ``positions`` (N, 3) m; ``dt`` (N-1,) s; ``rotations`` (N, 3, 3) the
    orientation the hand must follow (None: orientation does not count).
    """
    step = np.linalg.norm(np.diff(positions, axis=0), axis=1) / length_m + dt / period_s
    if rotations is not None:
        trace = np.einsum("nij,nij->n", rotations[:-1], rotations[1:])
        step = step + np.arccos(np.clip((trace - 1.0) / 2.0, -1.0, 1.0)) / angle_rad
    return np.r_[0.0, np.cumsum(step)]


def knot_indices(x: np.ndarray, spacing: float = 1.0) -> np.ndarray:
    """Samples where the progress ``x`` crosses a multiple of ``spacing``; first and last included."""
    crossings = np.searchsorted(x, np.arange(0.0, x[-1], spacing))
    return np.unique(np.r_[0, crossings, len(x) - 1])


def refine(knots: np.ndarray, x: np.ndarray, bad: np.ndarray, factor: int = 3) -> np.ndarray:
    """``knots`` with the intervals that hold a ``bad`` sample split ``factor`` times finer.

    An interval is the samples after one knot up to and including the next.
    """
    interval = np.searchsorted(knots, bad)  # knot index at or after each bad sample
    added = []
    for i in np.unique(np.clip(interval, 1, len(knots) - 1)):
        low, high = knots[i - 1], knots[i]
        if high - low < 2:
            continue
        marks = np.linspace(x[low], x[high], factor + 1)[1:-1]
        added.append(np.searchsorted(x, marks))
    if not added:
        return knots
    return np.unique(np.r_[knots, np.concatenate(added)])


def interpolate(x: np.ndarray, knots: np.ndarray, Q_knots: np.ndarray) -> np.ndarray:
    """Joint rows at every sample (N, n) from rows at ``knots``, PCHIP in progress ``x``."""
    from scipy.interpolate import PchipInterpolator

    if len(knots) == len(x):
        return Q_knots
    return PchipInterpolator(x[knots], Q_knots, axis=0)(x)
