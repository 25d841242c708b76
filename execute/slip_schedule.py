"""Slip bounded by the friction cone: how far a slip plan's hand turns about the slip axis.

A handle turning between two flat pads passes the pull only while the pull's line lies
within ``atan(mu)`` of the finger travel (:mod:`execute.pull_cone`). A still hand holds a
door whose pull sweeps at most ``2 atan(mu)``; a wider door, or a crank, needs a hand that
turns about the slip axis, but no further than the cone asks, so that the handle still
turns in the fingers for the rest: a *lazy follower* of the pull's line. With ``phi(k)``
the pull line's angle about the handle axis at sample ``k`` and ``alpha`` the half-width
kept, the finger travel's angle is

    h(k) = clip(h(k-1), phi(k) - alpha, phi(k) + alpha),

starting at the edge ``phi(0) -+ alpha`` that leaves the most room in the turning
direction. A door turning ``D > 2 alpha`` one way: the hand turns ``D - 2 alpha``, the
handle turns ``2 alpha`` in the fingers (first, before the hand moves); a crank:
``2 pi - 2 alpha``; ``D <= 2 alpha``: the hand stays still, in the middle of the sweep.

Angles in rad, about one unit axis; the task-level schedule (the pull of a task, its
``mu``) is :func:`execute.pull_cone.slip_schedule`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slipkit.core.rotations import cross, perpendicular, rotations_about_axis

#: ``alpha = CONE_FRACTION atan(mu)``: the schedule keeps the pull a fifth of the cone inside
#: its edge, 6 deg at mu 0.58, because the plan the physics meets is not the schedule itself:
#: the fine pass tracks the orientation to 1 deg; the pull's line is planned at the
#: demonstrated pace, and time scaling changes the handle's inertial part (``m a`` against
#: ``F_load``: 0.5 kg at 1 m/s^2 against 10 N turns the pull by 3 deg); and the hand in the
#: rollout yields to the turning couple (0.3 N·m on 28 N·m/rad: 0.6 deg). Those add to
#: about 5 deg at the benchmark's speeds, inside the 6 deg kept; a larger fraction leaves
#: the follower's pull on the cone's edge for most of the motion, where a pad lets go.
CONE_FRACTION = 0.8


def line_angles_about(pulls: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """(N,) rad: the angle of each pull's line (N, 3) about the unit ``axis``, unwrapped
    along the samples (a line and its reverse are one: angles are modulo pi before the
    unwrap). A pull along the axis keeps the angle before it (0 if none has one)."""
    u = perpendicular(axis)
    w = cross(axis, u)
    across = np.hypot(pulls @ u, pulls @ w) > 1e-12
    if not across.any():
        return np.zeros(len(pulls))
    valid = np.flatnonzero(across)
    doubled = np.unwrap(2 * np.arctan2(pulls[valid] @ w, pulls[valid] @ u)) / 2
    filled = np.maximum.accumulate(np.where(across, np.arange(len(pulls)), -1))
    return doubled[np.searchsorted(valid, np.where(filled < 0, valid[0], filled))]


def lazy_follower(phi: np.ndarray, alpha: float, h0: float) -> np.ndarray:
    """(N,) the finger travel's angle ``h(k) = clip(h(k-1), phi(k) - alpha, phi(k) + alpha)``
    from ``h0`` (clipped into sample 0's cone): it moves only as far as keeps ``phi``
    within ``alpha`` (rad)."""
    h = np.empty(len(phi))
    previous = h0
    for k, angle in enumerate(phi.tolist()):
        previous = min(max(previous, angle - alpha), angle + alpha)
        h[k] = previous
    return h


def hand_schedule(phi: np.ndarray, alpha: float) -> np.ndarray:
    """(N,) the finger travel's angle (rad) against the pull line's ``phi`` (N,), keeping
    ``|phi - h| <= alpha``: constant in the middle of the sweep where it spans at most
    ``2 alpha`` (a still hand); else the :func:`lazy_follower` from whichever edge of
    sample 0's cone turns the hand least in all (the most room in the turning direction)."""
    if len(phi) == 0:
        return np.zeros(0)
    if np.ptp(phi) <= 2 * alpha:
        return np.full(len(phi), (phi.max() + phi.min()) / 2)
    followers = [lazy_follower(phi, alpha, phi[0] + sign * alpha) for sign in (-1.0, 1.0)]
    travel = [float(np.abs(np.diff(h)).sum()) for h in followers]
    return followers[int(np.argmin(travel))]


@dataclass(frozen=True)
class SlipSchedule:
    """A slip plan's hand turn about the handle axis where no still hand holds the pull."""

    axis: np.ndarray        # (3,) unit, the handle axis (world frame)
    hand_turn: np.ndarray   # (N,) rad, the hand's turn about ``axis`` since sample 0, h(k) - h(0)
    alpha: float            # rad, the pull kept within this of the finger travel
    sweep: float            # rad, how far the pull's line turns (the door's opening; a crank: 2 pi)

    def rotations(self, base_R_world: np.ndarray) -> np.ndarray:
        """(N, 3, 3) the hand's turn at each sample, ``Rot(axis, h(k) - h(0))``, in the frame
        ``base_R_world`` maps into."""
        return rotations_about_axis(base_R_world @ self.axis, self.hand_turn)

    @property
    def total_turn(self) -> float:
        """rad: the angle the hand travels about the axis, summed sample to sample."""
        return float(np.abs(np.diff(self.hand_turn)).sum())

    def counter_rotated(self, pulls: np.ndarray, samples: np.ndarray) -> np.ndarray:
        """(M, 3) ``pulls`` (world, at ``samples``) as the turning hand sees them, turned back
        by the hand's turn: against these, the hand is still (:func:`execute.pull_cone.cone_ranked`)."""
        back = rotations_about_axis(self.axis, -self.hand_turn[samples])
        return np.einsum("nij,nj->ni", back, pulls)


def half_width(mu: float) -> float:
    """``alpha = CONE_FRACTION atan(mu)``, rad (:data:`CONE_FRACTION`)."""
    return CONE_FRACTION * math.atan(mu)
