"""Interactions: how the tongs may turn relative to the world (paper §III).

Orientations are rotation matrices ``A`` = world_R_tong, ``(N, 3, 3)``. A
virtual rotation ``δπ`` (world frame, rad) changes ``A`` to ``(I + [δπ]x) A``,
so for any tong-frame vector ``ȳ`` and world vector ``x``,
``∂(x·Aȳ)/∂π = (Aȳ x x)ᵀ``; this gives every Φ_π below.

- ``RigidAxial``: the paper's rigid axial model (eqs. 1–4), tongs and door one body.
- ``FixedOrientation``: rigid for prismatic and planar bases: the orientation is fixed.
- ``SlipAxis``: the tongs turn about one axis fixed in the world (eqs. 7–9).
- free: no orientation constraint (``None`` in a ``ConstraintModel``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from recognize.models.base_parts import Arc
from slipkit.core.rotations import (
    align_rotations,
    cross,
    orthonormal_basis,
    rotate_rows,
    skew,
    skew_rows,
    turned_about_axis,
)


def best_turn_about_axis(axis: np.ndarray, world_R_target: np.ndarray, target_R: np.ndarray | None = None) -> np.ndarray:
    """Angles θ maximising ``tr(Rot(axis, θ)ᵀ C)`` for each ``C`` of ``(N, 3, 3)``:
    the turn about ``axis`` that comes closest to each rotation ``C``
    (``C = world_R_target @ target_R`` when ``target_R`` ``(3, 3)`` is given).

    ``tr(Rot(θ)ᵀ C) = tr(C) cos θ + ... `` is maximal at
    ``θ = atan2(tr([axis]xᵀ C), tr((I - axis axisᵀ)ᵀ C))``; both traces are
    linear in ``C``, so with ``C = A R`` each is ``Σ_ij (M Rᵀ)_ij A_ij``:
    one product of the flattened orientations with two 9-vectors.
    """
    Rt = np.eye(3) if target_R is None else target_R.T
    functionals = np.array([skew(axis) @ Rt, Rt - np.outer(axis, axis @ Rt)]).reshape(2, 9)
    sine, cosine = (world_R_target.reshape(-1, 9) @ functionals.T).T
    return np.arctan2(sine, cosine)


@dataclass(frozen=True)
class RigidAxial:
    """Tongs fixed to a door that turns about the ``arc``'s axis.

    ``door_R_tong`` is the tongs' orientation when the door is at angle 0, so
    at angle θ: ``A = Rot(axis, θ) door_R_tong`` and the grasp point is
    ``arc.point_at(θ)``. The paper's parameters follow: ``l̄`` (tong frame,
    grasp point → centre, length = radius) and ``t̄`` (tong frame, ⊥ l̄, ⊥ axis).

    The closest consistent pose minimises, over θ,
    ``|r - r*(θ)|² / position_scale² + angle(A, A*(θ))² / orientation_scale²``
    (scales: the recording's measurement-error levels), solved in closed form
    from the quadratic approximation of both terms about their own minima.
    """

    arc: Arc
    door_R_tong: np.ndarray
    position_scale_m: float
    orientation_scale_rad: float

    @property
    def l_bar(self):
        return -self.arc.radius * self.door_R_tong.T @ self.arc.zero_direction

    @property
    def t_bar(self):
        return self.door_R_tong.T @ cross(self.arc.axis, self.arc.zero_direction)

    def constraints(self, r, A):
        a_l, a_t = np.moveaxis(rotate_rows(A, np.column_stack([self.l_bar, self.t_bar])), 2, 0)
        return np.column_stack([r + a_l - self.arc.center, a_l @ self.arc.axis, a_t @ self.arc.axis])

    def jacobians(self, r, A):
        a_lt = np.swapaxes(rotate_rows(A, np.column_stack([self.l_bar, self.t_bar])), 1, 2)  # (N, 2, 3): A l̄, A t̄
        n = len(r)
        phi_r = np.zeros((n, 5, 3))
        phi_r[:, :3, :] = np.eye(3)
        # The rows (A ȳ x axis)ᵀ of both at once: (A ȳ)ᵀ [axis]x.
        phi_pi = np.concatenate([-skew_rows(a_lt[:, 0]), a_lt @ skew(self.arc.axis)], axis=1)
        return phi_r, phi_pi

    def angles(self, r, A):
        """The door angle of the closest consistent pose of each sample (rad)."""
        # The hinge angle (``Hinge.coordinate``) and the distance from the axis, from one
        # projection on the arc's plane: (zero_direction, axis x zero_direction).
        arc = self.arc
        planar = (r - arc.center) @ np.array([arc.zero_direction, cross(arc.axis, arc.zero_direction)]).T
        theta_position = np.arctan2(planar[:, 1], planar[:, 0])
        in_plane = np.hypot(planar[:, 0], planar[:, 1])
        theta_orientation = best_turn_about_axis(arc.axis, A, self.door_R_tong.T)
        w_position = in_plane * self.arc.radius / self.position_scale_m**2
        w_orientation = 1.0 / self.orientation_scale_rad**2
        gap = (theta_orientation - theta_position + np.pi) % (2.0 * np.pi) - np.pi  # wrapped to [-π, π)
        return theta_position + gap * w_orientation / (w_position + w_orientation)

    def closest_pose(self, r, A):
        theta = self.angles(r, A)
        return self.arc.point_at(theta), turned_about_axis(self.arc.axis, theta, self.door_R_tong)


@dataclass(frozen=True)
class FixedOrientation:
    """The tongs keep one orientation ``world_R_fixed`` (columns b1, b2, b3).

    Φ: ``[a2·b3, a3·b1, a1·b2]`` with ``a_k`` the columns of ``A``: zero at
    ``A = world_R_fixed`` and independent to first order.
    """

    world_R_fixed: np.ndarray

    _PAIRS = ((1, 2), (2, 0), (0, 1))  # (column of A, column of the fixed frame)

    def constraints(self, r, A):
        B = self.world_R_fixed
        return np.column_stack([A[:, :, i] @ B[:, j] for i, j in self._PAIRS])

    def jacobians(self, r, A):
        B = self.world_R_fixed
        phi_pi = np.stack([cross(A[:, :, i], B[:, j]) for i, j in self._PAIRS], axis=1)
        return np.zeros_like(phi_pi), phi_pi

    def closest_pose(self, r, A):
        return None, np.broadcast_to(self.world_R_fixed, A.shape).copy()


@dataclass(frozen=True)
class SlipAxis:
    """The tongs' axis ``tong_axis`` (tong frame) stays on ``world_axis``.

    Φ (eqs. 7–8): ``[u·(A s̄), v·(A s̄)]`` with ``u, v`` ⊥ ``world_axis``
    (eq. 9, u ⊥ v, holds by construction). Rotation about the axis is free.
    """

    tong_axis: np.ndarray
    world_axis: np.ndarray

    @cached_property
    def _uv(self):
        return orthonormal_basis(self.world_axis)

    def constraints(self, r, A):
        s_world = rotate_rows(A, self.tong_axis)
        u, v = self._uv
        return np.column_stack([s_world @ u, s_world @ v])

    def jacobians(self, r, A):
        s_world = rotate_rows(A, self.tong_axis)
        phi_pi = np.stack([cross(s_world, e) for e in self._uv], axis=1)
        return np.zeros_like(phi_pi), phi_pi

    def closest_pose(self, r, A):
        """The orientations turned the least way that puts ``s̄`` on the world
        axis. The prismatic, planar and axial slip models share this part and
        ask it for the same orientations: the last answer is kept (read-only)
        with a copy of its orientations and given again for equal ones."""
        last = self.__dict__.get("_last_closest")
        if last is not None and last[0].shape == A.shape and np.array_equal(last[0], A):
            return None, last[1]
        A_star = align_rotations(rotate_rows(A, self.tong_axis), self.world_axis) @ A
        A_star.setflags(write=False)
        object.__setattr__(self, "_last_closest", (A.copy(), A_star))
        return None, A_star
