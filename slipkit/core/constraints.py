"""The constraints a grasp point moves on: a hinge's arc, a rail, a plane.

One class per base articulation of contract §3, each owning its geometry
once for recognition, planning and the view:

- ``point_at(coordinate)``: the grasp point (world frame, m) at a coordinate
  along the constraint; ``coordinate(point)`` the way back (the coordinate of
  the point's projection);
- ``tangent_at(coordinate)``: unit direction(s) in which the coordinate grows;
- ``normal_at(coordinate)``: a unit vector perpendicular to the motion (the
  arc's inward normal, a fixed normal of the rail, the plane's ``normal``);
- ``turn(coordinate)``: the handle's rotation since the first coordinate;
- ``to_parameters()`` / ``from_parameters(parameters)``: contract §3's keys.

Coordinates: :class:`Hinge` an angle in rad about ``axis`` from
``zero_direction`` (right-hand rule); :class:`Rail` a travel in m along
``direction`` from ``origin``; :class:`Plane` an in-plane position ``(u, v)``
in m on ``plane_axes`` from ``origin``. A coordinate is a scalar (``(2,)`` for
a plane) or an array of them, ``(N,)`` (``(N, 2)``); points are ``(3,)`` or
``(N, 3)`` to match. Vectors are numpy float arrays in the world frame.

The fields hold the values as recognized or read, so that a result's JSON
comes back byte for byte; axis-like ones are unit (within 10⁻³ when read,
:mod:`slipkit.core.validation`), and :meth:`orthonormal` gives the exactly
orthonormal constraint that planning and the view compute with.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from slipkit.core.errors import SlipkitError
from slipkit.core.rotations import cross, orthonormal_basis, perpendicular, rotations_about_axis


def _listed(vector: ArrayLike) -> list[float]:
    return [float(x) for x in np.asarray(vector, dtype=float)]


def as_unit(vector: ArrayLike) -> np.ndarray:
    """``vector`` over its length, as the result check normalises an axis-like key."""
    array = np.asarray(vector, dtype=float)
    unit_vector: np.ndarray = array / float(np.linalg.norm(array))
    return unit_vector


def _single(coordinate: ArrayLike, single_ndim: int, values: np.ndarray) -> np.ndarray:
    """``values`` (N, ...) as one row when ``coordinate`` was a single coordinate."""
    chosen: np.ndarray = values[0] if np.ndim(coordinate) == single_ndim else values
    return chosen


def _unturned(coordinate: np.ndarray, single_ndim: int) -> np.ndarray:
    rows = 1 if np.ndim(coordinate) == single_ndim else len(coordinate)
    identities: np.ndarray = np.broadcast_to(np.eye(3), (rows, 3, 3)).copy()
    return identities


@dataclass(frozen=True, eq=False)
class Hinge:
    """Axial base: the grasp point turns about ``axis`` (unit) through
    ``center`` (m) at ``radius`` (m); world frame.

    ``zero_direction`` (unit, ⊥ ``axis``) points from the centre to the grasp
    point at angle 0; None where a result does not say (contract-only), which
    leaves angles undefined until :meth:`orthonormal` picks one.
    """

    center: np.ndarray
    axis: np.ndarray
    radius: float
    zero_direction: np.ndarray | None = None

    base: ClassVar[str] = "axial"
    coordinate_kind: ClassVar[str] = "angle_rad"
    dof: ClassVar[int] = 1

    @cached_property
    def _e0(self) -> np.ndarray:
        """``zero_direction``, which angles need."""
        if self.zero_direction is None:
            raise SlipkitError("a hinge without 'zero_direction' has no angle 0: use orthonormal() first",
                               key="parameters.zero_direction")
        return self.zero_direction

    @cached_property
    def _e1(self) -> np.ndarray:
        """``axis x zero_direction``: the direction of angle π/2."""
        e1: np.ndarray = cross(self.axis, self._e0)
        return e1

    def point_at(self, angle: ArrayLike) -> np.ndarray:
        """Grasp point(s) (world, m) at ``angle`` (rad)."""
        points = self.center + self.radius * (
            np.outer(np.cos(angle), self._e0) + np.outer(np.sin(angle), self._e1))
        return _single(angle, 0, points)

    def coordinate(self, point: ArrayLike) -> np.ndarray:
        """Angle (rad, in (-π, π]) of ``point`` (world, m) about ``axis`` from ``zero_direction``."""
        offset = np.asarray(point, dtype=float) - self.center
        angle: np.ndarray = np.arctan2(offset @ self._e1, offset @ self._e0)
        return angle

    def tangent_at(self, angle: ArrayLike) -> np.ndarray:
        """Unit direction(s) of increasing angle at ``angle`` (rad), world."""
        return _single(angle, 0, np.outer(-np.sin(angle), self._e0)
                       + np.outer(np.cos(angle), self._e1))

    def normal_at(self, angle: ArrayLike) -> np.ndarray:
        """Unit direction(s) from the grasp point to the centre at ``angle`` (rad), world."""
        return _single(angle, 0, -np.outer(np.cos(angle), self._e0)
                       - np.outer(np.sin(angle), self._e1))

    def turn(self, angle: ArrayLike) -> np.ndarray:
        """(N, 3, 3) ``world_R``: the handle's rotation about ``axis`` since ``angle[0]``."""
        angle = np.atleast_1d(np.asarray(angle, dtype=float))
        return rotations_about_axis(self.axis, angle - angle[0])

    def orthonormal(self, toward: ArrayLike | None = None) -> "Hinge":
        """This hinge with a unit ``axis`` and ``zero_direction`` exactly ⊥ it; a
        missing ``zero_direction`` points towards ``toward`` (world, m) if given,
        else :func:`~slipkit.core.rotations.perpendicular` to the axis."""
        axis = as_unit(self.axis)
        zero = self.zero_direction
        if zero is None and toward is not None:
            zero = np.asarray(toward, dtype=float) - self.center
            zero = zero - axis * (zero @ axis)
            zero = None if np.linalg.norm(zero) < 1e-9 else zero
        if zero is None:
            zero = perpendicular(axis)
        zero = as_unit(zero)
        zero = zero - axis * (zero @ axis)
        zero /= np.linalg.norm(zero)
        return Hinge(np.asarray(self.center, dtype=float), axis, float(self.radius), zero)

    def to_parameters(self) -> dict[str, Any]:
        """Contract §3's ``axis``, ``center``, ``radius`` (and ``zero_direction`` when set)."""
        parameters: dict[str, Any] = {"axis": _listed(self.axis), "center": _listed(self.center),
                                      "radius": float(self.radius)}
        if self.zero_direction is not None:
            parameters["zero_direction"] = _listed(self.zero_direction)
        return parameters

    @classmethod
    def from_parameters(cls, parameters: dict[str, Any]) -> "Hinge":
        """From checked contract §3 parameters (``axis``, ``center``, ``radius``, maybe ``zero_direction``)."""
        zero = parameters.get("zero_direction")
        return cls(np.asarray(parameters["center"], dtype=float), np.asarray(parameters["axis"], dtype=float),
                   float(parameters["radius"]), None if zero is None else np.asarray(zero, dtype=float))


