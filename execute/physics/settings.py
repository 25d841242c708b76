"""What a physics rollout assumes: the contact settings, the handle and the pass/fail tolerances.

Contact settings are chosen for friction that holds (MuJoCo's soft contacts
creep by design): elliptic friction cones, ``impratio`` 10, three no-slip
iterations, rolling and torsional friction off (``condim`` 3: a handle turning
about its own axis between flat pads is held by the *sliding* coefficient), and
a 1 ms timestep with contact time constants at least twice the step. The creep
that remains is measured with every rollout (:mod:`execute.physics.creep`).

The handle and the mechanism's resistance are the planner's own grip
assumptions (:class:`execute.grip.GripSettings`: 10 N load at the handle,
0.3 N·m to turn it in the fingers, 0.015 m radius, 0.5 kg handle) unless set
here: a rollout tries a plan in the world the plan was made for.

Gravity is off: the planner's load model has none (the mechanism resists with
its friction loss only), and a wiped block is pressed onto its surface by a
constant force instead, whatever the surface's slope.
"""

from __future__ import annotations

from dataclasses import dataclass

from execute.checks.slip_hand import HAND_TURN_TOLERANCE_DEG
from robots.grippers import Fingers

#: The two ways of moving the hand: a weld to a mocap body, or the whole arm.
MODES = ("hand", "arm")


@dataclass(frozen=True)
class RolloutSettings:
    """Every number a rollout uses, SI units.

    ``None`` for ``load_force_N``, ``handle_torque_Nm``, ``handle_radius_m``,
    ``handle_mass_kg`` and ``mu``: the planner's (``execute.grip``) default, or
    for ``mu`` the plan's own (``metrics.grip_force_N.mu``).
    """

    timestep_s: float = 0.001
    impratio: float = 10.0
    noslip_iterations: int = 3
    contact_timeconst_s: float = 0.004   # pad and finger-coupling solref time constant (>= 2 timesteps)
    pad_solimp: tuple = (0.9, 0.95, 0.001)  # MuJoCo default impedance
    hand_timeconst_s: float = 0.02       # the weld to the planned pose: the arm's compliance (see hand_mass_kg)
    settle_s: float = 0.2                # grip closes on the handle before the plan starts
    record_hz: float = 100.0             # rate of the recorded series
    # the handle and the mechanism (None: the planner's assumption)
    load_force_N: float | None = None
    handle_torque_Nm: float | None = None
    handle_radius_m: float | None = None
    handle_mass_kg: float | None = None
    mu: float | None = None
    handle_half_length_m: float = 0.06
    joint_damping: float = 0.0           # N·m·s/rad or N·s/m on the mechanism's joint
    block_surface_mu: float = 0.5        # block on its surface; press force = load / this
    block_thickness_m: float = 0.005     # a slab on the surface, within the planner's 1 cm clearance to it
    post_stiffness_N_m: float = 500.0    # the block's handle on a sprung post along the normal
    post_damping_N_s_m: float = 20.0
    # the gripper: its pads and fingers (robots.grippers: the Franka Hand's rubber fingertips)
    fingers: Fingers = Fingers()
    finger_mass_kg: float = 0.2          # heavy enough for stiff pad contacts (MuJoCo scales by mass)
    finger_damping: float = 2.0          # N·s/m on the finger slides: no chatter
    hand_mass_kg: float = 0.7            # with hand_timeconst_s: ~1900 N/m translational stiffness
    hand_inertia_kgm2: float = 0.01      #   and ~28 N·m/rad rotational: a Cartesian impedance
    # the verdict
    angle_tolerance_deg: float = 3.0     # door or crank angle against the plan
    travel_tolerance_m: float = 0.005    # drawer travel or wiped position against the plan
    slip_tolerance_deg: float = 5.0      # handle turn in the hand against the plan (slip)
    rigid_tolerance_deg: float = 2.0     # handle turn in the hand (rigid: near zero)
    hand_turn_tolerance_deg: float = HAND_TURN_TOLERANCE_DEG  # slip: the hand's own turn about the slip axis
    drift_tolerance_m: float = 0.01      # handle drift along its axis in the hand
    environment_tolerance_N: float = 5.0  # the robot touching the door, frame, drawer, cabinet, surface
    lost_distance_m: float = 0.01        # handle axis this far from the grasp point: lost
    lost_contact_s: float = 0.05         # a pad without contact this long: lost
    creep_hold_s: float = 0.3            # the static hold that measures creep
    # arm mode
    arm_kp: float = 2500.0               # computed-torque gains, 1/s^2 and 1/s: 50 rad/s, critically damped
    arm_kv: float = 100.0


def resolved(settings: RolloutSettings, plan_mu: float | None) -> RolloutSettings:
    """``settings`` with every ``None`` filled in: the planner's grip assumptions
    (:class:`execute.grip.GripSettings`) and, for ``mu``, the plan's own
    (``plan_mu``), else the planner's default."""
    from dataclasses import replace

    from execute.grip import GripSettings

    grip = GripSettings()
    return replace(
        settings,
        load_force_N=grip.load_force_N if settings.load_force_N is None else settings.load_force_N,
        handle_torque_Nm=grip.handle_torque_Nm if settings.handle_torque_Nm is None else settings.handle_torque_Nm,
        handle_radius_m=grip.handle_radius_m if settings.handle_radius_m is None else settings.handle_radius_m,
        handle_mass_kg=grip.handle_mass_kg if settings.handle_mass_kg is None else settings.handle_mass_kg,
        mu=settings.mu if settings.mu is not None else (plan_mu or grip.default_mu))
