"""The minimum-jerk profile: how a person (and slipkit's default timing) moves.

``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` goes from 0 to 1 as ``tau`` goes
from 0 to 1, with zero velocity and acceleration at both ends (Flash and
Hogan's minimum-jerk model of point-to-point reaching).
"""

from __future__ import annotations

import numpy as np


def minimum_jerk(tau) -> np.ndarray:
    """Minimum-jerk progress ``s(tau)`` for ``tau`` in [0, 1] (clipped), same shape."""
    tau = np.clip(np.asarray(tau, float), 0.0, 1.0)
    return 10 * tau**3 - 15 * tau**4 + 6 * tau**5
