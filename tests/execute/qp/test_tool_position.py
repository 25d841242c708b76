"""ToolPosition: its error is the step onto the target, and it changes with q as minus the Jacobian's linear rows."""

import numpy as np
import pinocchio as pin

from execute.qp.tool_position import ToolPosition


def _tool(panda, q):
    data = panda.model.createData()
    pin.framesForwardKinematics(panda.model, data, q)
    return data.oMf[panda.tool_frame_id].translation.copy()


def test_weights_are_one_over_the_tolerance_squared():
    assert np.allclose(ToolPosition(2e-3).weights, 1 / 2e-3 ** 2)


def test_the_error_changes_with_q_as_minus_the_linear_jacobian(panda):
    term, q = ToolPosition(2e-3), panda.q_reference.copy()
    target = _tool(panda, q) + np.array([0.01, -0.02, 0.005])
    J = pin.computeFrameJacobian(panda.model, panda.model.createData(), q, panda.tool_frame_id,
                                 pin.LOCAL_WORLD_ALIGNED)
    h = 1e-6
    numeric = np.column_stack([(term.error(_tool(panda, q + h * e), target)
                                - term.error(_tool(panda, q - h * e), target)) / (2 * h)
                               for e in np.eye(panda.nq)])
    assert np.allclose(numeric, -J[:3], atol=1e-6)


def test_the_least_squares_step_on_the_error_reaches_the_target_to_second_order(panda):
    term, q = ToolPosition(2e-3), panda.q_reference.copy()
    J = pin.computeFrameJacobian(panda.model, panda.model.createData(), q, panda.tool_frame_id,
                                 pin.LOCAL_WORLD_ALIGNED)
    for size in (1e-2, 1e-3):
        target = _tool(panda, q) + size * np.array([0.6, -0.8, 0.0])
        dq = np.linalg.lstsq(J[:3], term.error(_tool(panda, q), target), rcond=None)[0]
        miss = np.linalg.norm(_tool(panda, q + dq) - target)
        assert miss < 10 * size ** 2   # first-order model: the miss shrinks as the square
