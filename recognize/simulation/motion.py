"""Kinematics of a simulated tong demonstration: where the grasp point goes and
how the tongs turn while it does.

All vectors are in the world frame, angles in rad, times in s. The handle is a
cylinder held across the pads; its axis is the tong z axis (perpendicular to the
grip axis y and to the friction axis x of the default tong geometry).

A person's hand does not follow a textbook profile: the constraint coordinate
follows a minimum-jerk progression, warped in time (a hesitation) and wobbled by
low-frequency sinusoids that vanish, with their slope, at the ends; short rests
frame the motion, as in real recordings that start and stop with the hand still.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from slipkit.core.profiles import minimum_jerk
from slipkit.core.rotations import orthonormal_basis, unit


@dataclass(frozen=True)
class Motion:
    """Noise-free kinematics, one row per sample."""

    grasp_position: np.ndarray     # (N, 3) grasp point in the world frame, m
    world_R_tong: np.ndarray       # (N, 3, 3) tong orientation in the world frame
    coordinate: np.ndarray         # axial: door angle (rad); prismatic: travel (m); planar: (N, 2) in-plane (m)
    handle_slip_rad: np.ndarray    # (N,) signed rotation of the handle in the grasp about tong z, rad
    handle_slip_rate: np.ndarray   # (N,) its rate, rad/s (handle relative to tongs, about tong z)


def rotations_about(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """``(N, 3, 3)`` rotations by ``angles`` (rad) about one unit ``axis``."""
    return Rotation.from_rotvec(np.outer(angles, axis)).as_matrix()


def smooth_noise(t: np.ndarray, rng: np.random.Generator, dims: int = 1,
                 max_frequency_hz: float = 0.8, components: int = 3) -> np.ndarray:
    """Zero-mean smooth random signal of unit RMS per column, ``(N, dims)``.

    Sum of a few sinusoids of random low frequency and phase: the slow
    variation of a human's effort, not sensor noise.
    """
    frequencies = rng.uniform(0.1, max_frequency_hz, size=(components, dims))
    phases = rng.uniform(0.0, 2.0 * np.pi, size=(components, dims))
    weights = rng.uniform(0.5, 1.0, size=(components, dims))
    signal = np.sum(weights[None] * np.sin(2.0 * np.pi * frequencies[None] * t[:, None, None]
                                           + phases[None]), axis=1)
    return signal / np.sqrt(0.5 * np.sum(weights**2, axis=0))[None]


def human_progression(t: np.ndarray, rng: np.random.Generator, rest_s: float,
                      wobble: float = 0.02) -> np.ndarray:
    """Smooth progression from 0 to 1 with rests at both ends, ``(N,)``."""
    duration = t[-1] - t[0]
    rest_start, rest_end = np.minimum(rest_s * rng.uniform(0.5, 1.5, 2), 0.15 * duration)
    tau = (t - t[0] - rest_start) / (duration - rest_start - rest_end)
    tau = np.clip(tau, 0.0, 1.0)
    # A monotone time warp (derivative 1 + h cos > 0): the hand slows and speeds up.
    hesitation, cycles = rng.uniform(0.0, 0.6), rng.integers(1, 3)
    warped = tau + hesitation * np.sin(2.0 * np.pi * cycles * tau) / (2.0 * np.pi * cycles)
    envelope = np.sin(np.pi * tau) ** 2
    shake = smooth_noise(tau * duration, rng, max_frequency_hz=1.2)[:, 0]
    return minimum_jerk(warped) + wobble * envelope * shake


def planar_path(progress: np.ndarray, patch_m: float, kind: str,
                rng: np.random.Generator) -> np.ndarray:
    """In-plane path ``(N, 2)`` starting at (0, 0) and spanning about ``patch_m``."""
    half = 0.5 * patch_m
    aspect = rng.uniform(0.6, 1.0)
    angle = 2.0 * np.pi * progress
    if kind == "circle":
        start = rng.uniform(0.0, 2.0 * np.pi)
        loops = rng.choice([1.0, 1.25, 1.5])
        u = half * (np.cos(start + loops * angle) - np.cos(start))
        v = aspect * half * (np.sin(start + loops * angle) - np.sin(start))
    elif kind == "figure8":
        u = half * np.sin(angle)
        v = aspect * half * np.sin(2.0 * angle)
    elif kind == "wipe":
        strokes = rng.integers(2, 4)
        u = half * np.sin(strokes * angle)
        v = aspect * patch_m * progress
    else:
        raise ValueError(kind)
    return np.column_stack([u, v])


def slip_progression(t, door_progress, rng, rest_s) -> np.ndarray:
    """How far the slip has gone (0 to 1): mostly while the object moves."""
    own = human_progression(t, rng, rest_s)
    return 0.75 * door_progress + 0.25 * own


def axial_positions(center, axis, zero_direction, radius_m, angles) -> np.ndarray:
    side = np.cross(axis, zero_direction)
    return center + radius_m * (np.cos(angles)[:, None] * zero_direction
                                + np.sin(angles)[:, None] * side)


def wander_rotations(t: np.ndarray, rng: np.random.Generator, amplitude_rad: float) -> np.ndarray:
    """Smooth 3-axis orientation wander starting at identity, ``(N, 3, 3)``."""
    rotvec = amplitude_rad * smooth_noise(t, rng, dims=3, max_frequency_hz=0.6)
    rotvec -= rotvec[0]
    return Rotation.from_rotvec(rotvec).as_matrix()


def drift_rotations(t, rng, rest_s, drift_rad: float) -> np.ndarray:
    """Slow grasp drift about a random tong-frame axis, ``(N, 3, 3)`` (applied on the right)."""
    axis = unit(rng.normal(size=3))
    return rotations_about(axis, drift_rad * human_progression(t, rng, rest_s, wobble=0.0))


def frame_from(approach: np.ndarray, handle: np.ndarray) -> np.ndarray:
    """Tong orientation with z along the handle and x as close as possible to
    ``approach`` (the direction the tongs point, from the hand to the handle)."""
    z = unit(handle)
    x = approach - (approach @ z) * z
    if np.linalg.norm(x) < 1e-6:
        x = orthonormal_basis(z)[0]
    x = unit(x)
    return np.column_stack([x, np.cross(z, x), z])


def default_tong_rotation(scenario) -> np.ndarray:
    """A plausible start orientation: tongs pointing at the handle from the
    user's side, handle across the pads (along the slip axis for slip)."""
    slip = scenario.interaction == "slip"
    if scenario.base == "axial":
        axis, zero = unit(scenario.hinge_axis), unit(scenario.zero_direction)
        # The door moves towards the user, so the tongs point against that motion.
        approach = -np.sign(scenario.swing_deg or 1.0) * np.cross(axis, zero)
        return frame_from(approach, axis)
    if scenario.base == "prismatic":
        direction = unit(scenario.direction)
        handle = (unit(scenario.slip_axis) if slip and scenario.slip_axis is not None
                  else orthonormal_basis(direction)[0])
        return frame_from(-direction, handle)
    normal = unit(scenario.normal)
    if slip:
        return frame_from(orthonormal_basis(normal)[0], normal)
    return frame_from(-normal, orthonormal_basis(normal)[0])


