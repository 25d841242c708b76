"""Medians and percentiles of each column of an ``(N, d)`` array, and its finite rows.

The statistics of ``np.median(values, axis=0)`` and ``np.percentile(values, q,
axis=0)`` (linear interpolation), without their fixed cost of tens of
microseconds a call: recognition takes a dozen of them per recording on
arrays of a few hundred rows, where that cost is most of the time.
``recognize.robust`` has the same for 1-D arrays. :func:`finite_rows` is
``np.all(np.isfinite(values), axis=1)`` in a tenth of its time.
"""

from __future__ import annotations

import math

import numpy as np

from slipkit.core.rotations import ones_vector
from slipkit.core.small_linalg import quietly


def _columns_as_rows(values: np.ndarray) -> np.ndarray:
    """``values.T``, each column contiguous: a partition along strided columns of a
    row-major array costs several times the copy."""
    return np.ascontiguousarray(np.asarray(values, dtype=float).T)


def column_medians(values: np.ndarray) -> np.ndarray:
    """``(d,)`` median of each column of ``values`` ``(N, d)``, ``N >= 1``."""
    # A copy always (ascontiguousarray would give an (N, 1) column's own memory back).
    return row_medians_in_place(np.array(np.asarray(values, dtype=float).T, order="C"))


def row_medians_in_place(rows: np.ndarray) -> np.ndarray:
    """``(d,)`` median of each row of ``rows`` ``(d, N)``, ``N >= 1``, which it
    partitions in place."""
    n = rows.shape[1]
    middle = n // 2
    rows.partition(middle, axis=1)
    if n % 2:
        return rows[:, middle]
    # The other middle one is the largest of those the partition put below: numpy's
    # partition at two places along the rows of a 2-D array costs several times one.
    return 0.5 * (rows[:, :middle].max(axis=1) + rows[:, middle])


def column_percentiles(values: np.ndarray, qs) -> np.ndarray:
    """``(len(qs), d)`` percentiles ``qs`` (0 to 100) of each column of ``values``
    ``(N, d)``, ``N >= 1``, interpolated linearly between order statistics."""
    n = len(values)
    ordered = np.sort(_columns_as_rows(values), axis=1)  # for a few columns no dearer than a partition
    rows = []
    for q in qs:
        position = float(q) / 100.0 * (n - 1)
        low = int(position)
        high = min(low + 1, n - 1)
        rows.append(ordered[:, low] + (position - low) * (ordered[:, high] - ordered[:, low]))
    return np.array(rows)


def finite_rows(values: np.ndarray) -> np.ndarray:
    """``(N,)`` bool: the rows of ``values`` ``(N, ...)`` with every entry finite.

    By each row's sum as a matrix-vector product: a NaN or an infinity in a row
    makes its sum non-finite (IEEE arithmetic in BLAS as anywhere), and recorded
    values are bounded (the readers refuse magnitudes above 1e12), so no sum of
    finite ones overflows. numpy's reductions along a short axis cost ten times
    more on the thousand rows of a recording.
    """
    values = np.asarray(values, dtype=float)
    flat = values.reshape(len(values), math.prod(values.shape[1:]))  # (np.prod of a tuple: 3 µs a call)
    # inf - inf: a NaN sum, as it should be, without numpy's warning
    return np.isfinite(quietly(np.matmul, flat, ones_vector(flat.shape[1])))
