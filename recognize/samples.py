"""The samples recognition works on, made ready before the paper's four steps.

A recording's rows sorted by the evidence each can give (:class:`Samples`); its
own noise measured (``recognize.noise``); single-frame glitches left out and
every channel smoothed onto the evaluation rows (``recognize.smoothing``); then
the engaged part of the demonstration found (``recognize.engaged``) or taken
from the caller, and only that kept. :func:`prepare` does all of it and returns
a :class:`Prepared`. Positions in m, world frame; times in s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import accumulate

import numpy as np

from recognize import engaged as engaged_part
from recognize.column_statistics import column_percentiles, finite_rows
from recognize.exceptions import RecognizeError
from recognize.noise import ErrorLevels, NoiseLevels, estimate_noise, glitch_mask, third_difference_sigma
from recognize.robust import median
from recognize.settings import Settings
from recognize.smoothing import QuadraticWindows, evaluation_rows
from slipkit.core.rotations import matrices_from_quaternions, unit


@dataclass
class Samples:
    """The rows of a recording that each kind of evidence can use."""

    t: np.ndarray
    position: np.ndarray
    world_R_tong: np.ndarray | None  # (N, 3, 3), NaN rows where missing
    force: np.ndarray | None
    moment: np.ndarray | None
    has_position: np.ndarray
    has_pose: np.ndarray
    has_force: np.ndarray
    has_wrench: np.ndarray
    quaternion: np.ndarray | None  # (N, 4), sign-continuous, for smoothing

    @classmethod
    def of(cls, recording) -> "Samples":
        return cls.build(recording.t, recording.position, recording.world_R_tong, recording.force, recording.moment,
                         recording.quaternion)

    @classmethod
    def build(cls, t, position, world_R_tong, force, moment, quaternion) -> "Samples":
        n = len(t)
        has_position = rows_finite(position, n)
        has_pose = np.zeros(n, dtype=bool)
        if world_R_tong is not None:
            has_pose = has_position & rows_finite(world_R_tong.reshape(n, 9), n)
        has_force = has_position & rows_finite(force, n)
        has_wrench = has_pose & has_force & rows_finite(moment, n)
        return cls(t, position, world_R_tong, force, moment, has_position, has_pose, has_force, has_wrench,
                   quaternion)

    def with_orientation(self, world_R_tong: np.ndarray, quaternion: np.ndarray) -> "Samples":
        """These samples with another orientation ``(N, 3, 3)`` (and its quaternions)
        at the same times: only the pose rows are checked again (the positions
        and forces are these), and the wrench rows too where those change."""
        n = len(self.t)
        has_pose = self.has_position & rows_finite(world_R_tong.reshape(n, 9), n)
        has_wrench = self.has_wrench
        if not np.array_equal(has_pose, self.has_pose):
            has_wrench = has_pose & self.has_force & rows_finite(self.moment, n)
        return Samples(self.t, self.position, world_R_tong, self.force, self.moment, self.has_position, has_pose,
                       self.has_force, has_wrench, quaternion)

    def subset(self, rows: np.ndarray) -> "Samples":
        """These samples at the boolean ``rows`` only."""
        def pick(values):
            return None if values is None else values[rows]

        # Which evidence a row gives is the row's own: the masks are picked, not measured again.
        return Samples(self.t[rows], self.position[rows], pick(self.world_R_tong), pick(self.force),
                       pick(self.moment), self.has_position[rows], self.has_pose[rows], self.has_force[rows],
                       self.has_wrench[rows], pick(self.quaternion))

    def orientation_advanced(self, lag_s: float) -> "Samples":
        """These samples with each orientation replaced by the one reported
        ``lag_s`` later (a lagging tracker's, aligned to the positions)."""
        rows = self.has_pose
        q = self.quaternion.copy()
        t = self.t[rows]
        times = np.minimum(np.maximum(t + lag_s, t[0]), t[-1])
        advanced = np.empty((len(t), 4))
        for k in range(4):
            advanced[:, k] = np.interp(times, t, q[rows, k])
        q[rows] = unit(advanced)
        return self.with_orientation(matrices_from_quaternions(q), q)

    def smoothed(self, glitches: np.ndarray, window_s: float) -> tuple["Samples", dict[str, float]]:
        """These samples smoothed (``recognize.smoothing``) at the evaluation
        rows, glitches left out, and the median noise gain of each channel."""
        # Evaluated at rows with a whole pose (with orientation columns) or a position:
        # every channel is then measured at the same rows, and dropouts that fall on
        # the grid move the row to the nearest one with data instead of losing it.
        at = evaluation_rows(self.t, window_s, self.has_pose if self.world_R_tong is not None else self.has_position)

        # Channels measured at the same rows (usually all of them) share one window set
        # and are smoothed as the columns of one array.
        channels = {"position": (self.position, self.has_position), "orientation": (self.quaternion, self.has_pose),
                    "force": (self.force, self.has_force), "moment": (self.moment, self.has_wrench)}
        if self.world_R_tong is None:
            channels["orientation"] = (None, None)
        by_rows = {}
        for name, (values, rows) in channels.items():
            if values is not None:
                used = rows & ~glitches
                by_rows.setdefault(used.tobytes(), (used, []))[1].append(name)
        out = {name: None for name in channels}
        gains = {name: 1.0 for name in channels}
        for used, names in by_rows.values():
            result, gain = QuadraticWindows(self.t, used, window_s, at).smooth(
                np.concatenate([channels[name][0] for name in names], axis=1))
            kept = used[at]
            shared_gain = median(gain[kept]) if np.count_nonzero(kept) else 1.0
            columns = list(accumulate([channels[name][0].shape[1] for name in names], initial=0))
            for name, first, last in zip(names, columns[:-1], columns[1:]):
                out[name], gains[name] = np.ascontiguousarray(result[:, first:last]), shared_gain
        position, flat, force, moment = out["position"], out["orientation"], out["force"], out["moment"]
        world_R_tong = None
        if flat is not None:
            flat = unit(flat)  # an average of unit quaternions is shorter than one
            world_R_tong = matrices_from_quaternions(flat)
        smoothed = Samples.build(self.t[at], position, world_R_tong, force, moment,
                                  None if world_R_tong is None else flat)
        return smoothed, gains


def rows_finite(values, n):
    """(n,) bool: rows of ``values`` with every entry finite; all False for None."""
    return np.zeros(n, dtype=bool) if values is None else finite_rows(values)


def _motion_size(samples) -> float:
    """The diagonal (m) of the box holding 98 % of the grasp positions."""
    low, high = column_percentiles(samples.position[samples.has_position], [1, 99])
    size = high - low
    return math.sqrt(float(size @ size))  # (np.linalg.norm's own root of the dot product)


def _needed_motion(noise, settings) -> float:
    """The least motion (m) recognition needs: more than noise."""
    return max(settings.min_motion_m, settings.min_motion_sigmas * noise.position_m)


def _extent(recording, size, noise, settings) -> float:
    """``size`` (m, ``_motion_size``) as the size of the motion; an error when it is
    no more than noise."""
    needed = _needed_motion(noise, settings)
    if size < needed:
        raise RecognizeError(
            f"{recording.path}: nothing moved: the grasp point stays within {size * 1e3:.1f} mm "
            f"(at least {needed * 1e3:.1f} mm of motion is needed)")
    return size


def _engaged(recording, samples, levels, settings, given):
    """The engaged part (``recognize.engaged``): given, from grip, from motion."""
    if given is not None:
        return engaged_part.given(recording.t, float(given[0]), float(given[1]), recording.path)
    if recording.grip_force is not None:
        grip_noise = third_difference_sigma(recording.grip_force[:, None]) or 0.0
        found = engaged_part.from_grip(recording.t, recording.grip_force, grip_noise, settings)
        if found is not None:
            return found
    return engaged_part.from_motion(samples.t, samples.position, samples.has_position, levels.position_m, settings)


def _engaged_samples(recording, whole, noise, settings, given):
    """The engaged part, the smoothed samples in it and the size of their motion (m)."""
    whole_size = _motion_size(whole)
    levels = ErrorLevels.from_noise(noise, _extent(recording, whole_size, noise, settings), 0.0, settings)
    part = _engaged(recording, whole, levels, settings, given)
    samples = whole.subset(part.rows(whole.t))
    enough_rows = np.count_nonzero(samples.has_position) >= 10
    size = _motion_size(samples) if enough_rows else 0.0
    if part.method != "given" and (not enough_rows or size < _needed_motion(noise, settings)):
        # A found part too short or too still to recognize is no engaged part: use everything.
        return engaged_part.Engaged(float(whole.t[0]), float(whole.t[-1]), "whole"), whole, whole_size
    if not enough_rows:
        raise RecognizeError(f"{recording.path}: fewer than 10 samples with a grasp-point position "
                             f"between {part.t_start:g} and {part.t_end:g} s")
    return part, samples, size



@dataclass
class Prepared:
    """A recording made ready for the four steps.

    ``raw``: every row; ``raw_noise``: the noise measured on them; ``glitches``:
    (N,) bool, the single-frame glitches among them; ``noise``: the noise left
    after smoothing; ``part``: the engaged part (``recognize.engaged.Engaged``);
    ``samples``: the smoothed samples inside it; ``extent``: the size of the
    motion there, m.
    """

    raw: Samples
    raw_noise: NoiseLevels
    glitches: np.ndarray
    noise: NoiseLevels
    part: engaged_part.Engaged
    samples: Samples
    extent: float


def prepare(recording, settings: Settings, engaged=None) -> Prepared:
    """The samples of ``recording`` that the four steps use (``engaged``: as
    ``recognize.recognizer.recognize`` takes it).

    Raises:
        RecognizeError: fewer than 10 grasp-point positions, in all or in the
            engaged part, or a motion no larger than the noise.
    """
    raw = Samples.of(recording)
    if np.count_nonzero(raw.has_position) < 10:
        raise RecognizeError(f"{recording.path}: fewer than 10 samples with a grasp-point position")
    raw_noise = estimate_noise(raw.position, raw.world_R_tong, raw.force, raw.moment, raw.t)
    glitches = glitch_mask(raw.position, raw.world_R_tong, raw_noise, settings)
    whole, gains = raw.smoothed(glitches, settings.smoothing_window_s)
    noise = raw_noise.scaled(gains)
    part, samples, size = _engaged_samples(recording, whole, noise, settings, engaged)
    return Prepared(raw, raw_noise, glitches, noise, part, samples, _extent(recording, size, noise, settings))
