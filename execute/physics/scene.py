"""The MuJoCo model of a rollout: the mechanism with its handle, the environment, and the gripper.

Everything is placed in the world frame of the result. The gripper is the
arm's two fingers with pads: a hand body (in hand mode on a free joint,
welded to a mocap body that follows the planned tool pose; in arm mode the
arm's last link, see :mod:`execute.physics.arm`) whose two fingers slide
along the tool's y (the finger travel), coupled like the real hand's mimic
joint (a joint equality), squeezed by one force-controlled motor on their
tendon: ``ctrl`` is the normal force of each pad, N. The pads' friction is
the plan's ``mu``, with priority over the handle's; rolling and torsional
friction are off (``condim`` 3).

Collision classes (contype / conaffinity bits): the handle (2) touches only
the pads; the environment (4) touches the pads, the fingers and the hand,
and never itself; a block (8) also rests on its surface.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from execute.physics.mechanism import Mechanism, surface_distance
from robots.grippers import FRANKA_HAND_BOX

HANDLE, ENVIRONMENT, BLOCK = 2, 4, 8


@dataclass(frozen=True)
class Handle:
    """The handle and the grip as the planner assumed them (resolved from
    :class:`~execute.physics.settings.RolloutSettings`)."""
    radius_m: float
    mu: float


def _v(vector) -> str:
    return " ".join(f"{float(x):.9g}" for x in np.ravel(vector))


def _quat(R: np.ndarray) -> str:
    """MuJoCo's quaternion (w, x, y, z) of the rotation matrix ``R``."""
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(R).as_quat()
    return _v([w, x, y, z])


def _box(box, body_T_world: np.ndarray, contype: int, conaffinity: int) -> str:
    T = body_T_world @ box.world_T_box
    return (f'<geom name="{box.name}" type="box" size="{_v(box.size / 2)}" pos="{_v(T[:3, 3])}" '
            f'quat="{_quat(T[:3, :3])}" contype="{contype}" conaffinity="{conaffinity}" rgba=".7 .6 .5 1"/>')


def _mechanism_body(mechanism: Mechanism, handle: Handle, settings) -> str:
    """The moving body: joint, handle capsule, moving boxes, inertia at the handle."""
    if mechanism.kind == "hinge":
        origin, limited = mechanism.anchor, mechanism.joint_range
        joint = (f'<joint name="mechanism" type="hinge" axis="{_v(mechanism.axis)}" '
                 f'frictionloss="{mechanism.friction_loss:.9g}" damping="{settings.joint_damping:.9g}" '
                 f'range="{_v(limited)}" limited="true"/>')
    elif mechanism.kind == "slide":
        origin = mechanism.handle_point
        joint = (f'<joint name="mechanism" type="slide" axis="{_v(mechanism.axis)}" '
                 f'frictionloss="{mechanism.friction_loss:.9g}" damping="{settings.joint_damping:.9g}" '
                 f'range="{_v(mechanism.joint_range)}" limited="true"/>')
    else:
        origin, joint = mechanism.handle_point, '<freejoint name="mechanism"/>'
    body_T_world = np.eye(4)
    body_T_world[:3, 3] = -np.asarray(origin)
    centre = mechanism.handle_point - origin
    half = settings.handle_half_length_m * mechanism.handle_axis
    grip = [f'<geom name="handle" type="capsule" fromto="{_v(centre - half)} {_v(centre + half)}" '
            f'size="{handle.radius_m:.9g}" friction="{handle.mu:.9g} 0 0" condim="3" '
            f'contype="{HANDLE}" conaffinity="0" rgba=".2 .2 .2 1"/>',
            f'<site name="handle" pos="{_v(centre)}" quat="{_quat(handle_frame(mechanism))}"/>']
    parts = [joint, f'<inertial pos="{_v(centre)}" mass="{mechanism.mass_kg:.9g}" diaginertia="1e-4 1e-4 1e-4"/>']
    parts += [_box(box, body_T_world, ENVIRONMENT, 0) for box in mechanism.boxes if box.moving]
    if mechanism.kind == "block":
        parts.append(_block(mechanism, handle, centre, settings))
        grip = [_post(mechanism, centre, settings), *grip, "</body>"]
    return f'<body name="mechanism" pos="{_v(origin)}">{"".join(parts + grip)}</body>'