@dataclass(frozen=True, eq=False)
class Rail:
    """Prismatic base: the grasp point slides along ``direction`` (unit)
    through ``origin`` (m); world frame."""

    origin: np.ndarray
    direction: np.ndarray

    base: ClassVar[str] = "prismatic"
    coordinate_kind: ClassVar[str] = "travel_m"
    dof: ClassVar[int] = 1

    def point_at(self, travel: ArrayLike) -> np.ndarray:
        """Grasp point(s) (world, m) at ``travel`` (m) from ``origin``."""
        return _single(travel, 0, self.origin + np.outer(np.asarray(travel, dtype=float), self.direction))

    def coordinate(self, point: ArrayLike) -> np.ndarray:
        """Travel (m) along ``direction`` from ``origin`` of ``point`` (world, m)."""
        travel: np.ndarray = (np.asarray(point, dtype=float) - self.origin) @ self.direction
        return travel

    def tangent_at(self, travel: ArrayLike) -> np.ndarray:
        """``direction`` at each travel (m)."""
        return _single(travel, 0, np.outer(np.ones(np.size(travel)), self.direction))

    def normal_at(self, travel: ArrayLike) -> np.ndarray:
        """A fixed unit vector ⊥ ``direction`` (the first of
        :func:`~slipkit.core.rotations.orthonormal_basis`) at each travel."""
        return _single(travel, 0, np.outer(np.ones(np.size(travel)), orthonormal_basis(self.direction)[0]))

    def turn(self, travel: ArrayLike) -> np.ndarray:
        """(N, 3, 3) identities: a drawer's handle does not turn."""
        return _unturned(np.atleast_1d(travel), 0)

    def orthonormal(self, toward: ArrayLike | None = None) -> "Rail":
        """This rail with a unit ``direction`` (``toward`` is unused)."""
        return Rail(np.asarray(self.origin, dtype=float), as_unit(self.direction))

    def to_parameters(self) -> dict[str, Any]:
        """Contract §3's ``direction`` and ``origin``."""
        return {"direction": _listed(self.direction), "origin": _listed(self.origin)}

    @classmethod
    def from_parameters(cls, parameters: dict[str, Any]) -> "Rail":
        """From checked contract §3 parameters (``direction``, ``origin``)."""
        return cls(np.asarray(parameters["origin"], dtype=float), np.asarray(parameters["direction"], dtype=float))