def _sideways(direction: np.ndarray) -> np.ndarray:
    """A unit vector across ``direction``, horizontal (world z up) where it can be."""
    side = np.cross(direction, [0.0, 0.0, 1.0])
    return unit(side) if np.linalg.norm(side) > 1e-6 else orthonormal_basis(direction)[0]


def constraint_motion(scenario, t: np.ndarray, world_R_start: np.ndarray,
                      plane_axes: np.ndarray | None, rng: np.random.Generator) -> Motion:
    """Grasp point on the true constraint and tong orientation per interaction."""
    n = len(t)
    progress = human_progression(t, rng, scenario.rest_s)
    slip_rad = np.radians(scenario.slip_deg)
    handle_turn = np.zeros(n)  # handle's rotation in the world about its hinge, rad
    if scenario.base == "axial":
        axis = unit(scenario.hinge_axis)
        coordinate = np.radians(scenario.swing_deg) * progress
        grasp = axial_positions(np.asarray(scenario.center_m, float), axis,
                                unit(scenario.zero_direction), scenario.radius_m, coordinate)
        handle_turn = coordinate
    elif scenario.base == "prismatic":
        axis = unit(scenario.direction)
        coordinate = scenario.travel_m * progress
        grasp = np.asarray(scenario.origin_m, float) + coordinate[:, None] * axis
        if scenario.rail_bend_deg > 0:  # a rail bent sideways by this much over the travel: s^2 / 2R off the line
            radius = scenario.travel_m / np.radians(scenario.rail_bend_deg)
            grasp = grasp + np.outer(coordinate**2 / (2.0 * radius), _sideways(axis))
    else:
        axis = unit(scenario.normal)
        coordinate = planar_path(progress, scenario.patch_m, scenario.planar_path, rng)
        grasp = np.asarray(scenario.origin_m, float) + coordinate @ plane_axes

    slip = np.zeros(n)
    if scenario.interaction == "rigid":
        drift = drift_rotations(t, rng, scenario.rest_s, np.radians(scenario.rigid_drift_deg))
        world_R_tong = rotations_about(axis, handle_turn) @ world_R_start @ drift
    elif scenario.interaction == "slip":
        slip_axis = world_R_start[:, 2]
        sigma = slip_progression(t, progress, rng, scenario.rest_s)
        if scenario.base == "axial":
            # The hand lags behind the door: the handle turns in the grasp the door's way.
            turn = np.sign(scenario.swing_deg or 1.0) * slip_rad * sigma
            world_R_tong = rotations_about(axis, handle_turn - turn) @ world_R_start
            slip = turn * float(axis @ slip_axis)
        else:
            tong_turn = rng.choice([-1.0, 1.0]) * slip_rad * sigma
            world_R_tong = rotations_about(slip_axis, tong_turn) @ world_R_start
            slip = -tong_turn
    else:
        follow = rng.uniform(0.0, 0.5) * handle_turn  # partly turning with the door
        wander = wander_rotations(t, rng, np.radians(scenario.free_wander_deg))
        world_R_tong = wander @ rotations_about(axis, follow) @ world_R_start
    return Motion(grasp, world_R_tong, coordinate, slip, np.gradient(slip, t))


