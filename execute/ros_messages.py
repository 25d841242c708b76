"""A trajectory as ROS 2 messages, built with rosbags' typestore (no ROS needed).

Messages are built as the ROS 2 Humble definitions give them (rosbags'
``Stores.ROS2_HUMBLE``; MoveIt's ``moveit_msgs`` are registered here from their
Humble ``.msg`` text, which rosbags does not ship), so a field is written only if
the message defines it, with its type:

- ``trajectory_msgs/msg/JointTrajectory``: ``header`` (``stamp``, ``frame_id``:
  the arm's base link), ``joint_names``, ``points`` (``positions``,
  ``velocities``, ``accelerations`` per sample, ``effort`` empty,
  ``time_from_start``);
- ``moveit_msgs/msg/DisplayTrajectory``: ``model_id`` (the URDF's robot name, which
  RViz's trajectory display checks), one ``RobotTrajectory`` holding that
  JointTrajectory, and ``trajectory_start``, the robot state at the first sample;
- ``tf2_msgs/msg/TFMessage`` for ``/tf_static``: the world to the arm's base link
  (``base_placement``) and the tool frame to ``slipkit_tool``, the held point
  (``tool``);
- ``std_msgs/msg/Float64``: the commanded grip force, N, one per sample.

:func:`plain` turns a message into plain lists and dictionaries (for YAML).
Times: ``stamp_ns`` is the trajectory's start, integer nanoseconds since the
Unix epoch (``slipkit plan --stamp``, else now; 0 in a YAML file means "on
receipt" to ``joint_trajectory_controller``).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

#: The held point's frame in ``/tf_static`` (the reduced model's name for it, robots.arms).
TOOL_FRAME = "slipkit_tool"
#: The frame the base placement is given in.
WORLD_FRAME = "world"

#: moveit_msgs (ROS 2 Humble, moveit_msgs 2.2) and the one type it needs that
#: rosbags lacks (object_recognition_msgs/ObjectType), for DisplayTrajectory.
MOVEIT_DEFINITIONS = {
    "object_recognition_msgs/msg/ObjectType": "string key\nstring db\n",
    "moveit_msgs/msg/CollisionObject": """std_msgs/Header header
geometry_msgs/Pose pose
string id
object_recognition_msgs/ObjectType type
shape_msgs/SolidPrimitive[] primitives
geometry_msgs/Pose[] primitive_poses
shape_msgs/Mesh[] meshes
geometry_msgs/Pose[] mesh_poses
shape_msgs/Plane[] planes
geometry_msgs/Pose[] plane_poses
string[] subframe_names
geometry_msgs/Pose[] subframe_poses
byte ADD=0
byte REMOVE=1
byte APPEND=2
byte MOVE=3
byte operation
""",
    "moveit_msgs/msg/AttachedCollisionObject": """string link_name
moveit_msgs/CollisionObject object
string[] touch_links
trajectory_msgs/JointTrajectory detach_posture
float64 weight
""",
    "moveit_msgs/msg/RobotState": """sensor_msgs/JointState joint_state
sensor_msgs/MultiDOFJointState multi_dof_joint_state
moveit_msgs/AttachedCollisionObject[] attached_collision_objects
bool is_diff
""",
    "moveit_msgs/msg/RobotTrajectory": """trajectory_msgs/JointTrajectory joint_trajectory
trajectory_msgs/MultiDOFJointTrajectory multi_dof_joint_trajectory
""",
    "moveit_msgs/msg/DisplayTrajectory": """string model_id
moveit_msgs/RobotTrajectory[] trajectory
moveit_msgs/RobotState trajectory_start
""",
}


@functools.lru_cache(maxsize=1)
def typestore():
    """rosbags' ROS 2 Humble typestore with :data:`MOVEIT_DEFINITIONS` registered."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    types = {}
    for name, text in MOVEIT_DEFINITIONS.items():
        types.update(get_types_from_msg(text, name))
    store.register(types)
    return store


