"""Cost term: the wrist kept still, lightly (free), ``still_weight || J_ang dq / orientation_tol ||^2``."""

from __future__ import annotations

import math

import numpy as np


class WristStill:
    """The three rotation rows of the free strategy: no target, a light cost on turning.

    ``still_weight``: the cost of turning, against the rigid rows' 1.
    """

    def __init__(self, orientation_tol: float, still_weight: float):
        #: (3,) squared row scales, 1 / rad^2.
        self.weights = np.full(3, (math.sqrt(still_weight) * (1.0 / orientation_tol)) ** 2)
        self._zero = np.zeros(3)

    def error(self, base_R_tool: np.ndarray, target) -> np.ndarray:
        """(3,) zeros: no rotation is asked for."""
        return self._zero

    def add_curvature(self, H: np.ndarray, J: np.ndarray, base_R_tool: np.ndarray) -> None:
        """Nothing beyond the weighted rows' ``J^T W J``."""
