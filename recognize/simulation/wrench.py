"""Forces of a simulated tong demonstration: the net wrench on the object and
its split into the two pad sensors' readings.

Quasi-static: the wrench the tongs apply to the object at the grasp point
balances the constraint's reaction (smooth random Lagrange multipliers times
the true constraint's reaction directions) and the mechanism's resistance
(Coulomb plus viscous, along the motion). Moments follow the interaction:
a rigid grasp passes moments in any direction; a slipping grasp passes none
about the slip axis but the pads' friction couple T = 2 mu_k N r_h, opposing
the handle's rotation in the grasp; a free (ball-joint) handle passes none.

Pad model (the paper's eq. kinetic1 assumptions): point contacts at the
sensor origins; each pad carries half the external force; the squeeze N
pushes the left pad along -grip axis and the right along +grip axis; the
internal tangential force f acts along -friction axis on the left pad and
+friction axis on the right, so it makes the couple f (r_R - r_L) x x_f about
the grasp point. Whatever net moment the pad forces do not make, the pad
sensors' own moments make, half each. Eq. kinetic1 then reads
F_g = N - |e_y|/2 and F_f = |f| - |e_x|/2 (e: the external force in the tong
frame): exactly mu_k only when the load along the pads is small, as in reality.

People raise their grip with the load (grip-load coupling): the squeeze is at
least what keeps the handle in the pads' static friction cones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from recognize.simulation.motion import Motion, smooth_noise
from slipkit.core.rotations import orthonormal_basis, unit

SPEED_AT_REST_M_S = 0.005        # below this the mechanism's Coulomb friction fades (smoothly)
SLIP_RATE_AT_REST_RAD_S = np.radians(1.0)  # below this the pads' friction is partly static


@dataclass(frozen=True)
class Wrench:
    """Noise-free forces, one row per sample; world frame, at the grasp point."""

    force: np.ndarray              # (N, 3) net force the tongs apply to the object, N
    moment: np.ndarray             # (N, 3) net moment about the grasp point, N·m
    grip_force: np.ndarray         # (N,) squeeze N of the pads, N
    internal_friction: np.ndarray  # (N,) signed f: +f along the friction axis on the right pad, N
    motion_direction: np.ndarray   # (N, 3) unit direction of the grasp point's motion
    drive_force: np.ndarray        # (N,) force along motion_direction, N


def motion_directions(t: np.ndarray, grasp: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit motion direction and speed; at rest, the direction of the nearest motion."""
    velocity = np.gradient(grasp, t, axis=0)
    speed = np.linalg.norm(velocity, axis=1)
    moving = speed > 1e-3 * max(speed.max(), 1e-12)
    index = np.arange(len(t))
    nearest = np.interp(index, index[moving], index[moving]).round().astype(int)
    return unit(velocity[nearest]), speed


