"""The nine constraint models: a base articulation times an interaction.

A ``ConstraintModel`` stacks its base's Φ (position) and its interaction's Φ
(orientation), except the rigid axial model, whose paper equations (1–4)
already imply the arc. Poses are grasp-point positions ``r`` ``(N, 3)`` (m)
and orientations ``A`` = world_R_tong ``(N, 3, 3)``, world frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from recognize.models.orientation_parts import RigidAxial
from recognize.models.parts import BasePart, OrientationPart
from slipkit.core.vocabulary import BASES, INTERACTIONS, MODEL_KEYS

__all__ = ["BASES", "INTERACTIONS", "INTERACTION_DOF", "MODEL_KEYS", "ConstraintModel"]
INTERACTION_DOF = {"rigid": 0, "slip": 1, "free": 3}


@dataclass(frozen=True)
class ConstraintModel:
    """One fitted model of the catalogue.

    ``dof`` counts the pose's degrees of freedom (grasp point plus rotation);
    rigid axial has 1, planar free 5.
    """

    base_part: BasePart
    interaction: str
    orientation_part: OrientationPart | None  # None: the free interaction

    @property
    def key(self) -> str:
        return f"{self.base_part.base}/{self.interaction}"

    @property
    def dof(self) -> int:
        return self.base_part.dof + INTERACTION_DOF[self.interaction]

    def constraints(self, r, A):
        """Φ, ``(N, k)``: zero for a pose consistent with the model."""
        if isinstance(self.orientation_part, RigidAxial):
            return self.orientation_part.constraints(r, A)
        parts = [self.base_part.constraints(r)]
        if self.orientation_part is not None:
            parts.append(self.orientation_part.constraints(r, A))
        return np.concatenate(parts, axis=1)

    def jacobians(self, r, A):
        """(Φ_r, Φ_π), each ``(N, k, 3)``: Φ's derivative by the position and by
        a world-frame virtual rotation ``δπ``."""
        if isinstance(self.orientation_part, RigidAxial):
            return self.orientation_part.jacobians(r, A)
        phi_r = self.base_part.position_jacobian(r)
        phi_pi = np.zeros_like(phi_r)
        if self.orientation_part is None:
            return phi_r, phi_pi
        extra_r, extra_pi = self.orientation_part.jacobians(r, A)
        return np.concatenate([phi_r, extra_r], axis=1), np.concatenate([phi_pi, extra_pi], axis=1)

    def closest_pose(self, r, A):
        """The consistent pose ``(r*, A*)`` nearest to each measured one.

        For the free models ``A* = A``. With ``A`` ``None`` (no orientation
        in the recording) only ``r*`` is meaningful.
        """
        if self.orientation_part is None or A is None:
            return self.base_part.closest_point(r), A
        r_star, A_star = self.orientation_part.closest_pose(r, A)
        if r_star is None:
            r_star = self.base_part.closest_point(r)
        return r_star, A_star