def _post(mechanism: Mechanism, centre: np.ndarray, settings) -> str:
    """Opens the handle's body on a block: a sprung slide along the surface normal, so that
    a hand held a millimetre high or low does not fight the surface (a wipe's hand keeps
    to the plane within the planner's tolerance, not exactly)."""
    return (f'<body name="post"><joint name="post" type="slide" axis="{_v(mechanism.axis)}" '
            f'stiffness="{settings.post_stiffness_N_m:.9g}" damping="{settings.post_damping_N_s_m:.9g}"/>'
            f'<inertial pos="{_v(centre)}" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>')


def _block(mechanism: Mechanism, handle: Handle, centre: np.ndarray, settings) -> str:
    """The wiped block: a slab ``block_thickness_m`` thick on its surface (the handle stands on a
    post that nothing touches). Thinner than the planner's clearance to the surface, it lies where
    the plan keeps every part of the robot away from, whichever way the handle points."""
    far = surface_distance(mechanism)
    half = settings.block_thickness_m / 2
    R = np.column_stack([*mechanism.plane_axes(), mechanism.axis])
    pos = centre + mechanism.axis * (far - half)
    mu = mechanism.friction_loss
    return (f'<geom name="block" type="box" size="0.08 0.08 {half:.9g}" '
            f'pos="{_v(pos)}" quat="{_quat(R)}" friction="{mu:.9g} 0 0" condim="3" priority="2" '
            f'contype="{BLOCK | ENVIRONMENT}" conaffinity="0" rgba=".5 .6 .7 1"/>')


def handle_frame(mechanism: Mechanism) -> np.ndarray:
    """(3, 3) world: the handle's frame at the start, x along its axis."""
    from slipkit.core.rotations import perpendicular

    x = mechanism.handle_axis
    y = perpendicular(x)
    return np.column_stack([x, y, np.cross(x, y)])


def _tool_box(box, attributes: str) -> str:
    return f'<geom name="{box.name}" type="box" size="{_v(box.half_size)}" pos="{_v(box.centre)}" {attributes}/>'


def hand_geom(gripper=None) -> str:
    """The hand's body (tool frame): the planner's stand-in cylinder where the URDF has no
    gripper (``gripper``, a :class:`robots.grippers.StandInGripper`), else the Franka Hand's box."""
    touches = f'contype="0" conaffinity="{ENVIRONMENT}" rgba=".8 .8 .8 1"'
    if gripper is None:
        return _tool_box(FRANKA_HAND_BOX, touches)
    far, near = gripper.span_m
    return f'<geom name="hand" type="cylinder" fromto="0 0 {far:.9g} 0 0 {near:.9g}" size="{gripper.radius_m:.9g}" {touches}/>'


