"""Percentiles of a 1-D array by one sort of a copy.

What ``np.percentile(values, q)`` gives (linear interpolation between the
order statistics around ``q / 100 * (N - 1)``), recognition's one percentile. On
the few hundred to thousand samples of a recording numpy's vectorised sort of a
copy costs 0.5-6 µs, while ``np.partition`` at the two (or, for several
percentiles, four to six) places they need costs 5-25 µs: its wrapper and its
multi-place selection are the cost, not the work.
"""

from __future__ import annotations

import math

import numpy as np


def sorted_copy(values: np.ndarray) -> np.ndarray:
    """``values`` (1-D) in ascending order, a copy (NaN last, as ``np.sort`` puts them)."""
    ordered = np.array(values, dtype=float)
    ordered.sort()
    return ordered


def percentiles_of_sorted(ordered: np.ndarray, qs) -> list[float]:
    """The percentiles ``qs`` (0 to 100) of the ascending 1-D ``ordered`` (at least one
    value), each interpolated linearly between its two order statistics."""
    last = ordered.size - 1
    result = []
    for q in qs:
        position = float(q) / 100.0 * last
        low = math.floor(position)
        below = ordered.item(low)
        result.append(below + (position - low) * (ordered.item(min(low + 1, last)) - below))
    return result


def percentiles(values: np.ndarray, qs) -> list[float]:
    """The percentiles ``qs`` (0 to 100) of the 1-D ``values`` (at least one)."""
    return percentiles_of_sorted(sorted_copy(values), qs)


def percentile(values: np.ndarray, q: float) -> float:
    """The percentile ``q`` (0 to 100) of the 1-D ``values`` (at least one)."""
    return percentiles_of_sorted(sorted_copy(values), (q,))[0]
