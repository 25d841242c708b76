"""A trajectory as a ROS 2 bag (rosbags, sqlite3 storage, Humble definitions), no ROS needed.

Topics (messages from :mod:`execute.ros_messages`; stamps and log times from
``RosFrames.stamp_ns``, the trajectory's start: ``slipkit plan --stamp``, else now):

- :data:`TRAJECTORY_TOPIC`: the ``trajectory_msgs/msg/JointTrajectory`` at the start,
  ``header.frame_id`` the arm's base link;
- :data:`GRIP_TOPIC`: the commanded grip force, ``std_msgs/msg/Float64`` in
  newtons, one message per sample at the sample's time;
- ``/tf_static``: ``tf2_msgs/msg/TFMessage`` at the start, ``world`` to the base link
  (the base placement) and the tool frame to ``slipkit_tool`` (the held point),
  offered as transient-local and reliable, as tf2's static broadcaster does.

The metadata's ``custom_data`` says ``slipkit.feasible`` (``true``/``false``),
``slipkit.infeasible`` (why, when not), ``slipkit.robot``, ``slipkit.strategy``,
``slipkit.base_frame`` and ``slipkit.tool_frame``. A bag is a new folder: an
existing path is refused (checked before planning by :func:`check_new_bag`), and
the bag is built in a temporary folder beside it and renamed.
"""

from __future__ import annotations

import os
import shutil
import tempfile

import numpy as np

from execute.exceptions import ExecuteError
from execute.ros_messages import grip_force, joint_trajectory, static_frames, typestore

TRAJECTORY_TOPIC = "/slipkit/joint_trajectory"
GRIP_TOPIC = "/slipkit/grip_force"
TF_STATIC_TOPIC = "/tf_static"


def check_new_bag(path: str) -> None:
    """An error unless ``path`` is free and its folder exists."""
    if os.path.lexists(path):
        raise ExecuteError(f"--bag {path}: exists already (a bag is a new folder)", key="--bag")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise ExecuteError(f"--bag {path}: no folder {parent}", key="--bag")


def _static_qos():
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

    never = QosTime(sec=0, nsec=0)
    return Qos(QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL,
               never, never, QosLiveliness.AUTOMATIC, never, False)


def _custom_data(data: dict, frames) -> dict[str, str]:
    failures = data.get("infeasible") or []
    out = {"slipkit.feasible": "true" if data.get("feasible") else "false",
           "slipkit.robot": str(data["robot"]), "slipkit.strategy": str(data["strategy"]),
           "slipkit.base_frame": frames.base_frame, "slipkit.tool_frame": str(data["tool"]["frame"])}
    if failures:
        first = failures[0]
        out["slipkit.infeasible"] = f"{first.get('why')} at {first.get('where')}"
    return out


def write_bag(data: dict, path: str, frames) -> None:
    """The trajectory ``data`` (its JSON form) as a ROS 2 bag folder at ``path``,
    whole or not at all (``frames``: :class:`execute.export.RosFrames`)."""
    from rosbags.rosbag2 import Writer

    check_new_bag(path)
    store = typestore()
    t = np.asarray(data["t"], dtype=float)
    grip = np.asarray(data.get("grip_force_N") or np.zeros(len(t)), dtype=float)
    start = int(frames.stamp_ns)
    staging = tempfile.mkdtemp(prefix=".slipkit-bag-", dir=os.path.dirname(os.path.abspath(path)))
    bag = os.path.join(staging, "bag")
    try:
        with Writer(bag, version=9) as writer:
            for key, value in _custom_data(data, frames).items():
                writer.set_custom_data(key, value)
            trajectory = writer.add_connection(TRAJECTORY_TOPIC, "trajectory_msgs/msg/JointTrajectory",
                                               typestore=store)
            grip_connection = writer.add_connection(GRIP_TOPIC, "std_msgs/msg/Float64", typestore=store)
            tf_static = writer.add_connection(TF_STATIC_TOPIC, "tf2_msgs/msg/TFMessage", typestore=store,
                                              offered_qos_profiles=[_static_qos()])
            writer.write(tf_static, start, store.serialize_cdr(
                static_frames(data, start, frames.base_frame, frames.world_pose_base_frame), "tf2_msgs/msg/TFMessage"))
            writer.write(trajectory, start, store.serialize_cdr(
                joint_trajectory(data, start, frames.base_frame), "trajectory_msgs/msg/JointTrajectory"))
            for k, force in enumerate(grip):
                writer.write(grip_connection, start + round((t[k] - t[0]) * 1e9),
                             store.serialize_cdr(grip_force(force), "std_msgs/msg/Float64"))
        os.rename(bag, path)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
