"""Medians and percentiles of each column of an ``(N, d)`` array, by one partition.

The statistics of ``np.median(values, axis=0)`` and ``np.percentile(values, q,
axis=0)`` (linear interpolation), without their fixed cost of tens of
microseconds a call: recognition takes a dozen of them per recording on
arrays of a few hundred rows, where that cost is most of the time.
``recognize.robust`` has the same for 1-D arrays.
"""

from __future__ import annotations

import numpy as np


def column_medians(values: np.ndarray) -> np.ndarray:
    """``(d,)`` median of each column of ``values`` ``(N, d)``, ``N >= 1``."""
    n = len(values)
    middle = n // 2
    if n % 2:
        return np.partition(values, middle, axis=0)[middle]
    parted = np.partition(values, (middle - 1, middle), axis=0)
    return 0.5 * (parted[middle - 1] + parted[middle])


def column_percentiles(values: np.ndarray, qs) -> np.ndarray:
    """``(len(qs), d)`` percentiles ``qs`` (0 to 100) of each column of ``values``
    ``(N, d)``, ``N >= 1``, interpolated linearly between order statistics."""
    position = np.asarray(qs, dtype=float) / 100.0 * (len(values) - 1)
    low = np.floor(position).astype(int)
    high = np.minimum(low + 1, len(values) - 1)
    parted = np.partition(values, np.unique(np.concatenate([low, high])), axis=0)
    fraction = (position - low)[:, None]
    return parted[low] + fraction * (parted[high] - parted[low])
