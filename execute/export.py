"""A trajectory for robots: CSV, the ROS ``trajectory_msgs/JointTrajectory`` layout as YAML, a ROS 2 bag.

All three read the trajectory's JSON form (:meth:`execute.trajectory.Trajectory.to_dict`)
and write whole files or nothing (``slipkit.core.files``' atomic writers; a bag
is written into a temporary folder beside the target and renamed).

- **CSV**: one row per sample: ``t``, then ``q_<joint>``, ``qd_<joint>``,
  ``qdd_<joint>`` per joint (rad, rad/s, rad/s^2), ``grip_force_N``.
- **ROS YAML**: ``robot``, ``feasible`` and ``segments``, a list of
  ``{strategy, trajectory}`` where ``trajectory`` is a JointTrajectory message
  (``header``, ``joint_names``, ``points`` with ``positions``, ``velocities``,
  ``accelerations``, ``effort`` and ``time_from_start`` as ``sec``/``nanosec``).
  A plan is one strategy, so one segment; times restart at 0 in each segment.
- **ROS 2 bag** (``rosbags``, sqlite3 storage, ROS 2 Humble message
  definitions): one ``trajectory_msgs/msg/JointTrajectory`` message per
  segment on :data:`BAG_TOPIC`.
"""

from __future__ import annotations

import io
import json
import os
import shutil
import tempfile

import numpy as np

from execute.exceptions import ExecuteError
from slipkit.core.files import write_json_atomically, write_text_atomically

BAG_TOPIC = "/slipkit/joint_trajectory"
FORMATS = ("json", "csv", "ros")


def _array(data: dict, key: str, shape) -> np.ndarray:
    value = data.get(key)
    if value is None:
        return np.zeros(shape)
    array = np.asarray(value, dtype=float)
    if array.shape != shape:
        raise ExecuteError(f"trajectory key '{key}' has shape {array.shape}, expected {shape}")
    return array


def _columns(data: dict):
    q = np.asarray(data["q"], dtype=float)
    t = np.asarray(data["t"], dtype=float)
    return t, q, _array(data, "qd", q.shape), _array(data, "qdd", q.shape)


def _segments(data: dict, count: int):
    """[(strategy, first sample, last sample)]: the trajectory's ``segments`` key, else one."""
    segments = data.get("segments") or [{"strategy": data["strategy"], "first": 0,
                                         "last": count - 1}]
    return [(s["strategy"], int(s["first"]), int(s["last"])) for s in segments]


def to_csv(data: dict) -> str:
    t, q, qd, qdd = _columns(data)
    names = data["joint_names"]
    grip = _array(data, "grip_force_N", t.shape)
    header = (["t"] + [f"q_{n}" for n in names] + [f"qd_{n}" for n in names]
              + [f"qdd_{n}" for n in names] + ["grip_force_N"])
    stream = io.StringIO()
    np.savetxt(stream, np.column_stack([t, q, qd, qdd, grip]), delimiter=",",
               header=",".join(map(_csv_field, header)), comments="", fmt="%.9g")
    return stream.getvalue()


def _csv_field(name: str) -> str:
    """A header field as RFC 4180 quotes it: a joint name with ``,``, ``"`` or a line
    break inside double quotes (``"`` doubled), others as they are."""
    return '"' + name.replace('"', '""') + '"' if any(c in name for c in ',"\r\n') else name


def _yaml_text(value) -> str:
    """A string as a YAML double-quoted scalar (JSON's escapes are YAML's): names with
    ``"``, ``:`` or ``#`` stay names."""
    return json.dumps(str(value))


def _duration(seconds: float) -> tuple[int, int]:
    """(sec, nanosec) of a non-negative duration, as builtin_interfaces/Duration holds it."""
    nanoseconds = round(seconds * 1e9)
    return nanoseconds // 1_000_000_000, nanoseconds % 1_000_000_000


def _flow(values) -> str:
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def to_ros_yaml(data: dict) -> str:
    t, q, qd, qdd = _columns(data)
    names = ", ".join(_yaml_text(n) for n in data["joint_names"])
    lines = ["# slipkit plan: trajectory_msgs/JointTrajectory per segment",
             f'robot: {_yaml_text(data["robot"])}', f"feasible: {str(bool(data['feasible'])).lower()}",
             "segments:"]
    for strategy, first, last in _segments(data, len(t)):
        lines += [f"- strategy: {_yaml_text(strategy)}", "  trajectory:",
                  '    header: {stamp: {sec: 0, nanosec: 0}, frame_id: ""}',
                  f"    joint_names: [{names}]", "    points:"]
        for k in range(first, last + 1):
            sec, nanosec = _duration(t[k] - t[first])
            lines += [f"    - positions: {_flow(q[k])}", f"      velocities: {_flow(qd[k])}",
                      f"      accelerations: {_flow(qdd[k])}", "      effort: []",
                      f"      time_from_start: {{sec: {sec}, nanosec: {nanosec}}}"]
    return "\n".join(lines) + "\n"


def write_bag(data: dict, path: str) -> None:
    """A ROS 2 bag (a folder) at ``path`` with the trajectory's segments; written whole or not at all."""
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    if os.path.exists(path):
        raise ExecuteError(f"{path}: exists already (a bag is a new folder)")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise ExecuteError(f"{path}: no folder {parent}")
    store = get_typestore(Stores.ROS2_HUMBLE)
    types = store.types
    t, q, qd, qdd = _columns(data)
    staging = tempfile.mkdtemp(prefix=".slipkit-bag-", dir=parent)
    bag = os.path.join(staging, "bag")
    try:
        with Writer(bag, version=9) as writer:
            connection = writer.add_connection(BAG_TOPIC, "trajectory_msgs/msg/JointTrajectory",
                                               typestore=store)
            for index, (_, first, last) in enumerate(_segments(data, len(t))):
                points = [types["trajectory_msgs/msg/JointTrajectoryPoint"](
                    positions=q[k], velocities=qd[k], accelerations=qdd[k],
                    effort=np.zeros(0),
                    time_from_start=types["builtin_interfaces/msg/Duration"](
                        *_duration(t[k] - t[first])))
                    for k in range(first, last + 1)]
                message = types["trajectory_msgs/msg/JointTrajectory"](
                    header=types["std_msgs/msg/Header"](
                        stamp=types["builtin_interfaces/msg/Time"](sec=0, nanosec=0), frame_id=""),
                    joint_names=list(data["joint_names"]), points=points)
                writer.write(connection, index,
                             store.serialize_cdr(message, connection.msgtype))
        os.rename(bag, path)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def write(data: dict, path: str, fmt: str) -> None:
    """Write ``data`` to ``path`` as ``fmt`` (one of :data:`FORMATS`), whole or not at all."""
    if fmt == "json":
        write_json_atomically(path, data, ExecuteError, indent=None)
    elif fmt == "csv":
        write_text_atomically(path, to_csv(data), ExecuteError)
    elif fmt == "ros":
        write_text_atomically(path, to_ros_yaml(data), ExecuteError)
    else:
        raise ExecuteError(f"unknown format '{fmt}' (one of {', '.join(FORMATS)})")
