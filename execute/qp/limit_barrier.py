"""Cost term: joints pushed away from nearby limits, softly.

Within a zone of 10 % of its range (at most 0.3 rad) from a limit, joint i
adds ``weight (dq_i - gain push_i)^2`` with ``push_i = clip(q_i, zone) - q_i``,
the distance back into the zone. The tolerance-scaled task rows outweigh it,
so it acts in the task's null space mostly.
"""

from __future__ import annotations

import math

import numpy as np


class LimitBarrier:
    """Barrier near ``q_min``, ``q_max`` (n,) rad, the QP's limits."""

    def __init__(self, q_min: np.ndarray, q_max: np.ndarray, arm_lower: np.ndarray,
                 arm_upper: np.ndarray, weight: float = 0.1, gain: float = 0.2):
        zone = np.minimum(0.1 * np.minimum(arm_upper - arm_lower, 2 * math.pi), 0.3)
        self.zone_low = q_min + zone
        self.zone_high = q_max - zone
        self.weight, self.gain = weight, gain

    def add_to(self, H: np.ndarray, f: np.ndarray, q: np.ndarray) -> None:
        """Add the barrier at ``q`` to ``H`` (n, n, C-contiguous) and ``f`` (n,), in place."""
        push = np.minimum(np.maximum(q, self.zone_low), self.zone_high) - q
        if push @ push > 0.0:
            weight = self.weight * (push != 0.0)
            diagonal = H.reshape(-1)[::len(q) + 1]  # a view: H is C-contiguous
            diagonal += weight
            f -= weight * (self.gain * push)
