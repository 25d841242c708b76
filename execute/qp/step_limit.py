"""Limit: the joint velocity limits at the slowest timing allowed, ``|dq| <= v_max dt max_time_scale``.

Keeps the joint path one that time scaling can make meet the velocity
limits: a step between samples ``dt`` apart (demonstrated timing) may take at
most ``max_time_scale`` times as long once timed.
"""

from __future__ import annotations

import numpy as np


class StepLimit:
    """The step bound of an arm with joint velocity limits ``velocity_limits`` (n,) rad/s."""

    def __init__(self, velocity_limits: np.ndarray):
        self.v_max = np.array(velocity_limits, dtype=float)

    def bounds_along(self, dt: np.ndarray, max_time_scale: float) -> np.ndarray:
        """(N-1, n) rad: the largest step per joint into each sample (``dt`` (N-1,) s); low is minus it."""
        return (self.v_max * max_time_scale) * np.asarray(dt)[:, None]
