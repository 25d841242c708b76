"""Trajectory JSON: contract keys, quaternion convention, and whole-or-nothing writes."""

import json
import os

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

from execute.exceptions import ExecuteError
from execute.trajectory import Failure, Trajectory
from slipkit.core.validation import check_trajectory


def sample_trajectory(feasible=True):
    world_R_base = Rotation.from_euler("xyz", [0.1, -0.2, 0.7]).as_matrix()
    return Trajectory(
        robot="panda", urdf="panda_description/urdf/panda.urdf", strategy="slip",
        joint_names=["a", "b"], t=np.array([0.0, 0.5]), q=np.zeros((2, 2)),
        world_T_base=pin.SE3(world_R_base, np.array([1.0, 2.0, 3.0])), tool_frame="panda_hand",
        frame_T_tool=pin.SE3(np.eye(3), np.array([0, 0, 0.1034])),
        tool_slip_axis=np.array([1.0, 0, 0]), world_slip_axis=np.array([0, 0, 1.0]),
        feasible=feasible, failures=[] if feasible else [Failure(1, 0.5, "x", "y")],
        time_scale=1.0, grip_force_N=np.array([5.0, 5.0]), metrics={"nan": float("nan")},
        tool_position_world=np.zeros((2, 3)), base="axial", interaction="slip")


def test_dict_has_contract_keys_and_scalar_last_quaternions():
    data = sample_trajectory().to_dict()
    json.dumps(data, allow_nan=False)  # strictly valid JSON: NaN became null
    assert data["metrics"]["nan"] is None
    quaternion = data["base_placement"]["quaternion"]
    expected = Rotation.from_euler("xyz", [0.1, -0.2, 0.7]).as_quat()  # [x, y, z, w]
    assert np.allclose(quaternion, expected) or np.allclose(quaternion, -expected)
    assert data["tool"] == {"frame": "panda_hand", "position": [0, 0, 0.1034],
                            "quaternion": [0.0, 0.0, 0.0, 1.0]}
    assert data["tool_slip_axis"] == [1.0, 0.0, 0.0] and "infeasible" not in data


def test_infeasible_trajectory_carries_its_reasons():
    data = sample_trajectory(feasible=False).to_dict()
    assert data["feasible"] is False and data["infeasible"][0]["why"] == "y"


def test_dict_round_trips_through_from_dict():
    for feasible in (True, False):
        original = sample_trajectory(feasible)
        data = original.to_dict()
        check_trajectory(data, "round trip")
        again = Trajectory.from_dict(json.loads(json.dumps(data)))
        assert again.to_dict() == data
        assert again.world_T_base.isApprox(original.world_T_base, 1e-12)
        assert again.failures == original.failures


def test_write_is_whole_or_nothing(tmp_path):
    target = tmp_path / "out.json"
    trajectory = sample_trajectory()
    trajectory.write(target)
    assert json.loads(target.read_text()) == trajectory.to_dict()
    broken = sample_trajectory()
    broken.metrics = {"a": object()}  # fails half-way through serialising
    with pytest.raises(TypeError):
        broken.write(target)
    assert json.loads(target.read_text()) == trajectory.to_dict()
    assert os.listdir(tmp_path) == ["out.json"]
    with pytest.raises(ExecuteError, match="cannot write"):
        trajectory.write(tmp_path / "missing" / "x.json")


def test_a_stand_in_gripper_is_written_where_the_urdf_has_none_and_read_back():
    import dataclasses

    from execute.environment import EnvironmentSettings
    from execute.environment_check import stand_in_gripper
    from robots.arms import load_arm
    from robots.tool import tool_placement, with_tool

    settings = EnvironmentSettings()
    assert stand_in_gripper(load_arm("panda"), settings) is None           # the Franka Hand is in its URDF
    assert stand_in_gripper(load_arm("ur10"), settings) is None            # a bare flange: nothing to stand in for
    ur5 = stand_in_gripper(load_arm("ur5"), settings)
    assert ur5 == {"stand_in": True, "length_m": 0.15, "radius_m": settings.gripper_radius_m,
                   "tip_clearance_m": settings.gripper_tip_clearance_m}
    given = stand_in_gripper(with_tool(load_arm("ur10"), tool_placement([0.0, 0.0, 0.2])), settings)
    assert given["length_m"] == pytest.approx(0.2)
    trajectory = dataclasses.replace(sample_trajectory(), gripper=ur5)
    data = json.loads(json.dumps(trajectory.to_dict()))
    assert data["gripper"] == ur5 and Trajectory.from_dict(data).gripper == ur5
    assert "gripper" not in sample_trajectory().to_dict()
