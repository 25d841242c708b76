"""RigidRotation: its error is the rotation vector onto the target (closed form), and at the target it
changes with q as minus the Jacobian's angular rows (finite differences)."""

import math

import numpy as np
import pinocchio as pin
from scipy.spatial.transform import Rotation

from execute.qp.rigid_rotation import RigidRotation


def test_the_error_is_the_rotation_vector_that_turns_onto_the_target():
    target = Rotation.from_euler("xyz", [0.3, -0.2, 1.0]).as_matrix()
    w = np.array([0.1, -0.05, 0.2])
    R = pin.exp3(-w) @ target                  # w short of the target, in the base frame
    assert np.allclose(RigidRotation(math.radians(1.0)).error(R, target), w, atol=1e-12)


def test_weights_and_no_extra_curvature():
    term = RigidRotation(math.radians(2.0))
    assert np.allclose(term.weights, 1 / math.radians(2.0) ** 2)
    H = np.eye(7)
    term.add_curvature(H, np.ones((6, 7)), np.eye(3))
    assert np.array_equal(H, np.eye(7))


def test_at_the_target_the_error_changes_as_minus_the_angular_jacobian(panda):
    term, q = RigidRotation(math.radians(1.0)), panda.q_reference.copy()
    data = panda.model.createData()

    def rotation(q):
        pin.framesForwardKinematics(panda.model, data, q)
        return data.oMf[panda.tool_frame_id].rotation.copy()

    target = rotation(q)
    J = pin.computeFrameJacobian(panda.model, data, q, panda.tool_frame_id, pin.LOCAL_WORLD_ALIGNED)
    h = 1e-6
    numeric = np.column_stack([(term.error(rotation(q + h * e), target) - term.error(rotation(q - h * e), target))
                               / (2 * h) for e in np.eye(panda.nq)])
    assert np.allclose(numeric, -J[3:], atol=1e-6)
