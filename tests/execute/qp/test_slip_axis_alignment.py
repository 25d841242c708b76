"""SlipAxisAlignment: the error turns the tool's slip axis onto the target (closed form); the Hessian
weighs rotation about the axis by the still weight (closed form); at alignment the error changes with q
as minus the Jacobian's angular rows across the axis (finite differences)."""

import math

import numpy as np
import pinocchio as pin
from scipy.spatial.transform import Rotation

from execute.qp.slip_axis_alignment import SlipAxisAlignment, align

TOL = math.radians(1.0)
AXIS = np.array([1.0, 0.0, 0.0])


def test_the_error_turns_the_axis_onto_the_target_the_shortest_way():
    R = Rotation.from_euler("zyx", [0.4, 0.3, -0.7]).as_matrix()
    target = np.array([0.2, 0.9, -0.4]) / np.linalg.norm([0.2, 0.9, -0.4])
    error = SlipAxisAlignment(TOL, 0.05, AXIS).error(R, target)
    a = R @ AXIS
    assert np.allclose(pin.exp3(error) @ a, target, atol=1e-12)
    assert math.isclose(np.linalg.norm(error), math.acos(a @ target), abs_tol=1e-12)
    assert abs(error @ a) < 1e-12 and np.allclose(align(a, a), 0.0)


def test_rotation_about_the_axis_costs_the_still_weight_and_across_it_the_full_one():
    rng = np.random.default_rng(0)
    term = SlipAxisAlignment(TOL, 0.05, AXIS)
    R = Rotation.random(random_state=1).as_matrix()
    J = rng.normal(size=(6, 7))
    W = np.r_[np.zeros(3), term.weights]          # the rotation rows only
    H = J.T @ (W[:, None] * J)
    term.add_curvature(H, J, R)
    a = R @ AXIS
    o2, s2 = 1 / TOL ** 2, 0.05 / TOL ** 2
    for dq in rng.normal(size=(5, 7)):
        omega = J[3:] @ dq
        about = (a @ omega) * a
        expected = o2 * (omega - about) @ (omega - about) + s2 * about @ about
        assert math.isclose(dq @ H @ dq, expected, rel_tol=1e-9)


def test_at_alignment_the_error_changes_as_minus_the_angular_jacobian_across_the_axis(panda):
    term, q = SlipAxisAlignment(TOL, 0.05, panda.tool_slip_axis), panda.q_reference.copy()
    data = panda.model.createData()

    def rotation(q):
        pin.framesForwardKinematics(panda.model, data, q)
        return data.oMf[panda.tool_frame_id].rotation.copy()

    a = rotation(q) @ panda.tool_slip_axis
    J = pin.computeFrameJacobian(panda.model, data, q, panda.tool_frame_id, pin.LOCAL_WORLD_ALIGNED)
    h = 1e-6
    numeric = np.column_stack([(term.error(rotation(q + h * e), a) - term.error(rotation(q - h * e), a))
                               / (2 * h) for e in np.eye(panda.nq)])
    assert np.allclose(numeric, -(np.eye(3) - np.outer(a, a)) @ J[3:], atol=1e-6)
