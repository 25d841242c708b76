"""Batched tool-frame forward kinematics against Pinocchio, one configuration at a time."""

import numpy as np
import pinocchio as pin
import pytest

from execute.kinematics import PathKinematics
from robots.arms import ARM_NAMES, load_arm


@pytest.mark.parametrize("name", ARM_NAMES)
def test_batched_poses_match_pinocchio(name):
    arm = load_arm(name)
    kinematics = PathKinematics(arm.model, arm.tool_frame_id)
    assert kinematics.batched
    Q = np.random.default_rng(7).uniform(arm.lower_limits, arm.upper_limits, (200, arm.nq))
    P, R = kinematics.tool_poses(Q)
    data = arm.model.createData()
    for k, q in enumerate(Q):
        pin.framesForwardKinematics(arm.model, data, q)
        assert np.allclose(P[k], data.oMf[arm.tool_frame_id].translation, atol=1e-12)
        assert np.allclose(R[k], data.oMf[arm.tool_frame_id].rotation, atol=1e-12)


def test_other_joint_types_fall_back_to_pinocchio():
    # A free-flyer root is not a revolute joint: one configuration at a time.
    model = pin.buildSampleModelHumanoidRandom()
    frame = model.getFrameId("rarm6_body")
    kinematics = PathKinematics(model, frame)
    assert not kinematics.batched
    Q = np.array([pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq)) for _ in range(5)])
    P, R = kinematics.tool_poses(Q)
    data = model.createData()
    pin.framesForwardKinematics(model, data, Q[3])
    assert np.allclose(P[3], data.oMf[frame].translation) and np.allclose(R[3], data.oMf[frame].rotation)
