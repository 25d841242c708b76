"""The recording's own noise levels, and the single-frame glitches in it.

Thresholds tuned to one noise level fail on another recording, so the
measurement-error levels that the paper's selection counts against (its
r_SE, q_SE, f_SE, n_SE) start from noise measured on the recording itself.

Method: the third difference of a smooth signal sampled fast enough is close
to zero, while for white noise of standard deviation sigma it has variance
20 sigma^2 (coefficients 1, -3, 3, -1). A median absolute deviation of the
third differences therefore estimates sigma, robust to the motion's own jerk
and to glitches.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import accumulate

import numpy as np

from recognize.column_statistics import column_medians, finite_rows, row_medians_in_place
from recognize.robust import median
from recognize.settings import Settings
from slipkit.core.rotations import angle_between, ones_vector, row_norms

THIRD_DIFFERENCE_GAIN = np.sqrt(20.0)


@dataclass(frozen=True)
class NoiseLevels:
    """Per-axis standard deviations of the measurement noise."""

    position_m: float
    orientation_rad: float | None
    force_N: float | None
    moment_Nm: float | None

    def scaled(self, gains: dict[str, float]) -> "NoiseLevels":
        """Noise left after smoothing with the given per-channel gains."""
        def scale(value, gain):
            return None if value is None else value * gain

        return NoiseLevels(self.position_m * gains["position"], scale(self.orientation_rad, gains["orientation"]),
                           scale(self.force_N, gains["force"]), scale(self.moment_Nm, gains["moment"]))


@dataclass
class ErrorLevels:
    """The measurement-error levels of the paper (subscript SE), this recording's."""

    position_m: float
    orientation_rad: float | None
    force_N: float | None
    moment_Nm: float | None
    force_ratio: float

    @classmethod
    def from_noise(cls, noise: NoiseLevels, extent_m: float, turn_rad: float,
                   settings: Settings) -> "ErrorLevels":
        """Levels from the smoothed signals' noise, the motion's extent (m)
        and how far the tongs turn (rad)."""
        orientation = moment = force = None
        if noise.orientation_rad is not None:
            tolerance = max(math.radians(settings.orientation_tolerance_deg),
                            settings.orientation_tolerance_fraction * turn_rad)
            orientation = float(np.hypot(settings.orientation_sigmas * noise.orientation_rad, tolerance))
        if noise.moment_Nm is not None:
            moment = float(np.hypot(settings.moment_sigmas * noise.moment_Nm, settings.moment_tolerance_Nm))
        if noise.force_N is not None:
            force = settings.force_sigmas * noise.force_N
        tolerance = max(settings.position_floor_m, settings.position_tolerance_fraction * extent_m)
        position = float(np.hypot(settings.position_sigmas * noise.position_m, tolerance))
        return cls(position, orientation, force, moment, settings.force_ratio)


#: Fewer windows of four consecutive valid rows than this, and the noise is
#: measured over windows of four consecutive valid samples across dropouts too.
MIN_NOISE_WINDOWS = 50

#: Longest such window, in median sample intervals: across longer gaps the
#: motion itself (its jerk) would pass for noise.
MAX_WINDOW_SPAN_SAMPLES = 8


def third_difference_sigma(values: np.ndarray, t: np.ndarray | None = None) -> float | None:
    """Per-axis noise sigma of an ``(N, d)`` signal from its third differences.

    Only windows of four consecutive valid rows count, so dropouts do not
    masquerade as noise; when dropouts leave fewer than
    :data:`MIN_NOISE_WINDOWS` of those (a blank every 2nd or 3rd row),
    :func:`_gapped_third_difference_sigma` measures across them.
    """
    valid = finite_rows(values)
    window_ok = valid[:-3] & valid[1:-2] & valid[2:-1] & valid[3:]
    windows = np.count_nonzero(window_ok)
    if windows < MIN_NOISE_WINDOWS:
        gapped = _gapped_third_difference_sigma(values, valid, t)
        if gapped is not None or windows < 4:
            return gapped
    return _rms((1.4826 / THIRD_DIFFERENCE_GAIN) * _third_difference_mads([values], window_ok))