def gripper_body(world_T_tool: np.ndarray, handle: Handle, settings, free: bool = True, gripper=None) -> str:
    """The hand at the tool pose (tool frame = body frame) with its two fingers and pads
    (:class:`robots.grippers.Fingers`); ``gripper`` the stand-in the plan was checked with, if any."""
    fingers = settings.fingers
    pad = (f'friction="{handle.mu:.9g} 0 0" condim="3" priority="1" margin="0.001" gap="0.001" '
           f'solref="{settings.contact_timeconst_s:.9g} 1" solimp="{_v(settings.pad_solimp)}" '
           f'contype="0" conaffinity="{HANDLE | ENVIRONMENT}" rgba=".9 .5 .1 1"')
    parts = []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        pad_box, finger_box = fingers.pad(handle.radius_m, sign), fingers.finger(handle.radius_m, sign)
        parts.append(
            f'<body name="finger_{side}">'
            f'<joint name="finger_{side}" type="slide" axis="0 {-sign:g} 0" range="-0.03 {handle.radius_m:.9g}" '
            f'limited="true" damping="{settings.finger_damping:.9g}"/>'
            f'<inertial pos="0 {pad_box.centre[1]:.9g} -0.02" mass="{settings.finger_mass_kg:.9g}" '
            f'diaginertia="1e-5 1e-5 1e-5"/>'
            + _tool_box(replace(pad_box, name=f"pad_{side}"), pad)
            + _tool_box(replace(finger_box, name=f"finger_{side}"),
                        f'contype="0" conaffinity="{ENVIRONMENT}" rgba=".8 .8 .8 1"')
            + '</body>')
    joint = '<freejoint name="hand"/>' if free else ""
    return (f'<body name="hand" pos="{_v(world_T_tool[:3, 3])}" quat="{_quat(world_T_tool[:3, :3])}">{joint}'
            f'<inertial pos="0 0 -0.07" mass="{settings.hand_mass_kg:.9g}" '
            f'diaginertia="{_v([settings.hand_inertia_kgm2] * 3)}"/>'
            f'{hand_geom(gripper)}<site name="grasp"/>{"".join(parts)}</body>')


def gripper_extras(settings, actuators: str = "") -> str:
    """The fingers' mimic coupling, their tendon and the squeeze motor (ctrl: N per pad,
    always ``ctrl[0]``), then ``actuators`` (arm mode: the joints')."""
    mimic_ref = f'solref="{settings.contact_timeconst_s:.9g} 1"'
    return (f'<joint joint1="finger_left" joint2="finger_right" {mimic_ref}/></equality>'
            f'<tendon><fixed name="grip"><joint joint="finger_left" coef="1"/>'
            f'<joint joint="finger_right" coef="1"/></fixed></tendon>'
            f'<actuator><motor name="grip" tendon="grip" gear="1" ctrlrange="0 10000" ctrllimited="true"/>'
            f'{actuators}</actuator>')


def scene_xml(mechanism: Mechanism, handle: Handle, world_T_tool0: np.ndarray, settings, arm=None,
              gripper=None) -> str:
    """MJCF of the scene. Hand mode: the tool starts at ``world_T_tool0`` (4, 4) on the
    handle, welded to a mocap body; ``gripper`` the plan's stand-in (:func:`hand_geom`). Arm mode:
    ``arm`` is ``(assets, body, actuators)``, MJCF of the arm with the gripper already on its tool
    link (:mod:`execute.physics.arm`)."""
    fixed = "".join(_box(box, np.eye(4), ENVIRONMENT, BLOCK) for box in mechanism.boxes if not box.moving)
    if arm is None:
        assets, actuators = "", ""
        hand = (f'<body name="target" mocap="true" pos="{_v(world_T_tool0[:3, 3])}" '
                f'quat="{_quat(world_T_tool0[:3, :3])}"/>{gripper_body(world_T_tool0, handle, settings, gripper=gripper)}')
        weld = f'<weld body1="target" body2="hand" solref="{settings.hand_timeconst_s:.9g} 1"/>'
    else:
        assets, hand, actuators = arm
        weld = ""
    return (
        f'<mujoco model="slipkit rollout"><compiler angle="radian"/>'
        f'<option timestep="{settings.timestep_s:.9g}" cone="elliptic" impratio="{settings.impratio:.9g}" '
        f'noslip_iterations="{settings.noslip_iterations}" gravity="0 0 0" integrator="implicitfast"/>'
        f'<asset>{assets}</asset>'
        f'<worldbody>{fixed}{_mechanism_body(mechanism, handle, settings)}{hand}</worldbody>'
        f'<equality>{weld}{gripper_extras(settings, actuators)}</mujoco>')
