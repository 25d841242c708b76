"""The engaged part of a demonstration: where the tongs held the mechanism.

Real recordings start before the tongs close on the handle and end after they
let go (the approach and the release). Those parts follow no constraint, so
fitting, selection and replay use only the engaged part. It is found

- ``"grip"``: from the pads' grip force where there are pads: the longest
  stretch where the squeeze exceeds what an open pair of tongs reads (the
  grip-force noise) and a fraction of the demonstration's typical squeeze;
- ``"motion"``: otherwise from the motion itself: the approach and release
  leave the constraint, the engaged part follows one. The longest stretch of
  the smoothed path that stays on the best robust fit of a line or an arc
  (or, when neither holds half the recording, a plane), fitted again on that
  stretch. An approach along the tongs' axis onto a drawer runs along the
  drawer's own line, and one onto a door along the door's tangent, so the
  path alone cannot see where it ends; the hand can: it stops while the tongs
  close. So a short stroke (``engaged_stroke_min_m`` to ``engaged_stroke_max_m``
  of net travel) that ends in a pause (speed below ``engaged_pause_fraction``
  of the demonstration's 90th-percentile speed) before the main motion is an
  approach, and one that starts from the last pause after it is a release;
- ``"given"``: set by the caller (``slipkit recognize --engaged START END``);
- ``"whole"``: the motion method found nothing off the constraint, or the
  recording is too short to trim.

Decisions where the paper is silent (it assumes "an identified section of a
demonstration", §IV): a stretch may hold short interruptions (dropouts, a
marker glitch, a wobble peak) of up to ``engaged_gap_s``; the level a sample
must stay within is ``engaged_sigmas`` robust standard deviations of the fit's
residuals, never less than the position error level r_SE, so wobble and
tolerance do not end the engaged part.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from recognize import base_tests, fitting, order_statistics
from recognize.column_statistics import column_percentiles
from recognize.exceptions import RecognizeError
from recognize.robust import robust_scale
from slipkit.core.rotations import row_norms

METHODS = ("grip", "motion", "given", "whole")


@dataclass(frozen=True)
class Engaged:
    """An interval of the recording's time (s) and how it was found."""

    t_start: float
    t_end: float
    method: str

    def rows(self, t: np.ndarray) -> np.ndarray:
        """Boolean mask of the samples at times ``t`` inside the interval."""
        return (t >= self.t_start) & (t <= self.t_end)

    def to_dict(self) -> dict:
        return {"t_start": float(self.t_start), "t_end": float(self.t_end), "method": self.method}


def check_interval(start_s: float, end_s: float, where: str = "") -> None:
    """A one-line error unless ``start_s`` < ``end_s`` are finite times (s)."""
    if not (np.isfinite(start_s) and np.isfinite(end_s)):
        raise RecognizeError(f"{where}--engaged {start_s:g} {end_s:g}: START and END must be finite times (s)",
                             key="--engaged")
    if not start_s < end_s:
        raise RecognizeError(f"{where}--engaged: START must be less than END, got {start_s} and {end_s}",
                             key="--engaged")


def given(t: np.ndarray, start_s: float, end_s: float, name: str) -> Engaged:
    """A caller's interval, checked against the recording ``name``."""
    check_interval(start_s, end_s, f"{name}: ")
    inside = (t >= start_s) & (t <= end_s)
    if np.count_nonzero(inside) < 10:
        raise RecognizeError(f"{name}: --engaged {start_s} {end_s}: fewer than 10 samples lie in it "
                             f"(the recording runs from {t[0]:g} to {t[-1]:g} s)")
    return Engaged(float(start_s), float(end_s), "given")


def longest_run(t: np.ndarray, inside: np.ndarray, gap_s: float) -> tuple[int, int] | None:
    """First and last index of the longest-lasting run of ``inside`` samples,
    where interruptions shorter than ``gap_s`` do not end a run."""
    rows = inside.nonzero()[0]
    if rows.size == 0:
        return None
    times = t[rows]
    breaks = (times[1:] - times[:-1] > gap_s).nonzero()[0]
    if breaks.size == 0:  # one run (numpy's wrappers of diff and concatenate cost more than the rest)
        return int(rows[0]), int(rows[-1])
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks, [rows.size - 1]])
    k = int(np.argmax(t[rows[ends]] - t[rows[starts]]))
    return int(rows[starts[k]]), int(rows[ends[k]])


def from_grip(t: np.ndarray, grip_force_N: np.ndarray, grip_noise_N: float, settings) -> Engaged | None:
    """The longest stretch gripped, or None when the pads never squeeze."""
    valid = np.isfinite(grip_force_N)
    if np.count_nonzero(valid) < 10:
        return None
    typical = order_statistics.percentile(grip_force_N[valid], 75)
    level = max(settings.engaged_grip_fraction * typical, settings.engaged_grip_sigmas * grip_noise_N,
                settings.engaged_min_grip_N)
    run = longest_run(t, valid & (grip_force_N > level), settings.engaged_gap_s)
    if run is None or run[1] - run[0] < 9:
        return None
    return Engaged(float(t[run[0]]), float(t[run[1]]), "grip")


