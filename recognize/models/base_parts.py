"""Base articulations: where the grasp point may go (paper §III).

Each part holds its fitted parameters and answers, for grasp-point positions
``r`` ``(N, 3)`` in the world frame (m):

- ``constraints(r)``: the paper's Φ equations for the point, ``(N, k)``;
- ``position_jacobian(r)``: Φ_r = ∂Φ/∂r, ``(N, k, 3)``;
- ``closest_point(r)``: the nearest position consistent with the constraint;
- and, from :mod:`slipkit.core.constraints` (whose classes these extend),
  ``coordinate(r)``: where along the constraint a point is (angle, travel,
  in-plane position), ``point_at(coordinate)`` the way back, and
  ``to_parameters()``: the contract's parameter keys (§3).

A base part on its own is the *free* interaction model (orientation
unconstrained). ``dof`` is the grasp point's number of degrees of freedom.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from slipkit.core.constraints import Hinge, Rail
from slipkit.core.constraints import Plane as SurfacePlane
from slipkit.core.rotations import orthonormal_frame, row_norms


def _remembered(part, r, compute):
    """``compute(r)``, or the last answer of ``part`` where ``r`` equals the points it
    was for: the base test, the evidence and the result each ask a fitted part for
    the closest points of the same evaluation rows. The answer is read-only (it is
    handed out again), with a copy of its points."""
    r = np.asarray(r, dtype=float)
    last = part.__dict__.get("_last_closest")
    if last is not None and last[0].shape == r.shape and np.array_equal(last[0], r):
        return last[1]
    points = compute(r)
    points.setflags(write=False)
    object.__setattr__(part, "_last_closest", (r.copy(), points))
    return points


@dataclass(frozen=True)
class Arc(Hinge):
    """Axial base: the point turns about ``axis`` through ``center`` at ``radius``.

    Φ (eqs. 5–6): ``[(d - r)·n, ||d - r|| - l]``. The paper prints eq. 6 as
    ``||d - r|| - l²``; we read it as ``||d - r|| - l`` so both equations are
    in metres (the zero set is the same). Where the grasp point is at an
    angle, and the way back, are :class:`slipkit.core.constraints.Hinge`'s.
    """

    def constraints(self, r):
        offset = self.center - r
        return np.stack([offset @ self.axis, row_norms(offset) - self.radius], axis=1)

    def position_jacobian(self, r):
        offset = self.center - r
        jacobian = np.empty((len(r), 2, 3))
        jacobian[:, 0, :] = -self.axis
        jacobian[:, 1, :] = offset / -row_norms(offset)[:, None]
        return jacobian

    def in_plane_direction(self, r):
        """Unit radial directions centre → r projected on the arc's plane, ``(N, 3)``."""
        offset = r - self.center
        radial = offset - (offset @ self.axis)[:, None] * self.axis
        return radial / row_norms(radial)[:, None]

    def closest_point(self, r):
        return _remembered(self, r, lambda r: self.center + self.radius * self.in_plane_direction(r))


@dataclass(frozen=True)
class Line(Rail):
    """Prismatic base: the point slides along ``direction`` through ``origin``.

    Φ: ``[a1·(r - o), a2·(r - o)]`` with ``a1, a2`` completing ``direction``
    to an orthonormal frame.
    """

    @cached_property
    def _normals(self):
        return orthonormal_frame(self.direction)[:2]

    def constraints(self, r):
        return (r - self.origin) @ self._normals.T

    def position_jacobian(self, r):
        return np.broadcast_to(self._normals, (len(r), 2, 3))

    def closest_point(self, r):
        return _remembered(self, r, lambda r: self.origin + self.coordinate(r)[:, None] * self.direction)


@dataclass(frozen=True)
class Plane(SurfacePlane):
    """Planar base: the point stays on the plane through ``origin`` ⊥ ``normal``.

    Φ: ``[n·(r - o)]``. ``plane_axes`` is always set here (from the normal),
    so that the result names the basis its in-plane coordinates are on.
    """

    def __post_init__(self):
        if self.plane_axes is None:
            object.__setattr__(self, "plane_axes", orthonormal_frame(self.normal)[:2])

    def constraints(self, r):
        return ((r - self.origin) @ self.normal)[:, None]

    def position_jacobian(self, r):
        return np.broadcast_to(self.normal, (len(r), 1, 3))

    def closest_point(self, r):
        return r - ((r - self.origin) @ self.normal)[:, None] * self.normal