def third_difference_sigmas(signals, t: np.ndarray | None = None) -> list:
    """:func:`third_difference_sigma` of each ``(N, d_i)`` signal (None for None):
    when all are valid at the same rows, with enough windows, their third
    differences and per-axis medians are taken in one pass over their columns."""
    present = [values for values in signals if values is not None]
    valid = [finite_rows(values) for values in present]
    if not present or any(not np.array_equal(valid[0], rows) for rows in valid[1:]):
        return [None if values is None else third_difference_sigma(values, t) for values in signals]
    rows = valid[0]
    window_ok = rows[:-3] & rows[1:-2] & rows[2:-1] & rows[3:]
    if np.count_nonzero(window_ok) < MIN_NOISE_WINDOWS:
        return [None if values is None else third_difference_sigma(values, t) for values in signals]
    scaled = ((1.4826 / THIRD_DIFFERENCE_GAIN) * _third_difference_mads(present, window_ok)).tolist()
    ends = list(accumulate([part.shape[1] for part in present], initial=0))
    sigmas = iter([_rms(scaled[first:last]) for first, last in zip(ends[:-1], ends[1:])])
    return [None if values is None else next(sigmas) for values in signals]


def _third_difference_mads(signals: list, window_ok: np.ndarray) -> np.ndarray:
    """Median absolute third difference of each column of the ``(N, d_i)``
    ``signals``, over the windows ``window_ok`` ``(N - 3,)``, all columns in one
    ``(sum d_i, N)`` array: each column contiguous, so that the differences and
    the partition run along rows (a partition down a row-major column costs
    several times the copy)."""
    columns = np.concatenate([values.T for values in signals], axis=0)
    third = columns[:, 3:] - 3.0 * columns[:, 2:-1]
    third += 3.0 * columns[:, 1:-2]
    third -= columns[:, :-3]
    np.abs(third, out=third)
    if np.count_nonzero(window_ok) < window_ok.size:  # (a recording without dropouts: every window, no copy)
        third = third[:, window_ok]
    return row_medians_in_place(third)


def _rms(values) -> float:
    """Root mean square of a few floats (the per-axis sigmas of one signal)."""
    return math.sqrt(sum(value * value for value in values) / len(values))


def _gapped_third_difference_sigma(values, valid, t) -> float | None:
    """Per-axis noise sigma from the third divided differences of consecutive
    valid samples, times ``t`` (default: the row index) unevenly spaced.

    The weights w_i = 1 / prod_(j != i) (t_i - t_j) cancel any quadratic in
    time, so the combination sum w_i x_i is noise alone, of standard deviation
    sigma * |w|; on even spacing they are (-1, 3, -3, 1) / 6, the plain third
    difference.
    """
    rows = np.flatnonzero(valid)
    if len(rows) < 7:
        return None
    times = (np.arange(len(values), dtype=float) if t is None else np.asarray(t, dtype=float))[rows]
    x = values[rows]
    windows = np.arange(len(rows) - 3)[:, None] + np.arange(4)
    tau = times[windows]  # (M, 4)
    spacing = median(np.diff(times))
    short = tau[:, 3] - tau[:, 0] <= MAX_WINDOW_SPAN_SAMPLES * spacing
    if short.sum() < 4:
        return None
    tau, windows = tau[short], windows[short]
    differences = tau[:, :, None] - tau[:, None, :] + np.eye(4)  # diagonal 1: left out of the product
    w = 1.0 / np.prod(differences, axis=2)
    combination = np.einsum("mk,mkd->md", w, x[windows]) / np.linalg.norm(w, axis=1)[:, None]
    mad = column_medians(np.abs(combination))
    return float(np.sqrt(np.mean((1.4826 * mad) ** 2)))


