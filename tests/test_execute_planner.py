"""Planned trajectories checked by forward kinematics on a model built afresh from the URDF.

The check reads only the trajectory's JSON form (contract section 4): base
placement, tool frame and pose, joint names and q, so it shares nothing with
the planner but the URDF file.
"""

import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

from execute.planner import PlanOptions, plan
from execute.trajectory import trajectory_to_dict
from robots.arms import load_arm

POSITION_TOL = 2e-3
ORIENTATION_TOL = math.radians(1.0)


def door_result(radius=0.3, degrees=90.0, duration=5.0, axis=(0, 0, 1), center=(0.6, 0.0, 0.5),
                interaction="slip", rate=100.0):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    zero = np.cross(axis, [1.0, 0, 0]) if abs(axis[0]) < 0.9 else np.cross(axis, [0, 1.0, 0])
    zero /= np.linalg.norm(zero)
    n = int(duration * rate) + 1
    params = {"axis": axis.tolist(), "center": list(center), "radius": radius,
              "zero_direction": zero.tolist()}
    if interaction == "slip":
        params["slip_axis"] = axis.tolist()
    return {"base": "axial", "interaction": interaction, "parameters": params,
            "probabilities": {"rigid": 0.2, "slip": 0.6, "free": 0.2},
            "demonstration": {"t": np.linspace(0, duration, n).tolist(),
                              "coordinate": np.linspace(0, math.radians(degrees), n).tolist()}}


def drawer_result(travel=0.3, duration=4.0, direction=(-1, 0, 0), origin=(0.65, 0.1, 0.4)):
    n = int(duration * 100) + 1
    s = travel * (1 - np.cos(np.linspace(0, math.pi, n))) / 2
    return {"base": "prismatic", "interaction": "rigid",
            "parameters": {"direction": list(direction), "origin": list(origin)},
            "demonstration": {"t": np.linspace(0, duration, n).tolist(), "coordinate": s.tolist()}}


def independent_tool_poses(traj: dict):
    """World tool positions (N, 3) and rotations (N, 3, 3) from the JSON alone."""
    arm = load_arm(traj["robot"])
    model = pin.buildModelFromUrdf(arm.urdf_path)  # the full URDF model, not the planner's
    data = model.createData()
    assert arm.urdf_path.endswith(traj["urdf"])
    frame = model.getFrameId(traj["tool"]["frame"])
    frame_T_tool = pin.SE3(Rotation.from_quat(traj["tool"]["quaternion"]).as_matrix(),
                           np.array(traj["tool"]["position"]))
    base = traj["base_placement"]
    world_T_base = pin.SE3(Rotation.from_quat(base["quaternion"]).as_matrix(),
                           np.array(base["position"]))
    index = [model.joints[model.getJointId(name)].idx_q for name in traj["joint_names"]]
    q_full = pin.neutral(model)
    P, R = [], []
    for q in np.asarray(traj["q"]):
        q_full[index] = q
        pin.framesForwardKinematics(model, data, q_full)
        world_T_tool = world_T_base * data.oMf[frame] * frame_T_tool
        P.append(world_T_tool.translation.copy())
        R.append(world_T_tool.rotation.copy())
    return np.array(P), np.array(R), model, index


def check_trajectory(traj: dict, result: dict):
    """Path, orientation rule, limits and speeds, from FK; returns the tool rotations."""
    P, R, model, index = independent_tool_poses(traj)
    target = np.asarray(traj["task"]["tool_position_world"])
    assert np.linalg.norm(P - target, axis=1).max() < POSITION_TOL
    strategy = traj["strategy"]
    if strategy == "slip":
        slip_world = np.asarray(result["parameters"].get("slip_axis", traj["world_slip_axis"]))
        a = R @ np.asarray(traj["tool_slip_axis"])
        misalignment = np.arccos(np.clip(np.abs(a @ slip_world), 0, 1))
        assert misalignment.max() < ORIENTATION_TOL
    if strategy == "rigid" and result["base"] == "axial":
        axis = np.asarray(result["parameters"]["axis"])
        # The handle turns with the door: the hand's rotation since the start is
        # a rotation about the hinge by the door's angle, measured from the path.
        center = np.asarray(result["parameters"]["center"])
        radial = target - center
        radial -= np.outer(radial @ axis, axis)
        angle = np.unwrap(np.arctan2(np.cross(radial[0], radial) @ axis, radial @ radial[0]))
        for k in range(0, len(R), 7):
            expected = Rotation.from_rotvec(axis * angle[k]).as_matrix() @ R[0]
            error = Rotation.from_matrix(expected.T @ R[k]).magnitude()
            assert error < ORIENTATION_TOL
    if strategy == "rigid" and result["base"] != "axial":
        for k in range(0, len(R), 7):
            assert Rotation.from_matrix(R[0].T @ R[k]).magnitude() < ORIENTATION_TOL
    q = np.asarray(traj["q"])
    t = np.asarray(traj["t"])
    assert np.all(q >= model.lowerPositionLimit[index] - 1e-9)
    assert np.all(q <= model.upperPositionLimit[index] + 1e-9)
    speed = np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None]
    assert np.all(speed <= model.velocityLimit[index] * (1 + 1e-6))
    return R


