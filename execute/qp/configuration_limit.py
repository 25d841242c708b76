"""Limit: the joint position limits, ``q_min - q <= dq <= q_max - q``, held hard at every step."""

from __future__ import annotations

import numpy as np


class ConfigurationLimit:
    """The position limits of ``arm`` (a ``robots.arms.Arm``), ``guard`` (rad) inside the URDF's."""

    def __init__(self, arm, guard: float = 1e-4):
        #: (n,) rad.
        self.q_min = arm.lower_limits + guard
        self.q_max = arm.upper_limits - guard

    def bounds(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) (n,) rad: the steps from ``q`` that stay inside the limits."""
        return self.q_min - q, self.q_max - q
