"""Real ROS bags for the tests, written with rosbags' own writers from recording columns.

One row of the columns is one message per stream; a row whose pose (or one pad's
wrench) has a NaN writes no message there, as a tracker or sensor that drops a sample
would. Stamps are ``EPOCH_NS`` plus ``t`` in nanoseconds.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer as Ros1Writer
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Ros2Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

FORMATS = ("ros1", "sqlite3", "mcap")
EPOCH_NS = 1_765_850_000_123_456_789  # a December 2025 wall-clock stamp: epoch-sized numbers
POSE_TOPIC = "/tongs/pose"
LEFT_TOPIC = "/tongs/left/wrench"
RIGHT_TOPIC = "/tongs/right/wrench"
NET_TOPIC = "/handle/wrench"
POSE_COLUMNS = ("x", "y", "z", "qx", "qy", "qz", "qw")


def _typestore(kind: str):
    if kind != "ros1":
        return get_typestore(Stores.ROS2_HUMBLE)
    store = get_typestore(Stores.ROS1_NOETIC)  # which lacks tf2_msgs: its one message, as ROS 1 defines it
    store.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
    return store


class BagWriter:
    """A bag of one of :data:`FORMATS` at ``path`` (``.bag`` file, or ROS 2 folder)."""

    def __init__(self, path: Path, kind: str):
        self.kind, self.path = kind, Path(path)
        self.store = _typestore(kind)
        if kind == "ros1":
            self.writer = Ros1Writer(self.path)
        else:
            plugin = StoragePlugin.MCAP if kind == "mcap" else StoragePlugin.SQLITE3
            self.writer = Ros2Writer(self.path, version=9, storage_plugin=plugin)
        self.connections = {}
        self.seq = 0

    def __enter__(self):
        self.writer.open()
        return self

    def __exit__(self, *exc):
        self.writer.close()

    def type(self, name: str):
        return self.store.types[name]

    def header(self, stamp_ns: int, frame: str = "world"):
        time = self.type("builtin_interfaces/msg/Time")(sec=int(stamp_ns // 1_000_000_000),
                                                         nanosec=int(stamp_ns % 1_000_000_000))
        header = self.type("std_msgs/msg/Header")
        self.seq += 1
        if self.kind == "ros1":
            return header(seq=self.seq, stamp=time, frame_id=frame)
        return header(stamp=time, frame_id=frame)

    def connect(self, topic: str, msgtype: str):
        if topic not in self.connections:
            self.connections[topic] = self.writer.add_connection(topic, msgtype, typestore=self.store)
        return self.connections[topic]

    def write(self, topic: str, message, log_ns: int) -> None:
        connection = self.connect(topic, message.__msgtype__)
        if self.kind == "ros1":
            raw = self.store.serialize_ros1(message, message.__msgtype__)
        else:
            raw = self.store.serialize_cdr(message, message.__msgtype__)
        self.writer.write(connection, int(log_ns), raw)

    def vector(self, name: str, values):
        return self.type(f"geometry_msgs/msg/{name}")(*(float(v) for v in values))

    def pose_stamped(self, stamp_ns: int, pose_row, frame: str = "world"):
        pose = self.type("geometry_msgs/msg/Pose")(position=self.vector("Point", pose_row[:3]),
                                                   orientation=self.vector("Quaternion", pose_row[3:]))
        return self.type("geometry_msgs/msg/PoseStamped")(header=self.header(stamp_ns, frame), pose=pose)

    def transform_stamped(self, stamp_ns: int, pose_row, child: str = "tongs", frame: str = "world"):
        transform = self.type("geometry_msgs/msg/Transform")(translation=self.vector("Vector3", pose_row[:3]),
                                                             rotation=self.vector("Quaternion", pose_row[3:]))
        return self.type("geometry_msgs/msg/TransformStamped")(header=self.header(stamp_ns, frame),
                                                               child_frame_id=child, transform=transform)

    def wrench_stamped(self, stamp_ns: int, wrench_row, frame: str = "sensor"):
        wrench = self.type("geometry_msgs/msg/Wrench")(force=self.vector("Vector3", wrench_row[:3]),
                                                       torque=self.vector("Vector3", wrench_row[3:]))
        return self.type("geometry_msgs/msg/WrenchStamped")(header=self.header(stamp_ns, frame), wrench=wrench)


def stamps_ns(t) -> np.ndarray:
    return EPOCH_NS + np.round(np.asarray(t) * 1e9).astype(np.int64)


def write_recording_bag(path, kind: str, columns: dict, pose_type: str = "PoseStamped",
                        pose_frame: str = "world") -> Path:
    """A bag holding ``columns`` (contract §1 names): pose on :data:`POSE_TOPIC` given in
    ``pose_frame``, pads on :data:`LEFT_TOPIC` / :data:`RIGHT_TOPIC`, a net wrench on :data:`NET_TOPIC`."""
    stamps = stamps_ns(columns["t"])
    with BagWriter(path, kind) as bag:
        pose = np.column_stack([columns[name] for name in POSE_COLUMNS])
        for stamp, row in zip(stamps, pose):
            if np.isfinite(row).all():
                message = (bag.pose_stamped(stamp, row, pose_frame) if pose_type == "PoseStamped"
                           else bag.transform_stamped(stamp, row, frame=pose_frame))
                bag.write(POSE_TOPIC, message, stamp)
        for topic, prefix in ((LEFT_TOPIC, "left_"), (RIGHT_TOPIC, "right_"), (NET_TOPIC, "")):
            names = [f"{prefix}{kind_}{axis}" for kind_ in "fm" for axis in "xyz"]
            if names[0] not in columns:
                continue
            wrench = np.column_stack([columns[name] for name in names])
            for stamp, row in zip(stamps, wrench):
                if np.isfinite(row).all():
                    bag.write(topic, bag.wrench_stamped(stamp, row), stamp + 1000)  # logged 1 us later
    return Path(path)


def bag_path(folder: Path, kind: str, stem: str = "rec") -> Path:
    return Path(folder) / (f"{stem}.bag" if kind == "ros1" else f"{stem}_{kind}")
