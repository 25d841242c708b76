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
   door (where the recording has orientation, tongs that turn with the arc,
   ``hand_score``, stand in for the sagitta: a door turns the hand, a
   drawer does not, and the hand's turn shows an 8 deg door whose sagitta
   is lost in the wobble); and its radius is a hinge's, at most
   ``hinge_max_radius_m``: a statistically real curvature of a few metres'
   radius is a drawer's bent rail or a hand's bow, not a hinge (a 46 cm pull
   on a rail of 5 m radius has a 5 mm sagitta, as much as a small door's,
   but a door's centre lies within its width of the handle). A radius, not
   an angle, because a door opened 8 deg and a rail bent 6 deg turn alike.
   The arc compared is the best of several fits, never worse than the line
   (``recognize.nesting``), so a failed arc fit cannot pass for a line.
   And a hinge has one fixed centre, so its curvature is the same all along
   the path: an arc that two straight strokes with a break between them fit
   ``arc_kink_ratio`` times better (in squared distance) is a stroke onto the
   handle at an angle followed by a straight pull, a drawer's engaged part
   with what is left of the approach, not a door.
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

import functools
from dataclasses import dataclass

import numpy as np

from recognize.order_statistics import percentile, percentiles
from slipkit.core import small_linalg
from slipkit.core.rotations import ones_vector, row_norms, unwrapped
from slipkit.core.small_linalg import einsum

TESTS = ("significance", "shape", "hinge", "kink", "plane")  # the statistics a base margin can come from
SCORE_FLOOR = -3.0  # a test that is not close at all scores this, not -inf
WIDTH_PERCENTILE = 90


def f_quantile_two(d2: int, p: float) -> float:
    """The ``p`` quantile of Fisher's F with 2 and ``d2`` degrees of freedom.

    With two numerator degrees of freedom the CDF has the closed form
    ``1 - (1 + 2x/d2)^(-d2/2)``, so the quantile is ``d2/2 (alpha^(-2/d2) - 1)``
    with ``alpha = 1 - p``: the same number as ``scipy.special.fdtri(2, d2, p)``,
    without the quarter second that importing ``scipy.special`` costs every
    ``slipkit recognize`` process.
    """
    alpha = 1.0 - p
    return 0.5 * d2 * (alpha ** (-2.0 / d2) - 1.0)


@dataclass(frozen=True)
class BaseDecision:
    base: str
    runner_up: str
    margin: float  # log10 distance of the deciding statistic from its threshold
    statistics: dict  # what the tests measured, for the result's evidence
    test: str = "significance"  # which statistic decided: one of TESTS


def arc_test(e_line: np.ndarray, e_arc: np.ndarray, noise_m: float, arc: tuple[float, float], settings,
             hand: dict | None = None, path: tuple | None = None) -> dict:
    """The conditions for the arc (see the module docstring) on raw residual
    vectors ``(N, 3)`` (m) of line and arc, the white noise per axis
    ``noise_m``, ``arc`` = (the arc's radius, its swept angle), ``hand``: the
    tongs' turn against the angle of the door that tongs and door as one body
    imply (``recognize.tracker.measure``, with that door's ``radius_m``) or
    None, and ``path`` = (the raw positions, the line's direction) for the
    two-stroke check and the hinge exclusion."""
    radius_m, turn_rad = arc
    r_raw, line_direction = path if path is not None else (None, None)
    n = len(e_arc)
    rss_line, rss_arc = float(np.sum(e_line**2)), float(np.sum(e_arc**2))
    white = max(noise_m, 1e-6) ** 2
    statistic = 0.5 * (rss_line - rss_arc) / white  # two extra parameters
    critical = f_quantile_two(max(2 * n - 6, 1), 1.0 - settings.arc_test_alpha)
    significance = np.log10(statistic / critical) if statistic > 0 else SCORE_FLOOR
    slow = float(np.sqrt(max(rss_arc / max(2 * n, 1) - white, 0.0)))  # per residual component
    sagitta = radius_m * (1.0 - np.cos(0.5 * min(turn_rad, np.pi)))
    shape = np.inf
    if slow > 0:
        shape = np.log10(sagitta / (settings.arc_sagitta_ratio * slow)) if sagitta > 0 else SCORE_FLOOR
    turned = hand_score(hand, settings)
    kink = np.inf
    travel = r_raw @ line_direction if r_raw is not None else None  # along the line: the strokes' order, the chord
    if r_raw is not None:  # an arc that two straight strokes fit far better is an approach and a pull
        kink = np.log10(settings.arc_kink_ratio * (two_lines_rss(r_raw, line_direction, travel) + 1e-12)
                        / max(rss_arc, 1e-12))
    if turned is not None:
        shape = max(shape, turned)
    if turned is not None and turned > 0:  # the tongs turned with a door: its radius is the one they imply
        radius_m = hand["radius_m"]
    hinge = np.log10(settings.hinge_max_radius_m / max(radius_m, 1e-9))
    exclusion = hinge_exclusion(r_raw, line_direction, n, white, slow, critical, settings, travel)
    scores = {"significance": significance, "shape": shape, "hinge": hinge, "kink": kink}
    binding = min(scores, key=scores.get)  # the condition nearest to failing (or failing most)
    return {"F": statistic, "F_critical": critical, "sagitta_m": float(sagitta), "slow_residual_m": slow,
            "turn_deg": float(np.degrees(turn_rad)), "radius_m": float(radius_m), "hinge_score": float(hinge),
            "hand_score": turned, "kink_score": float(min(kink, 3.0)), "deciding": binding,
            "hinge_exclusion": exclusion,
            "score": float(max(scores[binding], SCORE_FLOOR))}


def hinge_exclusion(r_raw, line_direction, n: int, white: float, slow: float, critical: float,
                    settings, travel=None) -> float | None:
    """How surely a line answer excludes a door: log10 of how far the widest
    hinge (``hinge_max_radius_m``) over the path's chord would have passed both
    position tests (its sagitta ``chord^2 / 8R`` against the slow residual,
    and the F statistic it would have made: the best line leaves
    ``4/45 sagitta^2`` of mean square of a shallow arc's bow). Negative: even
    the widest door would have hidden in the noise, so the line wins only as
    the simpler model. None without the raw positions; ``travel``: ``r_raw @
    line_direction`` when computed already."""
    if r_raw is None or len(r_raw) < 3:
        return None
    travel = r_raw @ line_direction if travel is None else travel
    chord = float(np.subtract(*percentiles(travel, [98, 2])))
    sagitta = chord**2 / (8.0 * settings.hinge_max_radius_m)
    expected_f = 0.5 * n * (4.0 / 45.0) * sagitta**2 / white
    scores = [np.log10(max(expected_f, 1e-12) / critical)]
    if slow > 0:
        scores.append(np.log10(max(sagitta, 1e-12) / (settings.arc_sagitta_ratio * slow)))
    return float(max(min(scores), SCORE_FLOOR))


def hand_score(hand: dict | None, settings) -> float | None:
    """log10 of how well the tongs turn with the arc: the tracker tolerance
    over the distance of the fitted scale from one; None when the recording
    has no orientation or the arc turns too little (``hand_turn_min_deg``) or
    the tongs' turn is no scaled copy of the arc's (residual above a quarter
    of the turn) for the comparison to say anything."""
    if hand is None or hand.get("scale") is None:
        return None
    turn_rad = hand["door_turn_rad"]
    if turn_rad < np.radians(settings.hand_turn_min_deg) or hand["residual_rad"] > 0.25 * turn_rad:
        return None
    distance = max(abs(hand["scale"] - 1.0), 1e-3)
    return float(np.log10(max(settings.tracker_scale_tolerance, 1e-3) / distance))


@functools.lru_cache(maxsize=64)
def _breaks(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``two_lines_rss``'s breaks for ``n`` points (1 <= breaks < n, increasing), the
    starts of the segments between them and the count of points before each break,
    then after it, ``(2k, 1, 1)`` (read-only: shared by every recording of ``n`` rows)."""
    breaks = np.linspace(0.1 * n, 0.9 * n, 17).astype(int)  # increasing: each once (np.unique imports numpy.ma)
    breaks = breaks[np.concatenate(([True], breaks[1:] != breaks[:-1]))]
    before = breaks.astype(float)
    arrays = (breaks, np.concatenate([[0], breaks]), np.concatenate([before, n - before])[:, None, None])
    for array in arrays:
        array.flags.writeable = False
    return arrays


def two_lines_rss(r: np.ndarray, direction: np.ndarray, travel=None) -> float:
    """Least squared distances (m^2) of ``r`` ``(N, 3)`` from two lines, one
    through the points before a break and one through those after, the break
    at the best of the 10 %-90 % quantiles of travel along ``direction``
    (``travel``: ``r @ direction`` when computed already)."""
    n = len(r)
    if n < 10:
        return np.inf
    # (np.take and a product with ones: numpy's fancy indexing and mean cost several times more here)
    r = np.take(r, np.argsort(r @ direction if travel is None else travel), axis=0)
    r = r - ones_vector(n) @ r / n
    # Sums of the rows before each break: segment sums up to each break, accumulated.
    breaks, starts, c = _breaks(n)
    first = np.cumsum(np.add.reduceat(r, starts, axis=0), axis=0)  # (k + 1, 3): [0, b_1), ..., [0, n)
    second = np.cumsum(np.add.reduceat(einsum("ni,nj->nij", r, r).reshape(n, 9), starts, axis=0), axis=0)
    # Before each break (k of them), then after it: totals less the part before.
    f = np.concatenate([first[:-1], first[-1] - first[:-1]])[:, :, None]
    s = np.concatenate([second[:-1], second[-1] - second[:-1]]).reshape(-1, 3, 3)
    values = small_linalg.eigvalsh(s - f @ np.swapaxes(f, -1, -2) / c)
    rss = values[:, 0] + values[:, 1]  # the two smallest: the spread across each line
    k = len(breaks)
    return float(max((rss[:k] + rss[k:]).min(), 0.0))


def planar_test(e_paths: list, off_plane_m: np.ndarray, normal: np.ndarray, noise_m: float,
                extent_m: float, settings) -> dict:
    """Whether the motion uses the plane's second dimension beyond each 1-DoF
    path's residual vectors ``e_paths`` (see the module docstring)."""
    width = min(percentile(row_norms(e - (e @ normal)[:, None] * normal), WIDTH_PERCENTILE) for e in e_paths)
    wobble = max(percentile(np.abs(off_plane_m), WIDTH_PERCENTILE), noise_m, 1e-6)
    needed = max(settings.planar_width_ratio * wobble, settings.planar_width_fraction * extent_m)
    score = np.log10(width / needed) if width > 0 else SCORE_FLOOR
    return {"width_m": width, "off_plane_m": wobble, "needed_m": needed, "score": float(max(score, SCORE_FLOOR))}


def decide(r: np.ndarray, r_raw: np.ndarray, parts: dict, weights: dict, noise_m: tuple[float, float],
           extent_m: float, settings, hand: dict | None = None) -> BaseDecision:
    """The base of the engaged path from its smoothed evaluation rows ``r``
    ``(N, 3)`` (valid rows only; the fitted ``parts`` and IRLS ``weights`` of
    each base are theirs), its raw positions ``r_raw`` (valid, no glitches),
    the white noise per axis of each (m; smoothed, raw) and the tongs' turn
    ``hand`` (see ``arc_test``)."""
    noise_m, raw_noise_m = noise_m
    rows = (weights["prismatic"] > 0) | (weights["axial"] > 0)
    if np.count_nonzero(rows) < 8:
        rows = np.ones(len(r), dtype=bool)
    arc_part = parts["axial"]
    angles = unwrapped(arc_part.coordinate(r[rows]))
    turn = float(np.subtract(*percentiles(angles, [98, 2])))
    e_raw = {b: parts[b].closest_point(r_raw) - r_raw for b in ("prismatic", "axial")}
    arc = arc_test(e_raw["prismatic"], e_raw["axial"], raw_noise_m, (arc_part.radius, turn), settings, hand,
                   (r_raw, parts["prismatic"].direction))
    path = "axial" if arc["score"] > 0 else "prismatic"
    e = {b: parts[b].closest_point(r) - r for b in ("prismatic", "axial")}
    plane = parts["planar"]
    on_plane = weights["planar"] > 0
    if np.count_nonzero(on_plane) < 8:
        on_plane = np.ones(len(r), dtype=bool)
    planar = planar_test([e["prismatic"][on_plane], e["axial"][on_plane]], (r[on_plane] - plane.origin) @ plane.normal,
                         plane.normal, noise_m, extent_m, settings)
    statistics = {"line_vs_arc": arc, "path_vs_plane": planar}
    if planar["score"] > 0:
        return BaseDecision("planar", path, planar["score"], statistics, "plane")
    other = "prismatic" if path == "axial" else "axial"
    if abs(arc["score"]) <= abs(planar["score"]):
        return BaseDecision(path, other, abs(arc["score"]), statistics, arc["deciding"])
    return BaseDecision(path, "planar", abs(planar["score"]), statistics, "plane")