def _orientation_increments(world_R_tong: np.ndarray) -> np.ndarray:
    """Body-frame rotation vectors between consecutive samples, ``(N-1, 3)``.

    Taken as ``vee(R - Rᵀ) / 2`` of each relative rotation, which is the
    rotation vector times sin(angle)/angle: exact enough for the small
    sample-to-sample turns whose noise is measured here, and cheap.
    """
    # vee(Aᵀ B - Bᵀ A) / 2 is half the sum of b_k x a_k over the rows k of A and B: the
    # three components as row sums, no batched 3x3 product (several times the cost).
    a, b = world_R_tong[:-1], world_R_tong[1:]
    ones = ones_vector(3)
    return 0.5 * np.stack([(b[:, :, 1] * a[:, :, 2] - b[:, :, 2] * a[:, :, 1]) @ ones,
                           (b[:, :, 2] * a[:, :, 0] - b[:, :, 0] * a[:, :, 2]) @ ones,
                           (b[:, :, 0] * a[:, :, 1] - b[:, :, 1] * a[:, :, 0]) @ ones], axis=1)


def estimate_noise(position, world_R_tong, force, moment, t=None) -> NoiseLevels:
    """Noise levels of a recording; ``None`` for a channel it lacks.

    Orientation noise comes from second differences of the per-sample
    rotation increments (third differences of the orientation itself). Where
    dropouts leave too few runs of consecutive samples, it comes from the
    third divided differences of the rotation-matrix entries across the gaps
    (``t``: (N,) s, the sample times; default evenly spaced): a small
    rotation noise of sigma per axis moves the nine entries by 6 sigma^2 in
    all (|[d theta]x R|^2 = 2 |d theta|^2), so sigma^2 = 1.5 times their
    mean variance.
    """
    position_sigma, force_sigma, moment_sigma = third_difference_sigmas((position, force, moment), t)
    position_sigma = position_sigma or 0.0
    orientation_sigma = None
    if world_R_tong is not None:
        increments = _orientation_increments(world_R_tong)
        valid = finite_rows(increments)
        ok = valid[:-2] & valid[1:-1] & valid[2:]
        if np.count_nonzero(ok) >= MIN_NOISE_WINDOWS:
            second = increments[2:] - 2.0 * increments[1:-1] + increments[:-2]
            mad = column_medians(np.abs(second[ok]))
            orientation_sigma = _rms([1.4826 * value / THIRD_DIFFERENCE_GAIN for value in mad.tolist()])
        else:
            entries = world_R_tong.reshape(len(world_R_tong), 9)
            entry_sigma = _gapped_third_difference_sigma(entries, finite_rows(entries), t)
            orientation_sigma = None if entry_sigma is None else float(np.sqrt(1.5) * entry_sigma)
    return NoiseLevels(position_sigma, orientation_sigma, force_sigma, moment_sigma)


def glitch_mask(position, world_R_tong, noise: NoiseLevels, settings) -> np.ndarray:
    """Samples that jump away from both neighbours and back: single-frame glitches.

    A sample is a glitch when it is farther than the glitch threshold from
    each of its valid neighbours while those neighbours are close to each
    other. These get zero weight in the first IRLS iteration so that no closed
    -form initial guess is dragged by them; IRLS then decides on its own.
    """
    n = len(position)
    mask = np.zeros(n, dtype=bool)
    if n < 3:
        return mask
    jump_m = max(settings.glitch_sigmas * noise.position_m, settings.glitch_position_floor_m)
    # A sample's step after is its successor's step before: each step measured once.
    step = row_norms(position[1:] - position[:-1])
    _mark_glitches(mask, step, lambda: row_norms(position[2:] - position[:-2]), jump_m)
    if world_R_tong is not None and noise.orientation_rad is not None:
        jump_rad = max(settings.glitch_sigmas * noise.orientation_rad,
                       math.radians(settings.glitch_orientation_floor_deg))
        _mark_glitches(mask, angle_between(world_R_tong[1:], world_R_tong[:-1]),
                       lambda: angle_between(world_R_tong[2:], world_R_tong[:-2]), jump_rad)
    return mask


def _mark_glitches(mask, step, across, jump):
    """Mark in ``mask`` the samples more than ``jump`` from both neighbours (``step``:
    (N-1,) from each sample to the next) whose neighbours are close (``across()``: (N-2,)
    from each sample's predecessor to its successor, measured only where some sample
    jumps from both neighbours: in most recordings none does)."""
    before, after = step[:-1], step[1:]
    jumps = (before > jump) & (after > jump)
    if np.count_nonzero(jumps):
        mask[1:-1] |= jumps & (across() < 0.5 * np.minimum(before, after))
