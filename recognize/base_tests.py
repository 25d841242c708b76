"""Choosing the base articulation by two tests on the recording's own noise.

The paper picks the base with the fewest samples whose residual exceeds the
error level (§IV-A). On real recordings that count fails both ways: a 7 mm
sagitta under 2.5 mm of noise never exceeds a threshold set above the noise,
so a small door's arc reads as a line, and a slow wobble of the hand (hinge
play, compliance: not white noise) exceeds it for seconds at a time, so a
line or an arc that lies in a plane reads as planar. Here the base is chosen
by asking of each more general model whether the demonstration *needs* it:

1. Line against arc (both 1 DoF): an F-test of the arc's reduction of the
   squared distances against what the arc leaves, with the residuals' own
   serial correlation counted (a slow wobble is few independent samples, not
   many). The arc wins when the line is rejected at ``arc_test_alpha`` and
   the arc sweeps at least ``arc_min_turn_deg`` over the demonstration: a
   statistically real curvature that turns a few degrees is a drawer's
   slightly bent rail or a hand's bow, not a hinge (a 46 cm drawer pull on a
   rail of 5 m radius has a 5 mm sagitta, as much as a small door's).
2. The 1-DoF paths against the plane: planar wins only when the motion uses
   the plane's second dimension beyond what wobble and tolerance explain:
   the in-plane distance from the line and from the arc (90th percentile;
   the smaller of the two) must exceed ``planar_width_ratio`` times the
   distance off the plane (90th percentile: the same wobble, seen across the
   plane) and ``planar_width_fraction`` of the motion's extent. A percentile
   of the distances, not a count of samples above one threshold; what is
   left of an approach after the engaged part is cut stays within a few
   deviations of the path (``recognize.engaged``), so it cannot decide either.
   (Not the median: a figure eight crosses its own best line half the time.)

Each test's score is ``log10(statistic / threshold)``: positive when the more
general model wins. The base margin (``confidence.base_margin`` of the
result) is the smallest absolute score among the tests that decided, so 0.3
means the deciding statistic lay a factor of two from its threshold; the base
runner-up is the model on the other side of that test.

Decisions where the paper is vague: residual vectors (closest point minus
measured point, m) on the evaluation rows that either 1-DoF fit keeps
(nonzero IRLS weight): the arc's rows alone would favour the line wherever
the arc fit fails, the line's alone would hide an arc's curved ends.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import f as fisher

SCORE_FLOOR = -3.0  # a test that is not close at all scores this, not -inf
WIDTH_PERCENTILE = 90


@dataclass(frozen=True)
class BaseDecision:
    base: str
    runner_up: str
    margin: float  # log10 distance of the deciding statistic from its threshold
    statistics: dict  # what the tests measured, for the result's evidence


def _serial_correlation(e: np.ndarray) -> float:
    """Lag-one correlation of residual vectors ``(N, 3)``, in [0, 0.98]."""
    power = float(np.sum(e * e))
    if power <= 0 or len(e) < 3:
        return 0.0
    return float(np.clip(np.sum(e[1:] * e[:-1]) / power, 0.0, 0.98))


def arc_test(e_line: np.ndarray, e_arc: np.ndarray, turn_rad: float, settings) -> dict:
    """F-test of arc (6 parameters) against line (4) on residual vectors, and
    the arc's swept angle ``turn_rad``."""
    n = len(e_arc)
    rss_line, rss_arc = float(np.sum(e_line**2)), float(np.sum(e_arc**2))
    rho = _serial_correlation(e_arc)
    inflation = (1.0 + rho) / (1.0 - rho)  # variance of a mean of AR(1) samples, relative to white
    independent = n / inflation
    dof = max(2.0 * independent - 6.0, 2.0)  # two residual components per sample, six parameters
    variance = max(rss_arc / max(2.0 * n - 6.0, 1.0), 1e-18)
    statistic = 0.5 * (rss_line - rss_arc) / (variance * inflation)
    critical = float(fisher.ppf(1.0 - settings.arc_test_alpha, 2, dof))
    score = np.log10(statistic / critical) if statistic > 0 else SCORE_FLOOR
    minimum = np.radians(settings.arc_min_turn_deg)
    if minimum > 0:
        score = min(score, np.log10(turn_rad / minimum) if turn_rad > 0 else SCORE_FLOOR)
    return {"F": statistic, "F_critical": critical, "independent_samples": independent,
            "turn_deg": float(np.degrees(turn_rad)), "score": float(max(score, SCORE_FLOOR))}


def planar_test(e_paths: list, off_plane_m: np.ndarray, normal: np.ndarray, noise_m: float,
                extent_m: float, settings) -> dict:
    """Whether the motion uses the plane's second dimension beyond each 1-DoF
    path's residual vectors ``e_paths`` (see the module docstring)."""
    width = min(float(np.percentile(np.linalg.norm(e - np.outer(e @ normal, normal), axis=1), WIDTH_PERCENTILE))
                for e in e_paths)
    wobble = max(float(np.percentile(np.abs(off_plane_m), WIDTH_PERCENTILE)), noise_m, 1e-6)
    needed = max(settings.planar_width_ratio * wobble, settings.planar_width_fraction * extent_m)
    score = np.log10(width / needed) if width > 0 else SCORE_FLOOR
    return {"width_m": width, "off_plane_m": wobble, "needed_m": needed, "score": float(max(score, SCORE_FLOOR))}


def decide(r: np.ndarray, parts: dict, weights: dict, noise_m: float, extent_m: float, settings) -> BaseDecision:
    """The base of the engaged path ``r`` ``(N, 3)`` (valid rows only) from the
    fitted ``parts`` and IRLS ``weights`` of each base."""
    rows = (weights["prismatic"] > 0) | (weights["axial"] > 0)
    if rows.sum() < 8:
        rows = np.ones(len(r), dtype=bool)
    e = {b: parts[b].closest_point(r) - r for b in ("prismatic", "axial")}
    angles = np.unwrap(parts["axial"].coordinate(r[rows]))
    turn = float(np.subtract(*np.percentile(angles, [98, 2])))
    arc = arc_test(e["prismatic"][rows], e["axial"][rows], turn, settings)
    path = "axial" if arc["score"] > 0 else "prismatic"
    plane = parts["planar"]
    on_plane = weights["planar"] > 0
    if on_plane.sum() < 8:
        on_plane = np.ones(len(r), dtype=bool)
    planar = planar_test([e["prismatic"][on_plane], e["axial"][on_plane]], (r[on_plane] - plane.origin) @ plane.normal,
                         plane.normal, noise_m, extent_m, settings)
    statistics = {"line_vs_arc": arc, "path_vs_plane": planar}
    if planar["score"] > 0:
        return BaseDecision("planar", path, planar["score"], statistics)
    other = "prismatic" if path == "axial" else "axial"
    if abs(arc["score"]) <= abs(planar["score"]):
        return BaseDecision(path, other, abs(arc["score"]), statistics)
    return BaseDecision(path, "planar", abs(planar["score"]), statistics)
