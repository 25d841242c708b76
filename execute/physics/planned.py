"""The motion a trajectory file promises, in the world frame: what a rollout tries and checks against.

From a trajectory dict (contract §4, checked by
:func:`slipkit.core.validation.check_trajectory`): the tool pose at every
sample by forward kinematics of the written ``q`` (Pinocchio, the URDF the
trajectory names, joints not named at the model's neutral value), the grip
force (``grip_force_N``, as written: a trajectory edited by hand is tried as
written), the friction coefficient the plan assumed, and the tool's slip
axis (``tool_slip_axis``, else the tool frame's x: the handle lies across
the fingers along it, ``robots.arms``), and the stand-in gripper the plan was
checked with where the URDF has none (``gripper``, :mod:`robots.grippers`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from execute.exceptions import ExecuteError
from execute.pull_cone import turn_about
from robots.grippers import StandInGripper
from slipkit.core.validation import check_trajectory


@dataclass(frozen=True)
class PlannedMotion:
    """Frames: ``world_T_tool`` (N, 4, 4) the grasp point with the tool's axes
    (x the slip axis, y the finger travel, z the approach); ``world_T_base``
    (4, 4) the arm's root frame."""

    strategy: str
    t: np.ndarray                 # (N,) s, starting at 0
    q: np.ndarray                 # (N, n) rad, the named joints
    joint_names: list
    world_T_tool: np.ndarray      # (N, 4, 4)
    world_T_base: np.ndarray      # (4, 4)
    grip_force_N: np.ndarray      # (N,) per pad
    mu: float | None              # the plan's friction coefficient, if it says
    urdf_path: str
    tool_frame: str
    frame_T_tool: np.ndarray      # (4, 4)
    tool_slip_axis: np.ndarray    # (3,) tool frame: the handle's axis across the fingers
    slip_bounded: bool = False    # slip: the hand turns by the cone's schedule (``metrics.slip.bounded_by_cone``)
    gripper: StandInGripper | None = None   # the stand-in the plan was checked with (key ``gripper``), if any

    @property
    def world_handle_axis(self) -> np.ndarray:
        """(3,) world: the handle's axis at the start (the slip axis, held across the fingers)."""
        return self.world_T_tool[0, :3, :3] @ self.tool_slip_axis

    @property
    def duration_s(self) -> float:
        return float(self.t[-1] - self.t[0])

    def hand_turn_rad(self, world_axis: np.ndarray) -> np.ndarray:
        """(N,) the tool's turn about ``world_axis`` since the first sample, rad (signed)."""
        return turn_about(self.world_T_tool[:, :3, :3], world_axis)


def _pose(pose: dict) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(np.asarray(pose["quaternion"], float)).as_matrix()
    T[:3, 3] = np.asarray(pose["position"], float)
    return T


def urdf_path(trajectory: dict, source: str) -> str:
    """The URDF file the trajectory names: relative to example-robot-data's
    ``robots/`` folder (contract §4), or a path to the user's own file."""
    name = trajectory["urdf"]
    if os.path.isfile(name):
        return os.path.realpath(name)
    from example_robot_data.robots_loader import getModelPath

    try:
        path = os.path.join(getModelPath(name), name)
    except Exception:  # the loaders raise several types for an unknown path
        path = ""
    if not os.path.isfile(path):
        raise ExecuteError(f"{source}: key 'urdf': no such model file: {name!r}", file=source, key="urdf")
    return os.path.realpath(path)


def tool_poses(path: str, trajectory: dict, source: str) -> np.ndarray:
    """(N, 4, 4) world tool poses by forward kinematics of ``trajectory['q']``."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    index = []
    for name in trajectory["joint_names"]:
        if not model.existJointName(name):
            raise ExecuteError(f"{source}: key 'joint_names': {name!r} is not a joint of {path}",
                               file=source, key="joint_names")
        index.append(model.joints[model.getJointId(name)].idx_q)
    frame = trajectory["tool"]["frame"]
    if not model.existFrame(frame):
        raise ExecuteError(f"{source}: key 'tool.frame': {frame!r} is not a frame of {path}",
                           file=source, key="tool.frame")
    frame_id = model.getFrameId(frame)
    world_T_base, frame_T_tool = _pose(trajectory["base_placement"]), _pose(trajectory["tool"])
    q_full = pin.neutral(model)
    poses = []
    for q in np.asarray(trajectory["q"], float):
        q_full[index] = q
        pin.framesForwardKinematics(model, data, q_full)
        poses.append(world_T_base @ data.oMf[frame_id].homogeneous @ frame_T_tool)
    return np.array(poses)


def planned_motion(trajectory: dict, source: str = "trajectory") -> PlannedMotion:
    """The :class:`PlannedMotion` of a trajectory dict (contract §4 plus ``grip_force_N``)."""
    check_trajectory(trajectory, source)
    if trajectory.get("grip_force_N") is None:
        raise ExecuteError(f"{source}: key 'grip_force_N': a rollout needs the grip force the plan commands",
                           file=source, key="grip_force_N")
    path = urdf_path(trajectory, source)
    t = np.asarray(trajectory["t"], float)
    metrics = trajectory.get("metrics") or {}
    mu = (metrics.get("grip_force_N") or {}).get("mu")
    return PlannedMotion(
        strategy=trajectory["strategy"], t=t - t[0], q=np.asarray(trajectory["q"], float),
        joint_names=list(trajectory["joint_names"]), world_T_tool=tool_poses(path, trajectory, source),
        world_T_base=_pose(trajectory["base_placement"]),
        grip_force_N=np.asarray(trajectory["grip_force_N"], float),
        mu=float(mu) if mu else None, urdf_path=path, tool_frame=trajectory["tool"]["frame"],
        frame_T_tool=_pose(trajectory["tool"]), tool_slip_axis=_slip_axis(trajectory, source),
        slip_bounded=bool((metrics.get("slip") or {}).get("bounded_by_cone")),
        gripper=StandInGripper.from_dict(trajectory.get("gripper")))


def _slip_axis(trajectory: dict, source: str) -> np.ndarray:
    axis = np.asarray(trajectory.get("tool_slip_axis") or [1.0, 0.0, 0.0], float)
    if axis.shape != (3,) or not np.all(np.isfinite(axis)) or np.linalg.norm(axis) < 1e-9:
        raise ExecuteError(f"{source}: key 'tool_slip_axis': expected a 3-vector", file=source,
                           key="tool_slip_axis")
    return axis / np.linalg.norm(axis)
