"""Tong recordings from ROS bags: ROS 1 ``.bag``, ROS 2 sqlite3 and MCAP, read with rosbags.

A bag holds the tongs' pose on one topic and the pad wrenches (or one net wrench) on
others, each message with its own header stamp. :func:`bag_columns` turns them into the
columns of a recording CSV (contract §1) on the pose clock, and :func:`read_bag` passes
those through :func:`recognize.readers.recording.recording_from_columns`, so a bag meets exactly
the checks and conversions of a CSV file.

Topics and message types (``geometry_msgs``, ``tf2_msgs``):

- pose: ``PoseStamped`` (``pose``), ``TransformStamped`` (``transform``), or
  ``TFMessage`` (``/tf``: the transforms whose ``child_frame_id`` is ``pose_frame``);
  the pose of the tong frame in the world (motion-capture) frame, like columns
  ``x … qw``.
- wrench: ``WrenchStamped``; ``force`` and ``torque`` are the columns ``left_fx …
  left_mz`` / ``right_fx … right_mz`` (pad sensors, in each sensor's frame) or
  ``fx … mz`` (net wrench on the object at the grasp point, world frame).

Decisions, beyond the contract:

- Time is the header stamp (the sensor's clock), not the time the bag logged the
  message; all streams must stamp on one clock (a wrench stream that covers less than
  :data:`MIN_OVERLAP_FRACTION` of the poses' time is refused, naming both spans).
  ``t`` counts from the first pose stamp, computed in integer nanoseconds so that no
  precision is lost to epoch-sized numbers. Each stream is sorted by stamp; two
  messages of one stream with the same stamp are an error (unset stamps look like that).
- The pose clock is the recording's clock: one row per pose message. A missing pose
  (a tracker dropout) is a missing message, so its row does not exist.
- The world's up comes from the frame the poses are given in (the header's
  ``frame_id``, a TF transform's parent) where its name says it
  (:func:`recognize.readers.frames.frame_up`); else the recording's ``up`` is None.
- Wrenches are put on the pose clock the way the CSV reader treats gaps: never filled
  in. A pose stamp equal to a wrench stamp takes that sample; one between two wrench
  samples at most :data:`MAX_GAP_PERIODS` median wrench periods apart takes their
  linear interpolation; any other (inside a wrench dropout, before the first or after
  the last wrench sample) has that wrench missing (NaN). A NaN in a message stays NaN.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from recognize.exceptions import RecognizeError
from recognize.readers.frames import frame_up
from recognize.readers.recording import Recording, recording_from_columns
from recognize.readers.tongs import TongGeometry, display_name, resolve_tongs
from slipkit.core.inputs import check_regular_file
from slipkit.core.vocabulary import POSITION_COLUMNS, QUATERNION_COLUMNS, TIME_COLUMN

#: Suffixes of a single-file bag (a ROS 2 bag may also be its folder with metadata.yaml).
BAG_SUFFIXES = (".bag", ".mcap", ".db3")

POSE_STAMPED = "geometry_msgs/msg/PoseStamped"
TRANSFORM_STAMPED = "geometry_msgs/msg/TransformStamped"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"
WRENCH_STAMPED = "geometry_msgs/msg/WrenchStamped"
POSE_TYPES = (POSE_STAMPED, TRANSFORM_STAMPED, TF_MESSAGE)

#: Widest spacing of two wrench samples, in median wrench periods, across which a pose
#: stamp gets their interpolation; wider means at least one message is missing there.
MAX_GAP_PERIODS = 1.5

_WRENCH_NAMES = tuple(f"{kind}{axis}" for kind in "fm" for axis in "xyz")


@dataclass(frozen=True)
class BagTopics:
    """Which topics of a bag hold what (the command line's ``--pose-topic`` and friends).

    Attributes:
        pose: topic of the tong pose (PoseStamped, TransformStamped or TFMessage).
        pose_frame: for a TFMessage topic, the ``child_frame_id`` of the tongs; None:
            the topic's only child frame.
        left_wrench, right_wrench: topics of the two pad sensors (WrenchStamped), together.
        wrench: topic of the net wrench (WrenchStamped), instead of the pads.
    """

    pose: str
    pose_frame: str | None = None
    left_wrench: str | None = None
    right_wrench: str | None = None
    wrench: str | None = None

    def __post_init__(self):
        if (self.left_wrench is None) != (self.right_wrench is None):
            raise RecognizeError("--left-wrench and --right-wrench go together")
        if self.wrench is not None and self.left_wrench is not None:
            raise RecognizeError("--wrench (net wrench) and --left-wrench/--right-wrench (pads) exclude each other")
        named = [topic for topic in (self.pose, self.left_wrench, self.right_wrench, self.wrench) if topic]
        if len(set(named)) < len(named):
            raise RecognizeError(f"topics {', '.join(named)}: each stream needs a topic of its own")

    def wrench_columns(self) -> dict[str, tuple[str, ...]]:
        """Wrench topic -> the six contract columns its force and torque fill."""
        prefixes = {self.left_wrench: "left_", self.right_wrench: "right_", self.wrench: ""}
        return {topic: tuple(prefix + name for name in _WRENCH_NAMES)
                for topic, prefix in prefixes.items() if topic is not None}


#: Least fraction of the pose messages' time span that each wrench stream must cover:
#: less is a clock shifted between sensors (its wrenches would land on the wrong poses),
#: not a sensor that started a moment late.
MIN_OVERLAP_FRACTION = 0.9


def is_bag(path) -> bool:
    """Whether ``path`` names a bag (by suffix, or a folder: a ROS 2 bag) rather than a CSV."""
    path = Path(path)
    return path.suffix.lower() in BAG_SUFFIXES or path.is_dir()


def _stamp_ns(header) -> int:
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def _xyz(vector) -> tuple[float, float, float]:
    return (vector.x, vector.y, vector.z)


def _pose_samples(message, msgtype: str):
    """[(stamp_ns, (x, y, z, qx, qy, qz, qw), (frame, child frame or None))] of one pose message:
    the frame the pose is given in, and (TFMessage only) the frame it places."""
    if msgtype == POSE_STAMPED:
        pose = message.pose
        return [(_stamp_ns(message.header), _xyz(pose.position) + _xyz(pose.orientation) + (pose.orientation.w,),
                 (message.header.frame_id, None))]
    transforms = message.transforms if msgtype == TF_MESSAGE else [message]
    return [(_stamp_ns(item.header),
             _xyz(item.transform.translation) + _xyz(item.transform.rotation) + (item.transform.rotation.w,),
             (item.header.frame_id, item.child_frame_id if msgtype == TF_MESSAGE else None))
            for item in transforms]


def _wrench_sample(message):
    wrench = message.wrench
    return _stamp_ns(message.header), _xyz(wrench.force) + _xyz(wrench.torque)


def _connections(reader, topics: BagTopics, name: str) -> dict:
    """Topic -> its connections, checked for presence and message type."""
    wanted = {topics.pose: POSE_TYPES, **{topic: (WRENCH_STAMPED,) for topic in topics.wrench_columns()}}
    present = {}
    for connection in reader.connections:
        present.setdefault(connection.topic, []).append(connection)
    for topic, types in wanted.items():
        if topic not in present:
            listed = ", ".join(f"{t} ({present[t][0].msgtype})" for t in sorted(present)) or "none"
            raise RecognizeError(f"{name}: no topic '{topic}' in the bag (topics: {listed})", file=name, key=topic)
        for connection in present[topic]:
            if connection.msgtype not in types:
                expected = " or ".join(types)
                raise RecognizeError(f"{name}: topic '{topic}' has message type {connection.msgtype}, "
                                     f"expected {expected}", file=name, key=topic)
    return {topic: present[topic] for topic in wanted}


def _check_bag_files(path: Path, name: str) -> None:
    """The bag file, or every entry of a ROS 2 bag folder, a regular file (or a folder):
    a FIFO would block the reader for ever, a device fill memory."""
    if not path.is_dir():
        if path.exists() or path.is_symlink():
            check_regular_file(str(path), "bag", RecognizeError)
        return  # missing: the reader's own message
    for entry in path.iterdir():
        if not entry.is_dir():
            check_regular_file(str(entry), "bag", RecognizeError)


def _read_messages(path: Path, topics: BagTopics, name: str) -> dict[str, list]:
    """Topic -> [(stamp_ns, values)] (pose values carry the child frame too), one pass."""
    from rosbags.highlevel import AnyReader

    samples = {topic: [] for topic in (topics.pose, *topics.wrench_columns())}
    _check_bag_files(path, name)
    try:
        with AnyReader([path]) as reader:
            connections = _connections(reader, topics, name)
            by_id = {}
            for topic, listed in connections.items():
                for connection in listed:
                    by_id[connection.id] = topic
            for connection, _, raw in reader.messages(connections=[c for cs in connections.values() for c in cs]):
                topic = by_id[connection.id]
                message = reader.deserialize(raw, connection.msgtype)
                if topic == topics.pose:
                    samples[topic].extend(_pose_samples(message, connection.msgtype))
                else:
                    samples[topic].append(_wrench_sample(message))
    except RecognizeError:
        raise
    except FileNotFoundError:
        what = "not a ROS 2 bag folder (no metadata.yaml)" if path.is_dir() else "no such bag"
        raise RecognizeError(f"{name}: cannot read: {what}", file=name) from None
    except Exception as failure:  # noqa: BLE001
        # rosbags and its storage back-ends (sqlite via apsw, MCAP, the ROS 1 index and
        # the CDR/ROS 1 decoders) raise many types for a damaged or truncated file; each is
        # the bag's fault, and the user needs one line naming it, not a traceback.
        reason = str(failure).splitlines()[0] if str(failure) else type(failure).__name__
        raise RecognizeError(f"{name}: cannot read the bag (truncated or damaged?): {reason}", file=name) from None
    return samples


def _pose_frame_samples(samples: list, topics: BagTopics, name: str) -> list:
    """The pose samples of one child frame (a TFMessage topic may carry several)."""
    frames = sorted({edge[1] for _, _, edge in samples if edge[1] is not None})
    if not frames:
        return samples
    if topics.pose_frame is None and len(frames) > 1:
        raise RecognizeError(f"{name}: topic '{topics.pose}' carries frames {', '.join(frames)}: "
                             "choose the tongs' with --pose-frame", file=name, key=topics.pose)
    frame = topics.pose_frame or frames[0]
    if frame not in frames:
        raise RecognizeError(f"{name}: topic '{topics.pose}' has no transform to frame '{frame}' "
                             f"(frames: {', '.join(frames)})", file=name, key=topics.pose)
    parents = sorted({edge[0] for _, _, edge in samples if edge[1] == frame})
    if len(parents) > 1:  # one pose stream per parent: merged, they would jump between frames
        raise RecognizeError(f"{name}: topic '{topics.pose}': frame '{frame}' has {len(parents)} parents "
                             f"({', '.join(parents)}); a TF frame has one", file=name, key=topics.pose)
    return [sample for sample in samples if sample[2][1] == frame]


def _sorted_stream(samples: list, topic: str, name: str, what: str) -> tuple[np.ndarray, np.ndarray]:
    """(stamps_ns, values) sorted by stamp; an error when empty or a stamp repeats."""
    if not samples:
        raise RecognizeError(f"{name}: topic '{topic}' has no {what} messages", file=name, key=topic)
    stamps = np.array([stamp for stamp, _ in samples], dtype=np.int64)
    values = np.array([value for _, value in samples], dtype=float)
    order = np.argsort(stamps, kind="stable")
    stamps, values = stamps[order], values[order]
    repeated = np.flatnonzero(np.diff(stamps) == 0)
    if repeated.size:
        stamp = stamps[repeated[0]]
        raise RecognizeError(f"{name}: topic '{topic}': two messages have the header stamp "
                             f"{_seconds(stamp)} s "
                             "(header stamps unset?)", file=name, key=topic)
    return stamps, values


def resample_onto_clock(stamps_ns: np.ndarray, values: np.ndarray, clock_ns: np.ndarray) -> np.ndarray:
    """Samples of a stream at the stamps ``clock_ns``, NaN where the stream has a gap.

    Args:
        stamps_ns: (M,) increasing stamps of the stream, ns.
        values: (M, k) its samples.
        clock_ns: (N,) the stamps wanted, ns.

    Returns:
        (N, k): the sample with the same stamp; else the linear interpolation of the
        two neighbouring samples when they are at most :data:`MAX_GAP_PERIODS` median
        periods apart; else NaN (see the module docstring).
    """
    count = len(stamps_ns)
    out = np.full((len(clock_ns), values.shape[1]), np.nan)
    after = np.searchsorted(stamps_ns, clock_ns, side="left")  # stamps[after - 1] < clock <= stamps[after]
    exact = (after < count) & (stamps_ns[np.minimum(after, count - 1)] == clock_ns)
    out[exact] = values[after[exact]]
    if count < 2:
        return out
    max_gap_ns = MAX_GAP_PERIODS * float(np.median(np.diff(stamps_ns)))
    between = np.flatnonzero(~exact & (after > 0) & (after < count))
    low, high = after[between] - 1, after[between]
    gap = (stamps_ns[high] - stamps_ns[low]).astype(float)
    close = gap <= max_gap_ns
    between, low, high, gap = between[close], low[close], high[close], gap[close]
    weight = ((clock_ns[between] - stamps_ns[low]) / gap)[:, None]
    out[between] = (1.0 - weight) * values[low] + weight * values[high]
    return out


def bag_columns(path, topics: BagTopics) -> dict[str, np.ndarray]:
    """The recording columns (contract §1) of a bag, on its pose clock.

    Args:
        path: a ``.bag``, ``.mcap`` or ``.db3`` file, or a ROS 2 bag folder.
        topics: which topics to read.

    Returns:
        column name -> (N,) float array, NaN = missing; ``t`` in s from the first pose.

    Raises:
        RecognizeError: missing topic, wrong message type, no messages, repeated stamps,
            an unreadable, empty or truncated bag; one line naming the file and topic.
    """
    return bag_columns_and_frame(path, topics)[0]


def bag_columns_and_frame(path, topics: BagTopics) -> tuple[dict[str, np.ndarray], str | None]:
    """:func:`bag_columns` and the one frame every pose is given in (None if they differ)."""
    name = display_name(path)
    samples = _read_messages(Path(path), topics, name)
    pose = _pose_frame_samples(samples[topics.pose], topics, name)
    frames = {frame for _, _, (frame, _) in pose}
    clock_ns, pose_values = _sorted_stream([(stamp, values) for stamp, values, _ in pose], topics.pose, name, "pose")
    columns = {TIME_COLUMN: (clock_ns - clock_ns[0]) / 1e9}
    columns.update(zip(POSITION_COLUMNS + QUATERNION_COLUMNS, pose_values.T))
    for topic, names in topics.wrench_columns().items():
        stamps_ns, values = _sorted_stream(samples[topic], topic, name, "wrench")
        if not np.isfinite(values).all(axis=1).any():
            raise RecognizeError(f"{name}: topic '{topic}': every wrench message holds NaN", file=name, key=topic)
        _check_overlap(clock_ns, stamps_ns, topic, name)
        columns.update(zip(names, resample_onto_clock(stamps_ns, values, clock_ns).T))
    return columns, frames.pop() if len(frames) == 1 else None


def _check_overlap(clock_ns: np.ndarray, stamps_ns: np.ndarray, topic: str, name: str) -> None:
    """The wrench stream spans at least :data:`MIN_OVERLAP_FRACTION` of the pose messages' time."""
    overlap = min(clock_ns[-1], stamps_ns[-1]) - max(clock_ns[0], stamps_ns[0])
    span = clock_ns[-1] - clock_ns[0]
    if overlap >= MIN_OVERLAP_FRACTION * span:
        return
    spans = (f"pose stamps {_seconds(clock_ns[0])} to {_seconds(clock_ns[-1])} s, wrench "
             f"{_seconds(stamps_ns[0])} to {_seconds(stamps_ns[-1])} s")
    if overlap <= 0:
        raise RecognizeError(f"{name}: topic '{topic}': no wrench sample falls among the pose messages ({spans}: "
                             "different clocks?)", file=name, key=topic)
    raise RecognizeError(f"{name}: topic '{topic}': the wrenches cover only {100 * overlap / span:.0f}% of the "
                         f"poses' time ({spans}): clocks shifted? (at least {100 * MIN_OVERLAP_FRACTION:.0f}% "
                         "needed)", file=name, key=topic)


def _seconds(stamp_ns) -> str:
    return f"{stamp_ns // 1_000_000_000}.{stamp_ns % 1_000_000_000:09d}"


def read_bag(path, topics: BagTopics, tongs=None) -> Recording:
    """A bag as a :class:`Recording`, with the CSV reader's checks.

    Args:
        path: the bag (see :func:`bag_columns`).
        topics: which topics to read.
        tongs: as :func:`recognize.readers.recording.read_recording`: None (``STEM.tongs.json``
            beside the bag, else the default geometry), a geometry file, or a
            :class:`TongGeometry`.
    """
    if isinstance(tongs, TongGeometry):
        geometry, source = tongs, "flag"
    else:
        geometry, source = resolve_tongs(path, tongs)
    columns, frame = bag_columns_and_frame(path, topics)
    recording = recording_from_columns(columns, geometry, path, geometry_source=source)
    up = frame_up(frame)
    if up is None:
        return recording
    return replace(recording, up=np.array(up),
                   notes=recording.notes + (f"up {list(up)} from the poses' frame '{frame}' (REP-103/105)",))