def turn_about(R, axis):
    """Signed total turn of the hand about ``axis`` (rad), from rotations (N, 3, 3)."""
    rotvec = Rotation.from_matrix(R @ R[0].T).as_rotvec()
    return float(rotvec[-1] @ axis), float(np.linalg.norm(rotvec, axis=1).max())


@pytest.fixture(scope="module")
def panda():
    return load_arm("panda")


@pytest.fixture(scope="module")
def door_plans(panda):
    result = door_result()
    return result, {s: trajectory_to_dict(plan(result, panda, s)) for s in ("rigid", "slip")}


def test_door_slip_keeps_hand_still_rigid_turns_it(door_plans):
    result, plans = door_plans
    axis = np.array(result["parameters"]["axis"])
    for strategy, traj in plans.items():
        assert traj["feasible"], traj.get("infeasible")
        R = check_trajectory(traj, result)
        about, largest = turn_about(R, axis)
        if strategy == "slip":
            assert largest < math.radians(10)
        else:
            assert abs(abs(about) - math.pi / 2) < ORIENTATION_TOL


def test_door_plans_report_their_own_errors_honestly(door_plans):
    result, plans = door_plans
    for traj in plans.values():
        P, _, _, _ = independent_tool_poses(traj)
        error = np.linalg.norm(P - np.asarray(traj["task"]["tool_position_world"]), axis=1).max()
        assert traj["metrics"]["position_error_max_mm"] == pytest.approx(error * 1e3, abs=1e-3)
        assert len(traj["grip_force_N"]) == len(traj["t"])


def test_slip_needs_less_grip_than_rigid(door_plans):
    _, plans = door_plans
    assert max(plans["slip"]["grip_force_N"]) < min(plans["rigid"]["grip_force_N"])


def test_fast_demonstration_is_slowed_down_not_made_inaccurate(panda):
    result = door_result(degrees=90, duration=0.3)
    traj = trajectory_to_dict(plan(result, panda, "slip"))
    assert traj["feasible"], traj.get("infeasible")
    assert traj["time_scale"] > 1.5
    assert traj["t"][-1] == pytest.approx(0.3 * traj["time_scale"])
    check_trajectory(traj, result)
    q, t = np.asarray(traj["q"]), np.asarray(traj["t"])
    peak = (np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None] / panda.velocity_limits).max()
    assert peak == pytest.approx(1.0, abs=1e-3)  # scaled just enough, not more


def test_rigid_vertical_crank_is_reported_infeasible_with_where_and_why(panda):
    result = door_result(radius=0.15, degrees=360, interaction="rigid")
    traj = trajectory_to_dict(plan(result, panda, "rigid"))
    assert not traj["feasible"]
    failure = traj["infeasible"][0]
    assert failure["why"] and "angle" in failure["where"]
    assert 0 <= failure["sample"] < len(traj["t"])


def test_drawer_rigid_keeps_orientation(panda):
    result = drawer_result()
    traj = trajectory_to_dict(plan(result, panda, "rigid"))
    assert traj["feasible"], traj.get("infeasible")
    check_trajectory(traj, result)


def test_unreachable_task_is_infeasible(panda):
    result = door_result(center=(0.0, 0.0, 0.5))
    options = PlanOptions(world_T_base=pin.SE3(np.eye(3), np.array([3.0, 0.0, 0.0])))
    traj = plan(result, panda, "slip", options)
    assert not traj.feasible
    assert "reach" in traj.infeasible_reason


@pytest.mark.parametrize("name", ["ur5", "xarm7"])
def test_other_arms_plan_a_door_with_slip(name):
    result = door_result(radius=0.25, degrees=80)
    traj = trajectory_to_dict(plan(result, load_arm(name), "slip"))
    assert traj["feasible"], traj.get("infeasible")
    check_trajectory(traj, result)


@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_self_collision_check_agrees_with_testing_every_pair(name):
    from execute.self_collision import in_self_collision

    arm = load_arm(name)
    model, geometry = arm.model, arm.collision_model
    data, geometry_data = model.createData(), geometry.createData()
    rng = np.random.default_rng(11)
    hits = 0
    for q in rng.uniform(arm.lower_limits, arm.upper_limits, (1500, arm.nq)):
        every_pair = pin.computeCollisions(model, data, geometry, geometry_data, q, False)
        assert in_self_collision(arm, q) == every_pair
        hits += every_pair
    assert hits > 20  # the sample holds colliding configurations too


def test_hand_turn_counts_a_full_circle():
    """A hand that turns a crank once ends where it began but has turned 360 deg."""
    from scipy.spatial.transform import Rotation

    from execute.planner import hand_turn

    angles = np.linspace(0.0, 2.0 * np.pi, 721)
    R_tool = Rotation.from_rotvec(np.outer(angles, [0.0, 0.0, 1.0])).as_matrix()
    total, twist = hand_turn(R_tool, np.array([0.0, 0.0, 1.0]))
    assert np.degrees(total) == pytest.approx(360.0, abs=0.1)
    assert np.degrees(twist) == pytest.approx(360.0, abs=0.1)
