"""The ROS 2 bag (execute.ros_bag), read back with rosbags' AnyReader."""

from pathlib import Path

import numpy as np
import pytest
from ros_yaml import FRAMES
from ros_yaml import trajectory_data as _data

from execute.exceptions import ExecuteError
from execute.ros_bag import GRIP_TOPIC, TF_STATIC_TOPIC, TRAJECTORY_TOPIC, write_bag
from execute.ros_messages import TOOL_FRAME, WORLD_FRAME, typestore


def _read(path):
    from rosbags.highlevel import AnyReader

    with AnyReader([Path(path)], default_typestore=typestore()) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        messages = {}
        for connection, stamp, raw in reader.messages():
            messages.setdefault(connection.topic, []).append(
                (stamp, reader.deserialize(raw, connection.msgtype)))
    return topics, messages


def test_the_bag_carries_trajectory_grip_frames_and_feasibility(tmp_path):
    from ruamel.yaml import YAML

    data = dict(_data(), feasible=False,
                infeasible=[{"sample": 3, "where": "sample 3", "why": "too far"}])
    path = tmp_path / "plan_bag"
    write_bag(data, str(path), FRAMES)
    topics, messages = _read(path)
    assert topics == {TRAJECTORY_TOPIC: "trajectory_msgs/msg/JointTrajectory",
                      GRIP_TOPIC: "std_msgs/msg/Float64", TF_STATIC_TOPIC: "tf2_msgs/msg/TFMessage"}
    start = FRAMES.stamp_ns
    ((stamp, trajectory),) = messages[TRAJECTORY_TOPIC]
    assert stamp == start and trajectory.header.frame_id == "panda_link0"
    assert trajectory.header.stamp.sec * 1_000_000_000 + trajectory.header.stamp.nanosec == start
    assert np.allclose([p.positions for p in trajectory.points], data["q"])
    # The grip force at each sample's time.
    grip = messages[GRIP_TOPIC]
    assert [s for s, _ in grip] == [start + round(t * 1e9) for t in data["t"]]
    assert np.allclose([m.data for _, m in grip], data["grip_force_N"])
    # /tf_static: world -> base link, tool frame -> held point; transient local for late joiners.
    ((_, frames),) = messages[TF_STATIC_TOPIC]
    base, tool = frames.transforms
    assert (base.header.frame_id, base.child_frame_id) == (WORLD_FRAME, "panda_link0")
    assert [base.transform.translation.x, base.transform.translation.y] == pytest.approx([0.1, 0.2])
    assert (tool.header.frame_id, tool.child_frame_id) == ("panda_hand", TOOL_FRAME)
    assert tool.transform.translation.z == pytest.approx(0.1034)
    metadata = YAML(typ="safe").load((path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    (tf_topic,) = [t["topic_metadata"] for t in metadata["topics_with_message_count"]
                   if t["topic_metadata"]["name"] == TF_STATIC_TOPIC]
    assert "durability: 1" in str(tf_topic["offered_qos_profiles"]) or \
        "transient_local" in str(tf_topic["offered_qos_profiles"])
    custom = metadata["custom_data"]
    assert custom["slipkit.feasible"] == "false" and custom["slipkit.infeasible"] == "too far at sample 3"
    assert custom["slipkit.strategy"] == "slip" and custom["slipkit.tool_frame"] == "panda_hand"
    # Only the bag is left (no staging folder), and it is never replaced.
    assert [p.name for p in tmp_path.iterdir()] == ["plan_bag"]
    with pytest.raises(ExecuteError, match="exists already"):
        write_bag(data, str(path), FRAMES)
