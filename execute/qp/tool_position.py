"""Cost term: the tool point onto its target, ``|| (J_lin dq - e_p) / position_tol ||^2``."""

from __future__ import annotations

import numpy as np


class ToolPosition:
    """The tool point's position rows (the first three of the task's six).

    ``position_tol`` (m): an error this large costs 1.
    """

    def __init__(self, position_tol: float):
        self.scale = 1.0 / position_tol
        #: (3,) squared row scales, 1 / m^2.
        self.weights = np.full(3, self.scale ** 2)

    def error(self, base_p_tool: np.ndarray, target_p: np.ndarray) -> np.ndarray:
        """(3,) the step that would put the tool point on ``target_p``, base frame, m."""
        return target_p - base_p_tool
