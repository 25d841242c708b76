"""Cost term: the tool rotation onto its target (rigid), ``|| (J_ang dq - log3(R* R^T)) / orientation_tol ||^2``."""

from __future__ import annotations

import numpy as np
import pinocchio as pin


class RigidRotation:
    """The three rotation rows of the rigid strategy: the hand turns with the handle.

    ``orientation_tol`` (rad): an error this large costs 1.
    """

    def __init__(self, orientation_tol: float):
        #: (3,) squared row scales, 1 / rad^2.
        self.weights = np.full(3, (1.0 / orientation_tol) ** 2)

    def error(self, base_R_tool: np.ndarray, base_R_target: np.ndarray) -> np.ndarray:
        """(3,) the rotation vector (base frame, rad) that turns ``base_R_tool`` onto the target."""
        return pin.log3(base_R_target.dot(base_R_tool.T))

    def add_curvature(self, H: np.ndarray, J: np.ndarray, base_R_tool: np.ndarray) -> None:
        """Nothing beyond the weighted rows' ``J^T W J``."""
