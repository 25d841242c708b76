"""What slipkit knows about an arm beyond its URDF: the tuned arms' specs, and a generic one.

Tool axes: ``z`` the approach, ``y`` the finger travel, ``x`` the slip axis
(:mod:`robots.arms`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robots.exceptions import RobotsError


@dataclass(frozen=True)
class ArmSpec:
    """What slipkit knows about an arm beyond its URDF.

    ``frame_R_tool`` maps tool axes (approach z, finger travel y, slip axis x)
    to the URDF frame ``tool_frame``; ``tool_offset_m`` is the distance from
    that frame to the held point along the tool's approach axis.
    """

    name: str                      # the example_robot_data name
    tool_frame: str                # frame of the URDF the tool is given in
    tool_offset_m: float           # held point along the approach axis, m
    frame_R_tool: tuple            # 3x3 rows: tool axes in tool_frame
    locked_joints: tuple = ()      # joint names locked in the reduced model
    locked_values: tuple = ()      # their positions (m or rad); None: the reference posture's
    reference_posture: tuple | None = None  # rad; None: the SRDF's reference
    gripper: str = ""              # what the gripper is, for the docs
    gripper_in_urdf: bool = True   # False: execute.environment models it as a cylinder
    self_collision_pairs_note: str = "SRDF"


_IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

ARM_SPECS: dict[str, ArmSpec] = {
    # Franka Hand: fingers travel along panda_hand's y; panda_hand_tcp lies
    # 0.1034 m along its z, between the fingertips.
    "panda": ArmSpec(
        name="panda",
        tool_frame="panda_hand",
        tool_offset_m=0.1034,
        frame_R_tool=_IDENTITY,
        locked_joints=("panda_finger_joint1", "panda_finger_joint2"),
        locked_values=(0.02, 0.02),
        gripper="Franka Hand (from the URDF), fingers locked 0.02 m open",
    ),
    # UR5 flange tool0: z out of the flange. A modelled 2F-85-like parallel
    # gripper, held point 0.15 m out, fingers travelling along tool0's y.
    "ur5": ArmSpec(
        name="ur5",
        tool_frame="tool0",
        tool_offset_m=0.15,
        frame_R_tool=_IDENTITY,
        reference_posture=(0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0),
        gripper="modelled parallel gripper, TCP 0.15 m from tool0 (no mesh)",
        gripper_in_urdf=False,
    ),
    # xArm7 flange link_eef: z out of the flange. The xArm Gripper's TCP is
    # 0.172 m out; fingers travelling along link_eef's y.
    "xarm7": ArmSpec(
        name="xarm7",
        tool_frame="link_eef",
        tool_offset_m=0.172,
        frame_R_tool=_IDENTITY,
        gripper="modelled xArm Gripper, TCP 0.172 m from link_eef (no mesh)",
        gripper_in_urdf=False,
    ),
}

#: Names :func:`load_arm` accepts, the default first.
ARM_NAMES: tuple[str, ...] = tuple(ARM_SPECS)
DEFAULT_ARM = "panda"


def generic_spec(name: str, model, tool_frame: str | None, slip_axis=None) -> ArmSpec:
    """A spec for an arm slipkit has no tuned data for.

    Tool frame: ``tool_frame`` if given, else the first of ``tool0``, a frame
    whose name says tcp/eef/ee/tool, or the last body frame; the held point at
    that frame's origin. Slip axis: ``slip_axis`` (in that frame), else the
    frame's x; approach: the frame's z made perpendicular to it. Finger and
    gripper joints (by name) are locked where the reference posture has them.
    """
    names = [frame.name for frame in model.frames]
    if tool_frame is None:
        hints = ("tcp", "eef", "ee_link", "end_effector", "tool", "hand", "flange")
        tool_frame = next((n for n in ["tool0"] + [n for h in hints for n in names if h in n.lower()]
                           if n in names), None)
        if tool_frame is None:
            bodies = [f.name for f in model.frames if f.type == __import__("pinocchio").FrameType.BODY]
            tool_frame = bodies[-1]
    elif tool_frame not in names:
        raise RobotsError(f"robot '{name}': no frame '{tool_frame}' in its model "
                          f"(frames: {', '.join(names[1:])})", key=name)
    x = np.array([1.0, 0.0, 0.0]) if slip_axis is None else np.asarray(slip_axis, dtype=float)
    if x.shape != (3,) or not np.all(np.isfinite(x)) or np.linalg.norm(x) < 1e-9:
        raise RobotsError(f"robot '{name}': --slip-axis must be a non-zero 3-vector: {slip_axis}",
                          key="slip_axis")
    x = x / np.linalg.norm(x)
    z = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    z = z - (z @ x) * x
    z /= np.linalg.norm(z)
    frame_R_tool = np.column_stack([x, np.cross(z, x), z])
    locked = [n for n in model.names[1:] if "finger" in n.lower() or "gripper" in n.lower()]
    return ArmSpec(name=name, tool_frame=tool_frame, tool_offset_m=0.0,
                   frame_R_tool=tuple(map(tuple, frame_R_tool)), locked_joints=tuple(locked),
                   locked_values=tuple(None for _ in locked),
                   gripper="the URDF's own (or none), held point at the tool frame")
