"""Grip and friction forces from two pad sensors (paper eq. kinetic1), and the net wrench.

Each pad's force-torque sensor measures the wrench that the pad applies to the grasped
object, in that sensor's own frame, moment about the sensor origin. A pad wrench is a
(N, 6) array ``[fx, fy, fz, mx, my, mz]`` (N, N·m), the column order of the recording's
``left_fx … left_mz``. NaN entries propagate to the samples that need them.

Eq. kinetic1 splits the two readings along an axis into a common part (the net external
load) and an opposite part (squeeze or friction couple):

    F_c = 1/2 (|F_L·x_Lc| + |F_R·x_Rc| - |F_L·x_Lc + F_R·x_Rc|),  c in {friction, grip}

which equals ``min(|a|, |b|)`` when the two projections ``a = F_L·x_Lc`` and
``b = F_R·x_Rc`` have opposite signs and 0 otherwise. With an internal force ``N`` and
an external load ``e`` along the axis, shared equally (``a = -N + e/2``, ``b = N + e/2``),
it gives ``N - |e|/2`` while ``|e| < 2N``: exactly ``N`` only when the external load has
no component along that axis.
"""

from __future__ import annotations

import numpy as np

from recognize.readers.tongs import PadGeometry, TongGeometry


def opposite_component(
    left_force: np.ndarray,
    right_force: np.ndarray,
    left_axis: np.ndarray,
    right_axis: np.ndarray,
) -> np.ndarray:
    """Eq. kinetic1 for one axis: the magnitude read with opposite signs on the pads.

    Args:
        left_force: (N, 3) force of the left pad on the object, left sensor frame, N.
        right_force: (N, 3) force of the right pad on the object, right sensor frame, N.
        left_axis: (3,) unit axis in the left sensor frame.
        right_axis: (3,) unit axis in the right sensor frame, pointing the same way in
            the tong frame as ``left_axis``.

    Returns:
        (N,) F_c >= 0, N.
    """
    left_projection = np.asarray(left_force, dtype=float) @ np.asarray(left_axis, dtype=float)
    right_projection = np.asarray(right_force, dtype=float) @ np.asarray(right_axis, dtype=float)
    return 0.5 * (
        np.abs(left_projection) + np.abs(right_projection) - np.abs(left_projection + right_projection)
    )


def grip_and_friction_forces(
    left_wrench: np.ndarray, right_wrench: np.ndarray, geometry: TongGeometry
) -> tuple[np.ndarray, np.ndarray]:
    """Grip (normal) force F_g and friction force F_f per sample (eq. kinetic1).

    Args:
        left_wrench: (N, 6) left pad wrench on the object, left sensor frame.
        right_wrench: (N, 6) right pad wrench on the object, right sensor frame.
        geometry: the tongs; its pads' ``grip_axis`` and ``friction_axis``.

    Returns:
        ``(grip_force, friction_force)``, each (N,), N; NaN where a wrench is NaN.
    """
    left_force = np.asarray(left_wrench, dtype=float)[:, :3]
    right_force = np.asarray(right_wrench, dtype=float)[:, :3]
    grip_force = opposite_component(
        left_force, right_force, geometry.left.grip_axis, geometry.right.grip_axis
    )
    friction_force = opposite_component(
        left_force, right_force, geometry.left.friction_axis, geometry.right.friction_axis
    )
    return grip_force, friction_force


def _pad_wrench_map(pad: PadGeometry, tong_grasp_point: np.ndarray) -> np.ndarray:
    """(6, 6) ``W`` with ``wrench @ W`` = one pad's ``[force, moment about the grasp
    point]`` in the tong frame, for ``wrench`` (N, 6) in the pad's sensor frame:
    ``F = R f`` and ``M = R m + l x R f`` with ``R = tong_R_sensor`` and the lever
    ``l`` from the grasp point to the sensor origin (tong frame, m)."""
    tong_R_sensor = np.asarray(pad.tong_R_sensor, dtype=float)
    x, y, z = np.asarray(pad.position, dtype=float) - np.asarray(tong_grasp_point, dtype=float)
    lever_cross = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])  # [l]x, so [l]x v = l x v
    wrench_map = np.zeros((6, 6))
    wrench_map[:3, :3] = tong_R_sensor.T
    wrench_map[:3, 3:] = (lever_cross @ tong_R_sensor).T
    wrench_map[3:, 3:] = tong_R_sensor.T
    return wrench_map


def pads_wrench_map(geometry: TongGeometry) -> np.ndarray:
    """(12, 6) ``W`` with ``[left wrench, right wrench] @ W`` = the net ``[force, moment
    about the grasp point]`` in the tong frame (``_pad_wrench_map`` of each pad, stacked);
    read-only. The last geometry's is kept: a batch's recordings share one geometry
    (``readers.tongs`` reads each geometry text once, and geometries are read-only)."""
    if _LAST_MAP[0] is not geometry:
        wrench_map = np.vstack([_pad_wrench_map(geometry.left, geometry.grasp_point),
                                _pad_wrench_map(geometry.right, geometry.grasp_point)])
        wrench_map.flags.writeable = False
        _LAST_MAP[:] = [geometry, wrench_map]  # the geometry held, so that ``is`` cannot match another
    return _LAST_MAP[1]


_LAST_MAP: list = [None, None]


def net_wrench_at_grasp(
    world_R_tong: np.ndarray,
    left_wrench: np.ndarray,
    right_wrench: np.ndarray,
    geometry: TongGeometry,
) -> tuple[np.ndarray, np.ndarray]:
    """Net wrench that both pads apply to the object, at the grasp point, world frame.

    For pad i with force f_i and moment m_i about its sensor origin (sensor frame i),
    at position p_i in the tong frame, and grasp point g (tong frame)::

        F_i = world_R_tong tong_R_sensor_i f_i
        M_i = world_R_tong (tong_R_sensor_i m_i + (p_i - g) x tong_R_sensor_i f_i)

    and the net wrench is ``(F_L + F_R, M_L + M_R)``.

    Args:
        world_R_tong: (N, 3, 3) tong orientation in the world frame per sample.
        left_wrench: (N, 6) left pad wrench, left sensor frame.
        right_wrench: (N, 6) right pad wrench, right sensor frame.
        geometry: the tongs.

    Returns:
        ``(force, moment)``: (N, 3) N and (N, 3) N·m about the grasp point, world
        frame; NaN where an input is NaN.
    """
    # Both pads' readings to the net wrench in the tong frame in one product, then to the world.
    tong_wrench = (np.hstack([np.asarray(left_wrench, dtype=float), np.asarray(right_wrench, dtype=float)])
                   @ pads_wrench_map(geometry))
    world_R_tong = np.asarray(world_R_tong, dtype=float)
    # Each row turned by its R (the transposes made contiguous first: half the product's time).
    world_wrench = tong_wrench.reshape(-1, 2, 3) @ np.ascontiguousarray(np.swapaxes(world_R_tong, 1, 2))
    return world_wrench[:, 0], world_wrench[:, 1]