@dataclass(frozen=True, eq=False)
class Plane:
    """Planar base: the grasp point stays on the plane through ``origin`` (m)
    perpendicular to ``normal`` (unit); world frame.

    ``plane_axes`` (2, 3): an in-plane orthonormal basis with
    ``plane_axes[0] x plane_axes[1] = normal``; None where a result does not
    say, and then :func:`~slipkit.core.rotations.orthonormal_basis` of the normal.
    """

    origin: np.ndarray
    normal: np.ndarray
    plane_axes: np.ndarray | None = None

    base: ClassVar[str] = "planar"
    coordinate_kind: ClassVar[str] = "plane_m"
    dof: ClassVar[int] = 2

    @cached_property
    def _axes(self) -> np.ndarray:
        if self.plane_axes is not None:
            return np.asarray(self.plane_axes, dtype=float)
        return np.stack(orthonormal_basis(self.normal))

    def point_at(self, uv: ArrayLike) -> np.ndarray:
        """Grasp point(s) (world, m) at in-plane position(s) ``uv`` ((2,) or (N, 2), m)."""
        uv = np.asarray(uv, dtype=float)
        rows = uv.reshape(-1, 2)
        points = self.origin + rows[:, :1] * self._axes[0] + rows[:, 1:] * self._axes[1]
        return _single(uv, 1, points)

    def coordinate(self, point: ArrayLike) -> np.ndarray:
        """In-plane position(s) (m) on ``plane_axes`` from ``origin`` of ``point`` (world, m)."""
        uv: np.ndarray = (np.asarray(point, dtype=float) - self.origin) @ self._axes.T
        return uv

    def tangent_at(self, uv: ArrayLike) -> np.ndarray:
        """``plane_axes`` (2, 3) at each in-plane position: (2, 3) or (N, 2, 3)."""
        rows = np.asarray(uv, dtype=float).reshape(-1, 2)
        return _single(uv, 1, np.broadcast_to(self._axes, (len(rows), 2, 3)).copy())

    def normal_at(self, uv: ArrayLike) -> np.ndarray:
        """The plane's ``normal`` at each in-plane position."""
        rows = np.asarray(uv, dtype=float).reshape(-1, 2)
        return _single(uv, 1, np.outer(np.ones(len(rows)), self.normal))

    def turn(self, uv: ArrayLike) -> np.ndarray:
        """(N, 3, 3) identities: a wiped surface does not turn."""
        return _unturned(np.asarray(uv, dtype=float).reshape(-1, 2), 1)

    def orthonormal(self, toward: ArrayLike | None = None) -> "Plane":
        """This plane with a unit normal, and its ``plane_axes`` (as given, else
        from the normal); ``toward`` is unused."""
        normal = as_unit(self.normal)
        axes = self.plane_axes
        axes = np.stack(orthonormal_basis(normal)) if axes is None else np.asarray(axes, dtype=float)
        return Plane(np.asarray(self.origin, dtype=float), normal, axes)

    def to_parameters(self) -> dict[str, Any]:
        """Contract §3's ``normal``, ``origin`` (and ``plane_axes`` when set)."""
        parameters: dict[str, Any] = {"normal": _listed(self.normal), "origin": _listed(self.origin)}
        if self.plane_axes is not None:
            parameters["plane_axes"] = [_listed(a) for a in self.plane_axes]
        return parameters

    @classmethod
    def from_parameters(cls, parameters: dict[str, Any]) -> "Plane":
        """From checked contract §3 parameters (``normal``, ``origin``, maybe ``plane_axes``)."""
        axes = parameters.get("plane_axes")
        return cls(np.asarray(parameters["origin"], dtype=float), np.asarray(parameters["normal"], dtype=float),
                   None if axes is None else np.asarray(axes, dtype=float))


#: The constraint class of each base (contract §3).
CONSTRAINTS: dict[str, type[Hinge] | type[Rail] | type[Plane]] = {"axial": Hinge, "prismatic": Rail, "planar": Plane}
