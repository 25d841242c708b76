"""Base articulations: where the grasp point may go (paper §III).

Each part holds its fitted parameters and answers, for grasp-point positions
``r`` ``(N, 3)`` in the world frame (m):

- ``constraints(r)``: the paper's Φ equations for the point, ``(N, k)``;
- ``position_jacobian(r)``: Φ_r = ∂Φ/∂r, ``(N, k, 3)``;
- ``closest_point(r)``: the nearest position consistent with the constraint;
- ``coordinate(r)``: where along the constraint a point is (angle, travel,
  in-plane position), and ``point_at(coordinate)`` the way back;
- ``to_parameters()``: the contract's parameter keys (§3).

A base part on its own is the *free* interaction model (orientation
unconstrained). ``dof`` is the grasp point's number of degrees of freedom.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from slipkit.core.rotations import cross, orthonormal_basis, row_norms


def _listed(vector) -> list[float]:
    return [float(x) for x in vector]


@dataclass(frozen=True)
class Arc:
    """Axial base: the point turns about ``axis`` through ``center`` at ``radius``.

    Φ (eqs. 5–6): ``[(d - r)·n, ||d - r|| - l]``. The paper prints eq. 6 as
    ``||d - r|| - l²``; we read it as ``||d - r|| - l`` so both equations are
    in metres (the zero set is the same). ``zero_direction`` (unit, ⊥ axis)
    is the direction centre → grasp point at angle 0; angles are positive
    about ``axis`` by the right-hand rule.
    """

    center: np.ndarray
    axis: np.ndarray
    radius: float
    zero_direction: np.ndarray

    base = "axial"
    dof = 1

    def constraints(self, r):
        offset = self.center - r
        return np.stack([offset @ self.axis, row_norms(offset) - self.radius], axis=1)

    def position_jacobian(self, r):
        offset = self.center - r
        distance = np.linalg.norm(offset, axis=1, keepdims=True)
        rows = [np.broadcast_to(-self.axis, r.shape), -offset / distance]
        return np.stack(rows, axis=1)

    def in_plane_direction(self, r):
        """Unit radial directions centre → r projected on the arc's plane, ``(N, 3)``."""
        offset = r - self.center
        radial = offset - np.outer(offset @ self.axis, self.axis)
        return radial / np.linalg.norm(radial, axis=1, keepdims=True)

    def closest_point(self, r):
        return self.center + self.radius * self.in_plane_direction(r)

    def coordinate(self, r):
        """Angle (rad) about ``axis`` from ``zero_direction``, in (-π, π]."""
        offset = r - self.center
        e1 = cross(self.axis, self.zero_direction)
        return np.arctan2(offset @ e1, offset @ self.zero_direction)

    def point_at(self, angle):
        e1 = cross(self.axis, self.zero_direction)
        return self.center + self.radius * (
            np.outer(np.cos(angle), self.zero_direction) + np.outer(np.sin(angle), e1))

    def tangent(self, r_star):
        """Unit direction of increasing angle at points on the arc, ``(N, 3)``."""
        return cross(self.axis, self.in_plane_direction(r_star))

    def to_parameters(self):
        return {"axis": _listed(self.axis), "center": _listed(self.center),
                "radius": float(self.radius), "zero_direction": _listed(self.zero_direction)}


@dataclass(frozen=True)
class Line:
    """Prismatic base: the point slides along ``direction`` through ``origin``.

    Φ: ``[a1·(r - o), a2·(r - o)]`` with ``a1, a2`` completing ``direction``
    to an orthonormal frame.
    """

    origin: np.ndarray
    direction: np.ndarray

    base = "prismatic"
    dof = 1

    @cached_property
    def _normals(self):
        return np.stack(orthonormal_basis(self.direction))

    def constraints(self, r):
        return (r - self.origin) @ self._normals.T

    def position_jacobian(self, r):
        return np.broadcast_to(self._normals, (len(r), 2, 3))

    def closest_point(self, r):
        return self.origin + np.outer(self.coordinate(r), self.direction)

    def coordinate(self, r):
        """Travel (m) along ``direction`` from ``origin``."""
        return (r - self.origin) @ self.direction

    def point_at(self, travel):
        return self.origin + np.outer(travel, self.direction)

    def tangent(self, r_star):
        return np.broadcast_to(self.direction, r_star.shape)

    def to_parameters(self):
        return {"direction": _listed(self.direction), "origin": _listed(self.origin)}


@dataclass(frozen=True)
class Plane:
    """Planar base: the point stays on the plane through ``origin`` ⊥ ``normal``.

    Φ: ``[n·(r - o)]``. ``plane_axes`` is an in-plane orthonormal basis with
    ``plane_axes[0] x plane_axes[1] = normal``.
    """

    origin: np.ndarray
    normal: np.ndarray

    base = "planar"
    dof = 2

    @cached_property
    def plane_axes(self):
        return np.stack(orthonormal_basis(self.normal))

    def constraints(self, r):
        return ((r - self.origin) @ self.normal)[:, None]

    def position_jacobian(self, r):
        return np.broadcast_to(self.normal, (len(r), 1, 3))

    def closest_point(self, r):
        return r - np.outer((r - self.origin) @ self.normal, self.normal)

    def coordinate(self, r):
        """In-plane position ``(N, 2)`` (m) on ``plane_axes`` from ``origin``."""
        return (r - self.origin) @ self.plane_axes.T

    def point_at(self, uv):
        return self.origin + np.asarray(uv) @ self.plane_axes

    def to_parameters(self):
        return {"normal": _listed(self.normal), "origin": _listed(self.origin),
                "plane_axes": [_listed(a) for a in self.plane_axes]}