def _on_path_run(t, r, weights, fit, level_m, settings):
    """Run of samples within the level of ``fit``'s robust refit, twice: the
    second fit uses only the first run, so approach and release cannot pull it."""
    floor = max(0.2 * level_m, 1e-5)
    run = (0, len(t) - 1)
    for _ in range(2):
        w = np.zeros(len(t))
        w[run[0]:run[1] + 1] = weights[run[0]:run[1] + 1]
        if w.sum() < 5:
            return None
        part, fit_weights, _ = fit(r, w, floor, settings.irls_iterations)
        residual = row_norms(part.closest_point(r) - r)
        scale = robust_scale(residual[fit_weights > 0], floor)
        within = residual <= max(settings.engaged_sigmas * scale, level_m)
        run = longest_run(t, within & (weights > 0), settings.engaged_gap_s)
        if run is None:
            return None
    return run


def from_motion(t: np.ndarray, r: np.ndarray, valid: np.ndarray, level_m: float, settings) -> Engaged:
    """The stretch that follows one constraint (see the module docstring).

    ``t``, ``r``: the smoothed evaluation rows (s, m); ``level_m``: r_SE.
    """
    weights = valid.astype(float)
    r = np.where(valid[:, None], r, 0.0)
    duration = t[-1] - t[0]
    best = None
    for fit in (fitting.fit_line, fitting.fit_arc):
        run = _on_path_run(t, r, weights, fit, level_m, settings)
        if run is not None and (best is None or t[run[1]] - t[run[0]] > t[best[1]] - t[best[0]]):
            best = run
    plane = _on_path_run(t, r, weights, fitting.fit_plane, level_m, settings) or (0, len(t) - 1)
    if best is None or t[best[1]] - t[best[0]] < 0.5 * duration or (
            t[plane[1]] - t[plane[0]] > t[best[1]] - t[best[0]] + settings.engaged_gap_s
            and _needs_plane(r[plane[0]:plane[1] + 1], valid[plane[0]:plane[1] + 1], settings)):
        best = plane
    first, last = np.flatnonzero(valid)[[0, -1]]
    best = _without_strokes(t, r, valid, best, (best[0] > first, best[1] < last), settings)
    if best[0] <= first and best[1] >= last:
        return Engaged(float(t[0]), float(t[-1]), "whole")
    return Engaged(float(t[best[0]]), float(t[best[1]]), "motion")


def _needs_plane(r, valid, settings) -> bool:
    """Whether the path ``r`` uses a plane's second dimension (``recognize.base_tests``):
    then the plane's longer run is a planar task's, not a 1-DoF one's with its approach."""
    r = r[valid]
    if len(r) < 10:
        return False
    weights = np.ones(len(r))
    fits = [fit(r, weights, 1e-5, settings.irls_iterations)[0] for fit in (fitting.fit_line, fitting.fit_arc)]
    plane = fitting.fit_plane(r, weights, 1e-5, settings.irls_iterations)[0]
    extent = float(np.linalg.norm(np.subtract(*column_percentiles(r, [99, 1]))))
    test = base_tests.planar_test([part.closest_point(r) - r for part in fits], (r - plane.origin) @ plane.normal,
                                  plane.normal, 0.0, extent, settings)
    return test["score"] > 0


def _stroke_end(t, r, valid, order, trimmed, settings):
    """Walking ``order`` (row indices from one end inwards): the index where a
    pause begins after a short stroke from that end, or None. ``trimmed``: the
    path test already cut this end, so what is left of the approach may be
    shorter than ``engaged_stroke_min_m``."""
    rows = order[valid[order]]
    if rows.size < 4:
        return None
    step = np.linalg.norm(np.diff(r[rows], axis=0), axis=1) / np.abs(np.diff(t[rows]))
    slow = np.concatenate([step < settings.engaged_pause_fraction * order_statistics.percentile(step, 90), [False]])
    travel = np.linalg.norm(r[rows] - r[rows[0]], axis=1)
    moved = False
    for k in range(1, rows.size):
        if travel[k] > settings.engaged_stroke_max_m:
            return None
        moved |= trimmed or travel[k] >= settings.engaged_stroke_min_m
        if moved and slow[k]:
            pause = np.flatnonzero(~slow[k:])
            length = pause[0] if pause.size else rows.size - k
            if abs(t[rows[min(k + length, rows.size - 1)]] - t[rows[k]]) >= settings.engaged_pause_min_s:
                # The stroke's own deceleration ends where the hand is stiller still.
                stiller = np.flatnonzero(step[k:k + length] < 0.5 * settings.engaged_pause_fraction
                                         * order_statistics.percentile(step, 90))
                k += int(stiller[0]) if stiller.size else 0
                # An approach is followed by more motion than itself; a small door's
                # whole swing ending in the final rest is not an approach.
                rest_of_motion = np.linalg.norm(r[rows[k:]] - r[rows[k]], axis=1).max()
                return int(rows[k]) if rest_of_motion > travel[k] else None
    return None


def _without_strokes(t, r, valid, run, trimmed, settings):
    """``run`` with an approach stroke at its start and a release stroke at its
    end cut off (see the module docstring); ``trimmed``: (start, end) already cut."""
    inside = np.arange(run[0], run[1] + 1)
    start = _stroke_end(t, r, valid, inside, trimmed[0], settings)
    end = _stroke_end(t, r, valid, inside[::-1], trimmed[1], settings)
    start = run[0] if start is None else start
    end = run[1] if end is None or end <= start else end
    if t[end] - t[start] < 0.5 * (t[run[1]] - t[run[0]]):  # strokes are the short ends of a demonstration
        return run
    return start, end