def _time(store, nanoseconds: int, kind: str = "Time"):
    return store.types[f"builtin_interfaces/msg/{kind}"](sec=int(nanoseconds // 1_000_000_000),
                                                         nanosec=int(nanoseconds % 1_000_000_000))


def _header(store, stamp_ns: int, frame_id: str):
    return store.types["std_msgs/msg/Header"](stamp=_time(store, stamp_ns), frame_id=frame_id)


def _column(data: dict, key: str, shape) -> np.ndarray:
    value = data.get(key)
    return np.zeros(shape) if value is None else np.asarray(value, dtype=float).reshape(shape)


def joint_trajectory(data: dict, stamp_ns: int, frame_id: str):
    """The trajectory's JSON form (contract section 4 with ``qd``, ``qdd``) as a JointTrajectory."""
    store = typestore()
    types = store.types
    t, q = np.asarray(data["t"], dtype=float), np.asarray(data["q"], dtype=float)
    qd, qdd = _column(data, "qd", q.shape), _column(data, "qdd", q.shape)
    points = [types["trajectory_msgs/msg/JointTrajectoryPoint"](
        positions=q[k], velocities=qd[k], accelerations=qdd[k], effort=np.zeros(0),
        time_from_start=_time(store, round((t[k] - t[0]) * 1e9), "Duration")) for k in range(len(t))]
    return types["trajectory_msgs/msg/JointTrajectory"](
        header=_header(store, stamp_ns, frame_id), joint_names=list(data["joint_names"]), points=points)


def display_trajectory(data: dict, stamp_ns: int, frame_id: str, model_id: str):
    """A DisplayTrajectory for RViz: the JointTrajectory and the state it starts from."""
    store = typestore()
    types = store.types
    trajectory = joint_trajectory(data, stamp_ns, frame_id)
    empty_multi_dof = types["trajectory_msgs/msg/MultiDOFJointTrajectory"](
        header=_header(store, stamp_ns, frame_id), joint_names=[], points=[])
    joint_state = types["sensor_msgs/msg/JointState"](
        header=_header(store, stamp_ns, frame_id), name=list(data["joint_names"]),
        position=np.asarray(data["q"][0], dtype=float), velocity=np.zeros(0), effort=np.zeros(0))
    start = types["moveit_msgs/msg/RobotState"](
        joint_state=joint_state,
        multi_dof_joint_state=types["sensor_msgs/msg/MultiDOFJointState"](
            header=_header(store, stamp_ns, frame_id), joint_names=[], transforms=[], twist=[],
            wrench=[]),
        attached_collision_objects=[], is_diff=False)
    return types["moveit_msgs/msg/DisplayTrajectory"](
        model_id=model_id, trajectory=[types["moveit_msgs/msg/RobotTrajectory"](
            joint_trajectory=trajectory, multi_dof_joint_trajectory=empty_multi_dof)],
        trajectory_start=start)


def _transform(store, stamp_ns: int, parent: str, child: str, pose: dict):
    types = store.types
    x, y, z = (float(v) for v in pose["position"])
    qx, qy, qz, qw = (float(v) for v in pose["quaternion"])
    return types["geometry_msgs/msg/TransformStamped"](
        header=_header(store, stamp_ns, parent), child_frame_id=child,
        transform=types["geometry_msgs/msg/Transform"](
            translation=types["geometry_msgs/msg/Vector3"](x=x, y=y, z=z),
            rotation=types["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz, w=qw)))


def static_frames(data: dict, stamp_ns: int, base_frame: str, world_pose_base_frame: dict):
    """``/tf_static``: world to the base link (``world_pose_base_frame``, from the base
    placement), the tool frame to the held point (``tool``)."""
    store = typestore()
    tool = data["tool"]
    return store.types["tf2_msgs/msg/TFMessage"](transforms=[
        _transform(store, stamp_ns, WORLD_FRAME, base_frame, world_pose_base_frame),
        _transform(store, stamp_ns, tool["frame"], TOOL_FRAME, tool)])


def grip_force(newtons: float):
    """One grip-force sample (N) as ``std_msgs/msg/Float64``."""
    return typestore().types["std_msgs/msg/Float64"](data=float(newtons))


def plain(message):
    """A message as plain dictionaries (fields in definition order), lists and numbers."""
    if dataclasses.is_dataclass(message):
        return {f.name: plain(getattr(message, f.name)) for f in dataclasses.fields(message)
                if not f.name.startswith("__")}
    if isinstance(message, np.ndarray):
        return message.tolist()
    if isinstance(message, (list, tuple)):
        return [plain(item) for item in message]
    return message
