"""A tool given by hand (--tool-offset, --tool-rpy): the held point where it is said to be,
against a model built afresh from the URDF, and a stand-in gripper where the URDF has none."""

import numpy as np
import pinocchio as pin
import pytest

from robots.arms import load_arm
from robots.exceptions import RobotsError
from robots.tool import tool_placement, with_tool


@pytest.fixture(scope="module")
def ur10():
    return load_arm("ur10")


def test_the_held_point_is_the_flange_times_the_offset(ur10):
    frame_T_tool = tool_placement([0.01, -0.02, 0.15], np.radians([10.0, -20.0, 30.0]))
    arm = with_tool(ur10, frame_T_tool)
    full = pin.buildModelFromUrdf(ur10.urdf_path)        # the URDF's own model, not the planner's
    full_data, data = full.createData(), arm.model.createData()
    flange = full.getFrameId(ur10.tool_frame)
    columns = [full.joints[full.getJointId(name)].idx_q for name in arm.joint_names]
    for q in np.random.default_rng(4).uniform(-np.pi, np.pi, (20, arm.nq)):
        q_full = pin.neutral(full)
        q_full[columns] = q
        pin.framesForwardKinematics(full, full_data, q_full)
        pin.framesForwardKinematics(arm.model, data, q)
        expected = full_data.oMf[flange] * frame_T_tool
        assert np.allclose(data.oMf[arm.tool_frame_id].homogeneous, expected.homogeneous, atol=1e-9)


def test_rpy_turns_the_tool_axes(ur10):
    frame_T_tool = tool_placement([0.0, 0.0, 0.1], [0.0, 0.0, np.pi / 2])
    # Yaw a quarter turn: the slip axis (tool x) lies along the flange's y.
    assert np.allclose(frame_T_tool.rotation @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])


def test_a_stand_in_gripper_and_a_longer_reach_the_cached_arm_untouched(ur10):
    bare_placement = ur10.model.frames[ur10.tool_frame_id].placement.copy()
    arm = with_tool(ur10, tool_placement([0.0, 0.0, 0.15]))
    assert not arm.spec.gripper_in_urdf and arm.spec.tool_offset_m == pytest.approx(0.15)
    assert "stand-in gripper" in arm.gripper
    # Measured again, on the same sampled configurations: further out, by at most the offset
    # (the triangle inequality at each configuration).
    assert ur10.reach_m < arm.reach_m <= ur10.reach_m + 0.15 + 1e-9
    assert ur10.model.frames[ur10.tool_frame_id].placement == bare_placement
    assert ur10.spec.gripper_in_urdf and load_arm("ur10") is ur10
    short = with_tool(ur10, tool_placement([0.0, 0.0, 0.01]))
    assert short.spec.gripper_in_urdf    # too short for the stand-in cylinder


@pytest.mark.parametrize("offset, rpy", [([0.0, 0.0, float("nan")], [0, 0, 0]), ([0.0, 0.0, 2.0], [0, 0, 0]),
                                         ([0.0, 0.0, 0.1], [0, float("inf"), 0])])
def test_bad_tool_placements_are_one_line_errors(offset, rpy):
    with pytest.raises(RobotsError, match="--tool-offset") as raised:
        tool_placement(offset, rpy)
    assert "\n" not in str(raised.value)
