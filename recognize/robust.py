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
    return max(1.4826 * float(np.median(np.abs(residuals))), floor)


def tukey_weights(residuals: np.ndarray, scale: float) -> np.ndarray:
    """Bisquare weights in [0, 1] for residuals measured against ``scale``."""
    x = np.abs(residuals) / (TUKEY_C * scale)
    return np.where(x < 1.0, (1.0 - x**2) ** 2, 0.0)
