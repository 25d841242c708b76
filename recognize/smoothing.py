"""Local quadratic smoothing of recorded signals, and how much noise it leaves.

Counting samples whose residual exceeds the measurement error (paper §IV-A)
only sees a model's misfit where it exceeds the noise of one sample. A
short door swing measured through the tongs' lever arm has a misfit of a few
millimetres under a noise of a few millimetres, so residuals are taken on the
recording smoothed over a short window: white noise falls by the square root
of the samples in the window while a smooth motion passes unchanged (a local
quadratic follows curvature without the bias of a moving average).

Each sample's value is the centre of a least-squares quadratic in time fitted
to the valid samples within ±window/2. ``noise_gain`` is the standard
deviation of that centre value for unit white noise (≤ 1), so a smoothed
signal's noise level is the raw one times the gain.
"""

from __future__ import annotations

import numpy as np

from recognize.robust import median
from slipkit.core.rotations import ones_vector


def evaluation_rows(t: np.ndarray, window_s: float, valid: np.ndarray | None = None) -> np.ndarray:
    """Rows at which to evaluate the smoothed recording: one every quarter
    window (or every sample, when sampled slower than that), each the
    ``valid`` row (default: every row) nearest its grid time.

    Smoothed samples closer than that are nearly the same measurement; counting
    them all would make evidence grow with the sampling rate, not the data.
    Only rows that have the data are candidates: dropouts that fall on the
    grid (every 10th row at 200 Hz, every 2nd row) are normal in real
    tracking, and a grid of missing rows would leave nothing to evaluate.
    """
    candidates = np.arange(len(t)) if valid is None else valid.nonzero()[0]
    if len(candidates) < 2:
        return candidates
    step = max(median(t[1:] - t[:-1]), 0.25 * window_s)
    t_valid = t[candidates]
    grid = np.arange(t_valid[0], t_valid[-1] + 0.5 * step, step)
    # The sample nearest each grid time: the first one at or after it would skip
    # samples whenever rounding puts a grid time a hair past its sample.
    after = np.minimum(np.maximum(np.searchsorted(t_valid, grid), 1), len(t_valid) - 1)
    nearer_before = grid - t_valid[after - 1] < t_valid[after] - grid
    nearest = np.sort(np.where(nearer_before, after - 1, after))
    # Each row once (np.unique without its cost, nor its import of numpy.ma in every process).
    return candidates[nearest[np.concatenate(([True], nearest[1:] != nearest[:-1]))]]


class QuadraticWindows:
    """The local quadratic's windows about rows ``at`` (default: every row) of
    time ``t``, using only ``valid`` rows: what every channel measured at the
    same rows shares (indices, moments, the centre value's coefficients), so
    that position, orientation and the wrench are smoothed with one set."""

    def __init__(self, t: np.ndarray, valid: np.ndarray, window_s: float, at: np.ndarray | None = None):
        at = np.arange(len(t)) if at is None else at
        lower = np.searchsorted(t, t[at] - 0.5 * window_s, side="left")
        upper = np.searchsorted(t, t[at] + 0.5 * window_s, side="right") - 1
        # Window sums taken directly about each sample's own time: sums accumulated
        # over the whole recording and re-centred lose the quadratic to rounding
        # in recordings of a minute or more.
        width = int((upper - lower).max()) + 1 if len(at) else 1
        index = lower[:, None] + np.arange(width)
        self.index = np.minimum(index, len(t) - 1)
        weight = np.where(index <= upper[:, None], valid[self.index], False).astype(float)
        tau = t[self.index] - t[at][:, None]
        # Window moments Σ w (t - t_i)^k, k = 0..4 (and k = 0..2 against the values).
        # Powers by repeated products: libm's pow costs tens of times more.
        weighted = [weight]
        for _ in range(4):
            weighted.append(weighted[-1] * tau)
        mu = np.array(weighted) @ ones_vector(width)  # (5, m): a product sums the short rows fastest
        # First row of the inverse of the symmetric moment matrix [[mu0 mu1 mu2] [mu1 mu2 mu3] [mu2 mu3 mu4]],
        # by cofactors: the quadratic's value at the sample is row0 · b.
        c00 = mu[2] * mu[4] - mu[3] ** 2
        c01 = mu[2] * mu[3] - mu[1] * mu[4]
        c02 = mu[1] * mu[3] - mu[2] ** 2
        determinant = mu[0] * c00 + mu[1] * c01 + mu[2] * c02
        self.enough = (mu[0] >= 4) & (np.abs(determinant) > 1e-30)
        d = np.where(self.enough, determinant, 1.0)
        row0 = c00 / d
        # The centre value row0 · b, with b_k = Σ w tau^k x, is one weighted sum of the
        # window's values: its kernel, taken once for every channel smoothed with it.
        self.kernel = row0[:, None] * weight + (c01 / d)[:, None] * weighted[1] + (c02 / d)[:, None] * weighted[2]
        self.gain = np.where(self.enough, np.sqrt(np.minimum(np.maximum(row0, 0.0), 1.0)), 1.0)  # (no clip's wrapper)
        self.valid, self.at = valid, at

    def smooth(self, values: np.ndarray):
        """``(smoothed, noise_gain)`` of ``values`` ``(N, d)`` at the rows: the
        raw value where the window holds fewer than 4 valid samples (nothing to
        average), NaN where the row itself is not valid."""
        valid, at, enough = self.valid, self.at, self.enough
        # np.take and a stacked matrix product: the same sums as fancy indexing and
        # einsum, in half their time on windows of tens of samples. (Where every row is
        # valid and every window full, as in most recordings, no masking is needed.)
        every_row = np.count_nonzero(valid) == valid.size
        x = np.take(values if every_row else np.where(valid[:, None], values, 0.0), self.index, axis=0)
        weighted = (self.kernel[:, None, :] @ x)[:, 0, :]
        if every_row and np.count_nonzero(enough) == enough.size:
            return weighted, self.gain.copy()
        smoothed = np.where(valid[at, None], values[at], np.nan)
        smoothed[enough] = weighted[enough]
        smoothed[~valid[at]] = np.nan
        return smoothed, self.gain.copy()


def local_quadratic(t: np.ndarray, values: np.ndarray, valid: np.ndarray, window_s: float,
                    at: np.ndarray | None = None):
    """Smooth ``values`` ``(N, d)`` over time ``t`` using only ``valid`` rows,
    evaluated at rows ``at`` (default: every row): ``QuadraticWindows.smooth``."""
    return QuadraticWindows(t, valid, window_s, at).smooth(values)
