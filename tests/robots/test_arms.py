"""The arms: reduced models, tool frames, slip axes, limits, collision pairs."""

import os

import numpy as np
import pinocchio as pin
import pytest

from robots.arms import ARM_NAMES, TOOL_FRAME_NAME, load_arm
from robots.exceptions import RobotsError


@pytest.fixture(scope="module", params=ARM_NAMES)
def arm(request):
    return load_arm(request.param)


def test_at_least_panda_ur5_xarm7_with_panda_default():
    assert ARM_NAMES[0] == "panda" and {"ur5", "xarm7"} <= set(ARM_NAMES)


def test_reduced_model_drives_the_arm_joints_only(arm):
    expected = {"panda": 7, "ur5": 6, "xarm7": 7}[arm.name]
    assert arm.model.nq == arm.model.nv == expected == len(arm.joint_names)
    assert all(arm.model.joints[arm.model.getJointId(n)].nq == 1 for n in arm.joint_names)
    assert np.all(arm.lower_limits < arm.upper_limits) and np.all(arm.velocity_limits > 0)


def test_tool_frame_is_frame_T_tool_from_the_named_urdf_frame(arm):
    # Independent: the full URDF model, the named frame, composed with frame_T_tool.
    full = pin.buildModelFromUrdf(arm.urdf_path)
    full_data = full.createData()
    data = arm.model.createData()
    rng = np.random.default_rng(3)
    for q in rng.uniform(arm.lower_limits, arm.upper_limits, size=(5, arm.nq)):
        q_full = pin.neutral(full)
        for name, value in zip(arm.joint_names, q):
            q_full[full.joints[full.getJointId(name)].idx_q] = value
        pin.framesForwardKinematics(full, full_data, q_full)
        expected = full_data.oMf[full.getFrameId(arm.tool_frame)] * arm.frame_T_tool
        pin.framesForwardKinematics(arm.model, data, q)
        got = data.oMf[arm.model.getFrameId(TOOL_FRAME_NAME)]
        assert np.allclose(got.homogeneous, expected.homogeneous, atol=1e-9)


def test_panda_tool_point_is_between_the_fingertips_and_slip_axis_across_the_fingers():
    arm = load_arm("panda")
    full = pin.buildModelFromUrdf(arm.urdf_path)
    data = full.createData()
    q = pin.neutral(full)
    pin.framesForwardKinematics(full, data, q)
    tcp = data.oMf[full.getFrameId("panda_hand_tcp")]
    tool = data.oMf[full.getFrameId(arm.tool_frame)] * arm.frame_T_tool
    assert np.allclose(tcp.translation, tool.translation, atol=1e-6)
    # The finger joint's axis (travel direction) in the tool frame.
    finger = full.joints[full.getJointId("panda_finger_joint1")]
    travel_world = data.oMi[full.getJointId("panda_finger_joint1")].rotation @ np.array(
        finger.shortname() == "JointModelPY" and [0, 1.0, 0] or [1.0, 0, 0])
    travel_tool = tool.rotation.T @ travel_world
    assert abs(travel_tool @ arm.tool_slip_axis) < 1e-9
    assert abs(arm.tool_approach_axis @ arm.tool_slip_axis) < 1e-12


def test_self_collision_pairs_exist_and_reference_posture_is_free(arm):
    assert len(arm.self_collision_pairs) > 5
    data, geometry_data = arm.model.createData(), arm.collision_model.createData()
    assert not pin.computeCollisions(arm.model, data, arm.collision_model, geometry_data,
                                     arm.q_reference, True)


def test_meshes_load_from_package_dirs(arm):
    assert arm.urdf.startswith(arm.urdf.split("/")[0]) and not os.path.isabs(arm.urdf)
    assert os.path.isfile(arm.urdf_path)
    visual = pin.buildGeomFromUrdf(pin.buildModelFromUrdf(arm.urdf_path), arm.urdf_path,
                                   pin.GeometryType.VISUAL, package_dirs=arm.package_dirs)
    assert all(os.path.isfile(g.meshPath) for g in visual.geometryObjects)


