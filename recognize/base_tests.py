"""Choosing the base articulation by two tests on the recording's own noise.

The paper picks the base with the fewest samples whose residual exceeds the
error level (§IV-A). On real recordings that count fails both ways: a 7 mm
sagitta under 2.5 mm of noise never exceeds a threshold set above the noise,
so a small door's arc reads as a line, and a slow wobble of the hand (hinge
play, compliance: not white noise) exceeds it for seconds at a time, so a
line or an arc that lies in a plane reads as planar. Here the base is chosen
by asking of each more general model whether the demonstration *needs* it:

1. Line against arc (both 1 DoF). The arc wins when three things hold:
   its reduction of the squared distances on the raw samples rejects the
   line at ``arc_test_alpha`` in an F-test against the recording's white
   noise (third differences, ``recognize.noise``): a 7 mm sagitta under
   2.5 mm of noise passes on a few dozen samples; its sagitta over the
   demonstrated span exceeds ``arc_sagitta_ratio`` times the slow part of
   the arc's residual (wobble, play: what the residual holds beyond white
   noise), since a slow wobble bends a line by about its own size and an F
   -test that counts wobble as white noise would call every wobbly drawer a
   door; and it sweeps at least ``arc_min_turn_deg``: a statistically real
   curvature that turns a few degrees is a drawer's slightly bent rail or a
   hand's bow, not a hinge (a 46 cm pull on a rail of 5 m radius has a 5 mm
   sagitta, as much as a small door's).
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


def arc_test(e_line: np.ndarray, e_arc: np.ndarray, noise_m: float, radius_m: float, turn_rad: float,
             settings) -> dict:
    """The three conditions for the arc (see the module docstring) on raw
    residual vectors ``(N, 3)`` (m) of line and arc, the white noise per axis
    ``noise_m``, the arc's radius and swept angle."""
    n = len(e_arc)
    rss_line, rss_arc = float(np.sum(e_line**2)), float(np.sum(e_arc**2))
    white = max(noise_m, 1e-6) ** 2
    statistic = 0.5 * (rss_line - rss_arc) / white  # two extra parameters
    critical = float(fisher.ppf(1.0 - settings.arc_test_alpha, 2, max(2 * n - 6, 1)))
    scores = [np.log10(statistic / critical) if statistic > 0 else SCORE_FLOOR]
    slow = float(np.sqrt(max(rss_arc / max(2 * n, 1) - white, 0.0)))  # per residual component
    sagitta = radius_m * (1.0 - np.cos(0.5 * min(turn_rad, np.pi)))
    if slow > 0:
        scores.append(np.log10(sagitta / (settings.arc_sagitta_ratio * slow)) if sagitta > 0 else SCORE_FLOOR)
    minimum = np.radians(settings.arc_min_turn_deg)
    if minimum > 0:
        scores.append(np.log10(turn_rad / minimum) if turn_rad > 0 else SCORE_FLOOR)
    return {"F": statistic, "F_critical": critical, "sagitta_m": float(sagitta), "slow_residual_m": slow,
            "turn_deg": float(np.degrees(turn_rad)), "score": float(max(min(scores), SCORE_FLOOR))}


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


def decide(r: np.ndarray, r_raw: np.ndarray, parts: dict, weights: dict, noise_m: float, raw_noise_m: float,
           extent_m: float, settings) -> BaseDecision:
    """The base of the engaged path from its smoothed evaluation rows ``r``
    ``(N, 3)`` (valid rows only; the fitted ``parts`` and IRLS ``weights`` of
    each base are theirs), its raw positions ``r_raw`` (valid, no glitches)
    and the white noise per axis of each (m)."""
    rows = (weights["prismatic"] > 0) | (weights["axial"] > 0)
    if rows.sum() < 8:
        rows = np.ones(len(r), dtype=bool)
    arc_part = parts["axial"]
    angles = np.unwrap(arc_part.coordinate(r[rows]))
    turn = float(np.subtract(*np.percentile(angles, [98, 2])))
    e_raw = {b: parts[b].closest_point(r_raw) - r_raw for b in ("prismatic", "axial")}
    arc = arc_test(e_raw["prismatic"], e_raw["axial"], raw_noise_m, arc_part.radius, turn, settings)
    path = "axial" if arc["score"] > 0 else "prismatic"
    e = {b: parts[b].closest_point(r) - r for b in ("prismatic", "axial")}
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
