"""Export for robots (execute.export): CSV, one ROS JointTrajectory, a MoveIt DisplayTrajectory,
each rebuilt from what was written with rosbags' typestore."""

import csv
import io

import numpy as np
import pytest
from ros_yaml import FRAMES, build, round_trip
from ros_yaml import trajectory_data as _data
from ruamel.yaml import YAML

from execute.exceptions import ExecuteError
from execute.export import output_format, strategy_path, to_csv, to_moveit_yaml, to_ros_yaml, write
from execute.ros_messages import typestore


def test_csv_columns_round_trip():
    data = _data()
    rows = list(csv.DictReader(io.StringIO(to_csv(data))))
    assert len(rows) == len(data["t"])
    assert float(rows[3]["t"]) == pytest.approx(data["t"][3], rel=1e-8)
    assert float(rows[2]["q_j2"]) == pytest.approx(data["q"][2][1], rel=1e-8)
    assert float(rows[4]["qdd_j3"]) == pytest.approx(data["qdd"][4][2], rel=1e-8)
    assert float(rows[6]["grip_force_N"]) == pytest.approx(6.0)


def _check_points(message, data):
    points = message.points
    assert len(points) == len(data["t"])
    assert np.allclose([p.positions for p in points], data["q"], atol=1e-7)
    assert np.allclose([p.velocities for p in points], data["qd"], atol=1e-6)
    assert np.allclose([p.accelerations for p in points], data["qdd"], atol=1e-5)
    assert all(len(p.effort) == 0 for p in points)
    times = [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in points]
    assert np.allclose(times, data["t"], atol=1e-9)
    assert all(0 <= p.time_from_start.nanosec < 1_000_000_000 for p in points)


def test_ros_yaml_is_exactly_one_joint_trajectory_message():
    data = _data()
    store = typestore()
    document = YAML(typ="safe").load(to_ros_yaml(data, FRAMES))
    message = round_trip(store, build(store, "trajectory_msgs/msg/JointTrajectory", document),
                         "trajectory_msgs/msg/JointTrajectory")
    assert message.header.frame_id == "panda_link0"
    stamp = message.header.stamp
    assert stamp.sec * 1_000_000_000 + stamp.nanosec == FRAMES.stamp_ns
    assert list(message.joint_names) == data["joint_names"]
    _check_points(message, data)


def test_moveit_yaml_is_a_display_trajectory_with_its_start_state():
    data = _data()
    store = typestore()
    document = YAML(typ="safe").load(to_moveit_yaml(data, FRAMES))
    message = round_trip(store, build(store, "moveit_msgs/msg/DisplayTrajectory", document),
                         "moveit_msgs/msg/DisplayTrajectory")
    assert message.model_id == "panda"
    (robot_trajectory,) = message.trajectory
    _check_points(robot_trajectory.joint_trajectory, data)
    start = message.trajectory_start.joint_state
    assert list(start.name) == data["joint_names"]
    assert np.allclose(start.position, data["q"][0], atol=1e-7)
    assert not message.trajectory_start.is_diff


def test_yaml_of_a_five_second_plan_is_compact():
    # 5 s at 100 Hz, 7 joints: was 285 KB with every float at full precision.
    data = _data(501, 7)
    text = to_ros_yaml(data, FRAMES)
    assert len(text.encode()) < 175_000
    assert len(text.splitlines()) == 501 + 4  # comment, header, names, "points:", a line per point


def test_the_format_follows_the_extension_or_refuses_a_mismatch():
    assert output_format("x.csv", None) == "csv" and output_format("x.CSV", None) == "csv"
    assert output_format("x.yaml", None) == "ros" and output_format("x.yml", "moveit") == "moveit"
    assert output_format("x.json", None) == "json" and output_format("x", None) == "json"
    assert output_format("x.traj", "csv") == "csv"
    for path, fmt in (("x.csv", "json"), ("x.json", "ros"), ("x.yaml", "csv")):
        with pytest.raises(ExecuteError, match=f"not --format {fmt}"):
            output_format(path, fmt)
    assert strategy_path("out/plan.yaml", "rigid") == "out/plan.rigid.yaml"
    assert strategy_path("bag/", "slip") == "bag.slip"


def test_unknown_format_and_bad_shapes_are_errors(tmp_path):
    data = _data()
    with pytest.raises(ExecuteError, match="unknown format"):
        write(data, str(tmp_path / "x"), "xml")
    data["qd"] = [[0.0]]
    with pytest.raises(ExecuteError, match="'qd'"):
        to_csv(data)
    assert not (tmp_path / "x").exists()


ODD_NAMES = ['elbow "a"', "wrist: 1", "hand, left", "tool #2"]


def test_names_with_quotes_colons_and_commas_survive_every_format():
    """Issue 19 (11): a joint or robot name with '"' or ':' made YAML that did not load, one
    with ',' broke the CSV header."""
    data = {**_data(), "robot": 'arm: "x"', "joint_names": ODD_NAMES[:3]}
    rows = list(csv.reader(io.StringIO(to_csv(data))))
    assert rows[0][1:4] == [f"q_{name}" for name in ODD_NAMES[:3]]
    assert float(rows[3][2]) == pytest.approx(data["q"][2][1], rel=1e-8)
    text = to_ros_yaml({**data, "strategy": "slip"}, FRAMES)
    assert text.splitlines()[0].startswith('# slipkit plan: trajectory_msgs/msg/JointTrajectory, "arm: \\"x\\"" slip')
    assert YAML(typ="safe").load(text)["joint_names"] == ODD_NAMES[:3]