def test_reach_covers_reference_posture(arm):
    data = arm.model.createData()
    pin.framesForwardKinematics(arm.model, data, arm.q_reference)
    distance = np.linalg.norm(data.oMf[arm.tool_frame_id].translation - arm.shoulder_position)
    assert 0.2 < distance < arm.reach_m < 1.5


def test_load_arm_is_cached_and_rejects_unknown_names():
    assert load_arm("panda") is load_arm("panda")
    with pytest.raises(RobotsError, match="unknown robot 'kuka'"):
        load_arm("kuka")


# -- any arm: other example-robot-data models and a user's URDF ---------------

def test_another_example_robot_data_arm_gets_a_tool_frame_and_default_limits():
    from robots.limits import DEFAULT_ACCELERATION

    arm = load_arm("ur10")
    assert arm.tool_frame == "tool0" and arm.nq == 6
    assert np.all(arm.acceleration_limits == DEFAULT_ACCELERATION)
    assert "defaults" in arm.limits.source
    # ur10 ships no SRDF: pairs were added, minus adjacent ones and those touching at q0.
    pairs = arm.self_collision_pairs
    assert pairs and not in_self_collision_at(arm, arm.q_reference)


def in_self_collision_at(arm, q):
    data, geometry_data = arm.model.createData(), arm.collision_model.createData()
    return pin.computeCollisions(arm.model, data, arm.collision_model, geometry_data, q, True)


def test_user_urdf_matches_the_tuned_model_and_takes_the_slip_axis():
    from robots.arms import load_urdf_arm

    panda = load_arm("panda")
    srdf = os.path.join(os.path.dirname(os.path.dirname(panda.urdf_path)), "srdf", "panda.srdf")
    axis = np.array([0.0, 1.0, 1.0]) / np.sqrt(2)
    user = load_urdf_arm(panda.urdf_path, "panda_hand", srdf if os.path.isfile(srdf) else None,
                         tuple(panda.package_dirs), slip_axis=axis)
    assert user.joint_names == panda.joint_names
    rng = np.random.default_rng(5)
    data_user, data_panda = user.model.createData(), panda.model.createData()
    hand_user, hand_panda = user.model.getFrameId("panda_hand"), panda.model.getFrameId("panda_hand")
    for q in rng.uniform(panda.lower_limits, panda.upper_limits, (5, 7)):
        pin.framesForwardKinematics(user.model, data_user, q)
        pin.framesForwardKinematics(panda.model, data_panda, q)
        assert np.allclose(data_user.oMf[hand_user].homogeneous,
                           data_panda.oMf[hand_panda].homogeneous, atol=1e-9)
        tool = data_user.oMf[user.tool_frame_id]
        # Held point at the frame; the tool's slip axis (x) along the given axis.
        assert np.allclose(tool.translation, data_user.oMf[hand_user].translation)
        assert np.allclose(tool.rotation @ user.tool_slip_axis,
                           data_user.oMf[hand_user].rotation @ axis, atol=1e-9)
    assert "defaults" in user.limits.source   # whatever the file is called


def test_user_urdf_errors_name_the_file(tmp_path):
    from robots.arms import load_urdf_arm

    with pytest.raises(RobotsError, match="no such URDF"):
        load_urdf_arm(str(tmp_path / "none.urdf"), "tool0")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/></robot>")
    with pytest.raises(RobotsError, match="bad.urdf|no joints"):
        load_urdf_arm(str(bad), "a")


def test_documented_limits_name_their_source():
    from robots.limits import ARM_LIMITS

    panda = load_arm("panda")
    assert panda.acceleration_limits.tolist() == [15, 7.5, 10, 12.5, 15, 20, 20]
    assert panda.jerk_limits.tolist() == [7500, 3750, 5000, 6250, 7500, 10000, 10000]
    assert (panda.limits.grip_continuous_N, panda.limits.grip_peak_N) == (70.0, 140.0)
    for name, limits in ARM_LIMITS.items():
        assert load_arm(name).acceleration_limits.shape == (load_arm(name).nq,)
        assert limits.source and limits.grip_continuous_N <= limits.grip_peak_N
