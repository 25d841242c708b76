"""Export for robots (execute.export): CSV, ROS JointTrajectory YAML, ROS 2 bag, read back."""

import csv
import io
from pathlib import Path

import numpy as np
import pytest
from ruamel.yaml import YAML

from execute.exceptions import ExecuteError
from execute.export import BAG_TOPIC, to_csv, to_ros_yaml, write, write_bag


def _data(n=7):
    rng = np.random.default_rng(0)
    t = np.cumsum(np.r_[0.0, rng.uniform(0.01, 0.4, n - 1)])
    q = rng.normal(size=(n, 3))
    return {"robot": "panda", "strategy": "slip", "feasible": True, "joint_names": ["j1", "j2", "j3"],
            "t": t.tolist(), "q": q.tolist(), "qd": (2 * q).tolist(), "qdd": (3 * q).tolist(),
            "grip_force_N": np.linspace(5, 6, n).tolist()}


def test_csv_columns_round_trip():
    data = _data()
    rows = list(csv.DictReader(io.StringIO(to_csv(data))))
    assert len(rows) == len(data["t"])
    assert float(rows[3]["t"]) == pytest.approx(data["t"][3], rel=1e-8)
    assert float(rows[2]["q_j2"]) == pytest.approx(data["q"][2][1], rel=1e-8)
    assert float(rows[4]["qdd_j3"]) == pytest.approx(data["qdd"][4][2], rel=1e-8)
    assert float(rows[6]["grip_force_N"]) == pytest.approx(6.0)


def test_ros_yaml_is_the_joint_trajectory_layout():
    data = _data()
    document = YAML(typ="safe").load(to_ros_yaml(data))
    assert document["robot"] == "panda" and document["feasible"] is True
    (segment,) = document["segments"]
    assert segment["strategy"] == "slip"
    message = segment["trajectory"]
    assert message["joint_names"] == ["j1", "j2", "j3"]
    points = message["points"]
    assert len(points) == len(data["t"])
    for k, point in enumerate(points):
        assert point["positions"] == pytest.approx(data["q"][k])
        assert point["velocities"] == pytest.approx(data["qd"][k])
        assert point["accelerations"] == pytest.approx(data["qdd"][k])
        stamp = point["time_from_start"]
        assert 0 <= stamp["nanosec"] < 1_000_000_000
        assert stamp["sec"] + stamp["nanosec"] * 1e-9 == pytest.approx(data["t"][k], abs=1e-9)


def test_ros_yaml_segments_restart_their_time():
    data = _data(6)
    data["segments"] = [{"strategy": "rigid", "first": 0, "last": 2},
                        {"strategy": "slip", "first": 3, "last": 5}]
    document = YAML(typ="safe").load(to_ros_yaml(data))
    assert [s["strategy"] for s in document["segments"]] == ["rigid", "slip"]
    second = document["segments"][1]["trajectory"]["points"]
    assert second[0]["time_from_start"] == {"sec": 0, "nanosec": 0}
    assert second[0]["positions"] == pytest.approx(data["q"][3])


def test_bag_reads_back_with_rosbags(tmp_path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    data = _data()
    path = tmp_path / "plan_bag"
    write_bag(data, str(path))
    with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        (connection,) = [c for c in reader.connections if c.topic == BAG_TOPIC]
        messages = [reader.deserialize(raw, connection.msgtype)
                    for _, _, raw in reader.messages(connections=[connection])]
    (message,) = messages
    assert list(message.joint_names) == data["joint_names"]
    assert np.allclose([p.positions for p in message.points], data["q"])
    assert np.allclose([p.accelerations for p in message.points], data["qdd"])
    times = [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in message.points]
    assert np.allclose(times, data["t"], atol=1e-9)
    # Only the bag is left: no staging folder.
    assert [p.name for p in tmp_path.iterdir()] == ["plan_bag"]
    with pytest.raises(ExecuteError, match="exists already"):
        write_bag(data, str(path))


def test_unknown_format_and_bad_shapes_are_errors(tmp_path):
    data = _data()
    with pytest.raises(ExecuteError, match="unknown format"):
        write(data, str(tmp_path / "x"), "xml")
    data["qd"] = [[0.0]]
    with pytest.raises(ExecuteError, match="'qd'"):
        to_csv(data)
    assert not (tmp_path / "x").exists()