def mechanism_resistance(speed: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Coulomb-plus-viscous resistance the drive must overcome, N (>= 0)."""
    coulomb_N, damping_N_s_m = rng.uniform(0.5, 2.0), rng.uniform(0.0, 4.0)
    return coulomb_N * np.tanh(speed / SPEED_AT_REST_M_S) + damping_N_s_m * speed


def smooth_level(t, rng, low, high, variation) -> np.ndarray:
    """A slowly varying random level: mean in [low, high], smooth variation."""
    return rng.uniform(low, high) + variation * smooth_noise(t, rng)[:, 0]


def grip_forces(t, rng, grip_range_N) -> np.ndarray:
    low, high = grip_range_N
    mean = rng.uniform(low, high)
    return np.clip(mean * (1.0 + 0.15 * smooth_noise(t, rng)[:, 0]), low, high)


def friction_ratio_profile(scenario, t, rng) -> np.ndarray | None:
    """Signed f / N over time for rigid and free grasps (None for slip: kinetic)."""
    if scenario.interaction == "slip":
        return None
    sign = rng.choice([-1.0, 1.0])
    if scenario.interaction == "rigid":  # anything a static grasp allows, below mu_s N
        return sign * np.clip(smooth_level(t, rng, 0.0, 0.85 * scenario.mu_s, 0.03), 0.0, None)
    return sign * np.clip(smooth_level(t, rng, 0.05, 0.1, 0.01), 0.03, 0.12)


def slip_friction(scenario, motion: Motion, grip) -> np.ndarray:
    """Kinetic friction of a slipping grasp, opposing the handle's rotation in it, N."""
    return -scenario.mu_k * grip * np.tanh(motion.handle_slip_rate / SLIP_RATE_AT_REST_RAD_S)


def internal_friction(scenario, motion: Motion, grip, profile, tong_force) -> np.ndarray:
    """Signed internal tangential force f of the pads, N.

    Rigid: the profile's f, limited so that neither pad leaves its static
    friction cone (|f| + |e_x|/2 <= 0.95 mu_s (N - |e_y|/2)). Free: the tong
    arms still shear the handle a little, so that eq. kinetic1 reads 0.03-0.12
    of N (the paper: free demonstrations read mu_k "consistently higher than
    zero"): the lesser-loaded pad carries that, the other also the external
    load along the friction axis. ``tong_force``: net force in the tong frame.
    """
    if profile is None:
        return slip_friction(scenario, motion, grip)
    external_x, external_y = np.abs(tong_force[:, 0]), np.abs(tong_force[:, 1])
    if scenario.interaction == "rigid":
        limit = np.maximum(0.95 * scenario.mu_s * (grip - 0.5 * external_y) - 0.5 * external_x, 0.0)
        return np.sign(profile) * np.minimum(np.abs(profile) * grip, limit)
    return np.sign(profile) * (np.abs(profile) * grip + 0.5 * external_x)


def required_grip(tong_force, mu_s) -> np.ndarray:
    """Squeeze a person keeps so that the load cannot pull the handle out of the
    pads (grip-load coupling, safety margin 1.3, plus 1 N), N."""
    tangential = np.hypot(tong_force[:, 0], tong_force[:, 2])
    return 0.5 * np.abs(tong_force[:, 1]) + 1.3 * tangential / (2.0 * mu_s) + 1.0


def reaction_moments(t, rng, directions: list[np.ndarray], scale_Nm: float) -> np.ndarray:
    """Smooth random moments spanned by ``directions`` (each (3,) or (N, 3))."""
    total = np.zeros((len(t), 3))
    for direction in directions:
        level = smooth_level(t, rng, -scale_Nm, scale_Nm, 0.3 * scale_Nm)
        total += level[:, None] * np.broadcast_to(direction, (len(t), 3))
    return total


def net_wrench(scenario, motion: Motion, t, rng, grip_range_N, couple_per_friction_m) -> Wrench:
    """Net wrench on the object at the grasp point, in the world frame.

    The squeeze is drawn in ``grip_range_N`` and raised where the load needs
    more (:func:`required_grip`); the wrench is then computed again with it,
    since a slipping grasp's friction couple enters the moment balance.
    ``couple_per_friction_m``: the pads' couple about tong z per newton of
    internal friction (2 r_h for the default tongs).
    """
    drawn_grip = grip_forces(t, rng, grip_range_N)
    profile = friction_ratio_profile(scenario, t, rng)
    state = rng.bit_generator.state
    grip = drawn_grip
    for _ in range(2):
        rng.bit_generator.state = state  # the same random loads on both passes
        couple_friction = slip_friction(scenario, motion, grip) if profile is None else np.zeros(len(t))
        force, moment, direction, drive = _external_wrench(
            scenario, motion, t, rng, couple_per_friction_m * couple_friction)
        tong_force = np.einsum("nji,nj->ni", motion.world_R_tong, force)
        needed = np.maximum(drawn_grip, required_grip(tong_force, scenario.mu_s))
        if np.array_equal(needed, grip):
            break
        grip = needed
    friction = internal_friction(scenario, motion, grip, profile, tong_force)
    return Wrench(force, moment, grip, friction, direction, drive)


def _external_wrench(scenario, motion: Motion, t, rng, couple_Nm):
    """Force, moment, motion direction and drive for a given slip couple (about tong z)."""
    couple = couple_Nm[:, None] * motion.world_R_tong[:, :, 2]
    direction, speed = motion_directions(t, motion.grasp_position)
    resistance = mechanism_resistance(speed, rng)
    eye = np.eye(3)
    if scenario.base == "axial":
        axis = unit(scenario.hinge_axis)
        radial = unit(motion.grasp_position - np.asarray(scenario.center_m, float))
        reaction = (smooth_level(t, rng, -2.0, 2.0, 0.7)[:, None] * radial
                    + smooth_level(t, rng, -1.5, 1.5, 0.5)[:, None] * axis)
        moment_directions = [radial, np.cross(axis, radial)]
        moment = _interaction_moment(scenario, t, rng, moment_directions + [axis], couple,
                                     motion.world_R_tong[:, :, 2], moment_directions)
        # Moment balance about the hinge: r F_t + axis·M = r * resistance (in the sense of motion).
        drive = resistance - (moment @ axis) / scenario.radius_m * np.sign(
            np.einsum("ni,ni->n", direction, np.cross(axis, radial)))
    elif scenario.base == "prismatic":
        e1, e2 = orthonormal_basis(unit(scenario.direction))
        reaction = (smooth_level(t, rng, -2.0, 2.0, 0.7)[:, None] * e1
                    + smooth_level(t, rng, -2.0, 2.0, 0.7)[:, None] * e2)
        moment = _interaction_moment(scenario, t, rng, list(eye), couple,
                                     motion.world_R_tong[:, :, 2], None)
        drive = resistance
    else:
        normal = unit(scenario.normal)
        press = np.clip(smooth_level(t, rng, 2.0, 8.0, 1.0), 0.5, None)  # a contact only pushes
        reaction = -press[:, None] * normal
        moment = _interaction_moment(scenario, t, rng, list(eye), couple,
                                     motion.world_R_tong[:, :, 2], None)
        # Sliding the object over the surface: Coulomb friction under the press.
        drive = rng.uniform(0.2, 0.5) * press * np.tanh(speed / SPEED_AT_REST_M_S) + resistance
    return reaction + drive[:, None] * direction, moment, direction, drive


def _interaction_moment(scenario, t, rng, rigid_directions, couple, slip_axes, slip_perpendicular):
    """Net moment per interaction; ``couple`` is the pads' friction couple (world)."""
    if scenario.interaction == "rigid":
        return reaction_moments(t, rng, rigid_directions, 0.15)
    if scenario.interaction == "free":
        return np.zeros((len(t), 3))
    if slip_perpendicular is None:
        slip_perpendicular = list(orthonormal_basis(slip_axes[0]))
    return reaction_moments(t, rng, slip_perpendicular, 0.12) + couple


def pad_wrenches(world_R_tong, force, moment, grip, friction, geometry: dict) -> dict[str, np.ndarray]:
    """The twelve pad columns (contract §1) for a net wrench and internal forces."""
    tong_force = np.einsum("nji,nj->ni", world_R_tong, force)
    tong_moment = np.einsum("nji,nj->ni", world_R_tong, moment)
    grasp = np.asarray(geometry["grasp_point"], float)
    pads = {}
    for side, sign in (("left", -1.0), ("right", 1.0)):
        pad = geometry[side]
        tong_R_pad = Rotation.from_quat(pad["quaternion"]).as_matrix()
        grip_axis = tong_R_pad @ np.asarray(pad["grip_axis"], float)
        friction_axis = tong_R_pad @ np.asarray(pad["friction_axis"], float)
        pad_force = 0.5 * tong_force + sign * (grip[:, None] * grip_axis + friction[:, None] * friction_axis)
        lever = np.asarray(pad["position"], float) - grasp
        pads[side] = (tong_R_pad, pad_force, np.cross(lever, pad_force))
    own_moment = 0.5 * (tong_moment - pads["left"][2] - pads["right"][2])
    columns = {}
    for side, (tong_R_pad, pad_force, _) in pads.items():
        for name, vector in (("f", pad_force), ("m", own_moment)):
            sensor = vector @ tong_R_pad  # rows: tong_R_pad^T v
            for k, axis_name in enumerate("xyz"):
                columns[f"{side}_{name}{axis_name}"] = sensor[:, k]
    return columns
