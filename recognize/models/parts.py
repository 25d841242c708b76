"""What every base part and every orientation part of a model answers: the
interfaces that :class:`~recognize.models.catalogue.ConstraintModel` stacks.

Grasp-point positions ``r`` are ``(N, 3)`` in the world frame (m);
orientations ``A`` = world_R_tong are ``(N, 3, 3)``. A virtual rotation
``δπ`` is world-frame (rad). The parts themselves live in
:mod:`~recognize.models.base_parts` (``Arc``, ``Line``, ``Plane``) and
:mod:`~recognize.models.orientation_parts` (``RigidAxial``,
``FixedOrientation``, ``SlipAxis``); a free model has no orientation part.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class BasePart(Protocol):
    """Where the grasp point may go: one base articulation with its fitted parameters."""

    base: str  # "axial" | "prismatic" | "planar"
    dof: int  # the grasp point's degrees of freedom on the constraint

    def constraints(self, r: np.ndarray) -> np.ndarray:
        """Φ of the point, ``(N, k)``: zero on the constraint, m."""
        ...

    def position_jacobian(self, r: np.ndarray) -> np.ndarray:
        """Φ_r = ∂Φ/∂r, ``(N, k, 3)``."""
        ...

    def closest_point(self, r: np.ndarray) -> np.ndarray:
        """The nearest position on the constraint, ``(N, 3)``, m."""
        ...

    def coordinate(self, r: np.ndarray) -> np.ndarray:
        """Where along the constraint each point is: angle (rad), travel (m) or in-plane position (m)."""
        ...

    def point_at(self, coordinate: np.ndarray) -> np.ndarray:
        """The point on the constraint at ``coordinate`` (the inverse of :meth:`coordinate`), ``(N, 3)``."""
        ...

    def to_parameters(self) -> dict:
        """The contract's parameter keys (§3) of this base."""
        ...


@runtime_checkable
class OrientationPart(Protocol):
    """How the tongs may turn: the orientation half of a rigid or slip model."""

    def constraints(self, r: np.ndarray, A: np.ndarray) -> np.ndarray:
        """Φ of the pose, ``(N, k)``: zero for a consistent pose."""
        ...

    def jacobians(self, r: np.ndarray, A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Φ_r, Φ_π), each ``(N, k, 3)``: Φ's derivative by the position and by ``δπ``."""
        ...

    def closest_pose(self, r: np.ndarray, A: np.ndarray) -> tuple[np.ndarray | None, np.ndarray]:
        """``(r*, A*)``, the consistent pose nearest each measured one; ``r*`` None
        when the part leaves the position to the base part."""
        ...