def random_direction(rng: np.random.Generator, weights=(0.4, 0.4, 0.2)) -> np.ndarray:
    """Vertical, horizontal or oblique unit vector (a world frame with z up),
    random sign; vertical and horizontal ones tilted by up to 2 deg, as built."""
    kind = rng.choice(3, p=np.asarray(weights) / np.sum(weights))
    if kind == 0:
        vector = np.array([0.0, 0.0, 1.0])
    elif kind == 1:
        azimuth = rng.uniform(0.0, 2.0 * np.pi)
        vector = np.array([np.cos(azimuth), np.sin(azimuth), 0.0])
    else:
        elevation = rng.uniform(np.radians(15.0), np.radians(65.0))
        azimuth = rng.uniform(0.0, 2.0 * np.pi)
        vector = np.array([np.cos(elevation) * np.cos(azimuth),
                           np.cos(elevation) * np.sin(azimuth), np.sin(elevation)])
    if kind < 2:
        tilt = unit(np.cross(vector, rng.normal(size=3))) * np.radians(rng.uniform(0.0, 2.0))
        vector = Rotation.from_rotvec(tilt).apply(vector)
    return rng.choice([-1.0, 1.0]) * vector


def random_perpendicular(axis: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    e1, e2 = orthonormal_basis(axis)
    angle = rng.uniform(0.0, 2.0 * np.pi)
    return np.cos(angle) * e1 + np.sin(angle) * e2


def _turned(world_R_tong: np.ndarray, rng, about_z_deg: float, tilt_deg: float) -> np.ndarray:
    """Random approach angle (about tong z) and, unless zero, a tilt of the handle."""
    turned = world_R_tong @ rotations_about(np.array([0.0, 0.0, 1.0]),
                                            np.radians([rng.uniform(-about_z_deg, about_z_deg)]))[0]
    if tilt_deg > 0:
        tilt = unit(rng.normal(size=3)) * np.radians(rng.uniform(0.0, tilt_deg))
        turned = Rotation.from_rotvec(tilt).as_matrix() @ turned
    return turned


def random_constraint_fields(base: str, interaction: str, rng: np.random.Generator,
                             envelope: bool) -> dict:
    """Random constraint geometry, slip and start orientation (Scenario fields)."""
    slip = interaction == "slip"
    place = rng.uniform([-0.6, -0.6, 0.3], [0.6, 0.6, 1.4])
    subtle_slip = rng.uniform(10.0, 20.0)
    if base == "axial":
        axis = random_direction(rng)
        zero = random_perpendicular(axis, rng)
        crank = not envelope and rng.random() < 0.2
        radius = rng.uniform(0.1, 0.2) if crank else rng.uniform(0.2, 0.6)
        swing = 360.0 if crank else (rng.uniform(25.0, 40.0) if envelope else rng.uniform(40.0, 100.0))
        swing *= rng.choice([-1.0, 1.0])
        if envelope:
            slip_deg = subtle_slip
        elif crank:  # the handle spins in the grasp; the wrist turns only 20-90 deg
            slip_deg = 360.0 - rng.uniform(20.0, 90.0)
        else:
            slip_deg = min(rng.uniform(30.0, 90.0), abs(swing))
        fields = dict(hinge_axis=axis, center_m=place, radius_m=radius, swing_deg=swing,
                      zero_direction=zero)
        approach = -np.sign(swing) * np.cross(axis, zero)
        if slip:
            handle = axis
        else:  # bar along the hinge, across it, or anything in the door's plane
            beta = rng.choice([0.0, np.pi / 2, rng.uniform(0.0, np.pi)], p=[0.5, 0.3, 0.2])
            handle = np.cos(beta) * axis + np.sin(beta) * zero
    elif base == "prismatic":
        direction = random_direction(rng, weights=(0.2, 0.6, 0.2))
        slip_axis = (random_perpendicular(direction, rng) if rng.random() < 0.6
                     else unit(rng.normal(size=3)))
        fields = dict(direction=direction, origin_m=place,
                      travel_m=rng.uniform(0.06, 0.1) if envelope else rng.uniform(0.1, 0.4),
                      slip_axis=slip_axis if slip else None)
        slip_deg = subtle_slip if envelope else rng.uniform(20.0, 60.0)
        approach, handle = -direction, slip_axis if slip else random_perpendicular(direction, rng)
    else:
        normal = random_direction(rng, weights=(0.6, 0.25, 0.15))
        fields = dict(normal=normal, origin_m=place,
                      patch_m=rng.uniform(0.04, 0.1) if envelope else rng.uniform(0.1, 0.3),
                      # Not "circle": a circle traced on a plane is, in pose and
                      # force alike, a crank; a planar demonstration covers an area.
                      planar_path=str(rng.choice(["figure8", "wipe"])))
        slip_deg = subtle_slip if envelope else rng.uniform(20.0, 90.0)
        if slip:  # knob along the normal, tongs held beside it
            approach, handle = random_perpendicular(normal, rng), normal
        else:  # tongs reaching down at 20-60 deg onto a bar, jaws either side of it
            along = random_perpendicular(normal, rng)
            dip = np.radians(rng.uniform(20.0, 60.0))
            approach = np.cos(dip) * along - np.sin(dip) * normal
            handle = np.cross(approach, np.cross(normal, along))
    world_R_tong = _turned(frame_from(approach, handle), rng, 25.0, 0.0 if slip else 10.0)
    fields.update(slip_deg=slip_deg,
                  tong_quaternion=tuple(Rotation.from_matrix(world_R_tong).as_quat()))
    return {key: (tuple(value) if isinstance(value, np.ndarray) else value)
            for key, value in fields.items()}
