"""A tool the user gives: the held point placed by hand, for a bare flange or another gripper.

An arm from a URDF that ends in a flange (a UR10's ``tool0``) holds at the flange
itself unless told otherwise. :func:`with_tool` places the held point at
``frame_T_tool`` in the arm's tool frame (``--tool-offset X Y Z [--tool-rpy R P Y]``):
the tool axes keep their meaning (x the slip axis, y the finger travel, z the
approach), turned by the roll, pitch and yaw. The gripper between the flange and the
held point is not in the URDF, so it becomes a stand-in: a cylinder along the tool's
approach axis, as long as the offset (from :data:`STAND_IN_MIN_M`), which the environment check keeps clear of the
door or drawer (``execute.environment_check``) and the view draws.

Units: m, rad. Frames: ``frame_T_tool`` in the URDF frame ``arm.tool_frame``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robots.exceptions import RobotsError

#: Shortest offset given a stand-in gripper, m: execute.environment's cylinder stops
#: its tip clearance (0.03 m) short of the held point.
STAND_IN_MIN_M = 0.05


def tool_placement(offset_m, rpy_rad=(0.0, 0.0, 0.0)):
    """``frame_T_tool`` (pin.SE3) from a translation (m) and roll, pitch, yaw (rad, fixed x-y-z axes)."""
    import pinocchio as pin

    values = np.array([*offset_m, *rpy_rad], dtype=float)
    if values.shape != (6,) or not np.all(np.isfinite(values)):
        raise RobotsError(f"--tool-offset/--tool-rpy: three finite numbers each, got {list(offset_m)} "
                          f"{list(rpy_rad)}", key="--tool-offset")
    if np.linalg.norm(values[:3]) > 1.0:
        raise RobotsError(f"--tool-offset {list(offset_m)}: more than 1 m from the flange (metres expected)",
                          key="--tool-offset")
    return pin.SE3(pin.rpy.rpyToMatrix(*values[3:]), values[:3])


def with_tool(arm, frame_T_tool):
    """``arm`` holding at ``frame_T_tool`` (pin.SE3 in ``arm.tool_frame``) with a stand-in gripper.

    A new :class:`robots.arms.Arm` (the given one, cached by ``load_arm``, is left as it
    is): its tool frame moved, its reach measured again.
    """
    from robots.arms import TOOL_FRAME_NAME, _reach

    model = arm.model.copy()
    tool = model.frames[arm.tool_frame_id]
    assert tool.name == TOOL_FRAME_NAME
    parent = model.frames[model.getFrameId(arm.tool_frame)]
    tool.placement = parent.placement * frame_T_tool
    model.frames[arm.tool_frame_id] = tool
    length = float(np.linalg.norm(frame_T_tool.translation))
    stand_in = length >= STAND_IN_MIN_M
    gripper = (f"stand-in gripper, held point {length:.3f} m from {arm.tool_frame} (--tool-offset)" if stand_in
               else f"held point {length:.3f} m from {arm.tool_frame} (--tool-offset), too close for a gripper")
    spec = dataclasses.replace(arm.spec, tool_offset_m=length, gripper=gripper,
                               gripper_in_urdf=arm.spec.gripper_in_urdf and not stand_in)
    reach = _reach(model, arm.tool_frame_id, arm.shoulder_position, np.random.default_rng(0))
    return dataclasses.replace(arm, model=model, frame_T_tool=frame_T_tool, spec=spec, gripper=gripper,
                               reach_m=reach)
