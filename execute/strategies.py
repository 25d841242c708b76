"""How the hand holds the handle: the three strategies as objects.

Each strategy says what the tool's orientation must do along the path (its
*targets*), how far a tool rotation is from that rule (its *rule error*), and
which rows it adds to the differential-IK QP (:mod:`execute.ik_qp`):

- :data:`RIGID`: the hand turns with the handle. Targets: the tool rotation
  at every sample, ``base_R_tool[k] = R_handle[k] base_R_tool[0]`` (N, 3, 3).
  QP rows: the full orientation error ``log3(R_k R^T)``.
- :data:`SLIP`: the hand keeps its orientation about the slip axis and lets
  the handle turn in the fingers. Target: the world slip axis in the base
  frame, signed as the tool's slip axis at the start (3,). QP rows: the error
  that aligns the tool's slip axis ``a = R a_tool`` with it, plus a light
  "keep the wrist still" row on rotation about ``a``.
- :data:`FREE`: the orientation is the arm's to choose. No target; QP rows:
  only the light "keep the wrist still" rows.

Rotations are in the arm's base frame; errors in rad.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin


class Strategy:
    """One way of holding the handle (see the module docstring)."""

    #: ``"rigid"``, ``"slip"`` or ``"free"`` (slipkit.core.vocabulary.STRATEGIES).
    name: str = ""
    #: The hand turns with the handle: targets are per sample, and the handle's
    #: turn counts as progress along the path (execute.knots).
    turns_with_handle: bool = False

    def targets(self, base_R_handle: np.ndarray, base_R_tool0: np.ndarray, tool_slip_axis: np.ndarray):
        """The orientation targets along the path, from the start's tool rotation."""
        return None

    def at(self, targets, samples):
        """The targets at ``samples`` (indices), in the form :meth:`DiffIK.track` takes."""
        return targets[samples] if self.turns_with_handle else targets

    def rule_errors(self, base_R_tool: np.ndarray, targets, tool_slip_axis: np.ndarray) -> np.ndarray:
        """(N,) how far each tool rotation (N, 3, 3) breaks the rule, rad."""
        return np.zeros(len(base_R_tool))

    def qp_rows(self, ik, J: np.ndarray, base_R_tool: np.ndarray, position_error: np.ndarray, target):
        """The task error ``e`` (6,), its row weights (6, 1), ``W J`` and ``J^T W J``."""
        e = np.concatenate((position_error, ik.zero3))
        WJ = ik.free_weights * J
        return e, ik.free_weights, WJ, J.T @ WJ

    def world_slip_axis(self, world_R_base: np.ndarray, targets) -> np.ndarray | None:
        """The world axis the tool's slip axis is kept parallel to (slip only)."""
        return None

    def __repr__(self) -> str:
        return f"<strategy {self.name}>"


class Rigid(Strategy):
    name = "rigid"
    turns_with_handle = True

    def targets(self, base_R_handle, base_R_tool0, tool_slip_axis):
        return base_R_handle @ base_R_tool0

    def rule_errors(self, base_R_tool, targets, tool_slip_axis):
        relative = np.einsum("nji,njk->nik", targets, base_R_tool)
        cos = np.clip((np.trace(relative, axis1=1, axis2=2) - 1) / 2, -1, 1)
        return np.arccos(cos)

    def qp_rows(self, ik, J, base_R_tool, position_error, target):
        e = np.concatenate((position_error, pin.log3(target @ base_R_tool.T)))
        WJ = ik.rigid_weights * J
        return e, ik.rigid_weights, WJ, J.T @ WJ


class Slip(Strategy):
    name = "slip"

    def targets(self, base_R_handle, base_R_tool0, tool_slip_axis):
        return base_R_tool0 @ tool_slip_axis

    def rule_errors(self, base_R_tool, targets, tool_slip_axis):
        a = base_R_tool @ tool_slip_axis
        return np.arccos(np.clip(np.abs(a @ targets), -1, 1))

    def qp_rows(self, ik, J, base_R_tool, position_error, target):
        a = base_R_tool @ ik.tool_slip_axis
        e = np.concatenate((position_error, _align_error(a, target)))
        WJ = ik.rigid_weights * J
        Ja = a @ J[3:]
        return e, ik.rigid_weights, WJ, J.T @ WJ + ik.slip_about_axis * (Ja[:, None] * Ja)

    def world_slip_axis(self, world_R_base, targets):
        return world_R_base @ targets


class Free(Strategy):
    name = "free"


RIGID, SLIP, FREE = Rigid(), Slip(), Free()

#: The strategies by name.
BY_NAME = {strategy.name: strategy for strategy in (RIGID, SLIP, FREE)}


def _align_error(a: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Rotation vector that turns unit ``a`` onto unit ``s`` (shortest way)."""
    ax, ay, az = a.tolist()
    sx, sy, sz = s.tolist()
    cx, cy, cz = ay * sz - az * sy, az * sx - ax * sz, ax * sy - ay * sx
    sin_angle = math.sqrt(cx * cx + cy * cy + cz * cz)
    scale = 1.0 if sin_angle < 1e-12 else math.atan2(sin_angle, ax * sx + ay * sy + az * sz) / sin_angle
    return np.array((cx * scale, cy * scale, cz * scale))
