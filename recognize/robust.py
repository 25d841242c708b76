"""Robust statistics for the iteratively reweighted least squares (IRLS) fits.

The paper fits every model by IRLS (its eq. 10, after Subramani et al. 2020)
without fixing the weight function. We use Tukey's bisquare: it gives a
single-frame marker glitch of several centimetres exactly zero weight, where a
Huber weight would still let it pull the fit.
"""

from __future__ import annotations

import numpy as np

TUKEY_C = 4.685  # 95 % efficiency under Gaussian noise


def robust_scale(residuals: np.ndarray, floor: float) -> float:
    """Normalised median absolute residual, never below ``floor`` (same unit)."""
    if residuals.size == 0:
        return floor
    # np.abs makes a copy of its own: partitioned in place, not copied again
    return max(1.4826 * _median_in_place(np.abs(residuals)), floor)


def median(values: np.ndarray) -> float:
    """The median of a 1-D array by one partition: what ``np.median`` gives,
    without its fixed cost of tens of microseconds (IRLS calls it every
    iteration of every fit)."""
    return _median_in_place(values.copy())


def _median_in_place(values: np.ndarray) -> float:
    """``median`` of ``values``, which it partitions in place."""
    n = values.size
    middle = n // 2
    if n % 2:
        values.partition(middle)
        return float(values[middle])
    values.partition((middle - 1, middle))
    return 0.5 * float(values[middle - 1] + values[middle])


def tukey_weights(residuals: np.ndarray, scale: float) -> np.ndarray:
    """Bisquare weights in [0, 1] for residuals measured against ``scale``."""
    # (1 - x²)² inside |x| < 1, else 0 (NaN too): fmax(1 - x², 0)² is the same, in four operations.
    x = residuals * (1.0 / (TUKEY_C * scale))
    weights = 1.0 - x * x
    np.fmax(weights, 0.0, out=weights)
    weights *= weights
    return weights
