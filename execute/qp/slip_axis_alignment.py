"""Cost term: the tool's slip axis onto the world slip axis (slip).

With ``a = R a_tool`` the tool's slip axis and ``s`` its target (base frame),
the rows are ``(J_ang dq - align(a, s)) / orientation_tol`` (``align``: the
shortest rotation vector turning ``a`` onto ``s``), and rotation about ``a``
itself costs only ``still_weight`` of that: the handle may turn in the
fingers. In the Hessian: ``J_ang^T (o2 I + (s2 - o2) a a^T) J_ang``.
"""

from __future__ import annotations

import math

import numpy as np


class SlipAxisAlignment:
    """The three rotation rows of the slip strategy.

    ``orientation_tol`` (rad): a tilt of the axis this large costs 1;
    ``still_weight``: the cost of turning about the axis, against that;
    ``tool_slip_axis`` (3,): the slip axis in the tool frame, unit.
    """

    def __init__(self, orientation_tol: float, still_weight: float, tool_slip_axis: np.ndarray):
        o2 = (1.0 / orientation_tol) ** 2
        #: (3,) squared row scales, 1 / rad^2.
        self.weights = np.full(3, o2)
        #: The weight about the axis less the rows' own: s2 - o2 (negative).
        self.about_axis = (math.sqrt(still_weight) * (1.0 / orientation_tol)) ** 2 - o2
        self.tool_slip_axis = np.asarray(tool_slip_axis, dtype=float)

    def error(self, base_R_tool: np.ndarray, base_slip_axis: np.ndarray) -> np.ndarray:
        """(3,) the shortest rotation vector (base frame, rad) turning the tool's slip axis onto the target."""
        return align(base_R_tool @ self.tool_slip_axis, base_slip_axis)

    def add_curvature(self, H: np.ndarray, J: np.ndarray, base_R_tool: np.ndarray) -> None:
        """``H += (s2 - o2) (a^T J_ang)^T (a^T J_ang)``: rotation about the axis costs less."""
        Ja = (base_R_tool @ self.tool_slip_axis) @ J[3:]
        H += self.about_axis * (Ja[:, None] * Ja)


def align(a: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Rotation vector that turns unit ``a`` onto unit ``s`` (shortest way)."""
    ax, ay, az = a.tolist()
    sx, sy, sz = s.tolist()
    cx, cy, cz = ay * sz - az * sy, az * sx - ax * sz, ax * sy - ay * sx
    sin_angle = math.sqrt(cx * cx + cy * cy + cz * cz)
    scale = 1.0 if sin_angle < 1e-12 else math.atan2(sin_angle, ax * sx + ay * sy + az * sz) / sin_angle
    return np.array((cx * scale, cy * scale, cz * scale))
