"""The minimum-jerk profile: how a person (and slipkit's default timing) moves.

``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` goes from 0 to 1 as ``tau`` goes
from 0 to 1, with zero velocity and acceleration at both ends (Flash and
Hogan's minimum-jerk model of point-to-point reaching).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def minimum_jerk(tau: ArrayLike) -> np.ndarray:
    """Minimum-jerk progress ``s(tau)`` for ``tau`` in [0, 1] (clipped), same shape."""
    clipped = np.clip(np.asarray(tau, float), 0.0, 1.0)
    progress: np.ndarray = 10 * clipped**3 - 15 * clipped**4 + 6 * clipped**5
    return progress
