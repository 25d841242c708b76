"""Base placement (execute.placement) in a world whose up is not z."""

import math

import numpy as np
import pinocchio as pin
import pytest

from execute.placement import horizontal_axes, upright_rotation
from execute.planner import plan
from robots.arms import load_arm


def _rotated(result, R, up):
    """``result`` seen in a frame rotated by ``R`` (world' = R world), with its ``up``."""
    params = {key: (R @ np.asarray(value, float)).tolist() if isinstance(value, list) else value
              for key, value in result["parameters"].items()}
    return {**result, "parameters": params, "up": list(up)}


def test_upright_rotation_stands_on_the_floor_of_up():
    for up in (np.array([0.0, 0.0, 1.0]), np.array([0.0, -1.0, 0.0]), np.array([1.0, 1.0, 1.0]) / math.sqrt(3)):
        h0, h1 = horizontal_axes(up)
        assert np.allclose([h0 @ up, h1 @ up, h0 @ h1], 0.0) and np.allclose(np.cross(h0, h1), up)
        R = upright_rotation(up, 0.7)
        assert np.allclose(R.T @ R, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
        assert np.allclose(R[:, 2], up) and R[:, 0] @ h1 == pytest.approx(math.sin(0.7))
    assert np.allclose(upright_rotation(np.array([0.0, 0, 1]), 0.7), pin.utils.rotate("z", 0.7))


def test_a_camera_frame_door_plans_as_the_z_up_one_turned(door_result):
    # A camera's frame: y down, z forward. The same door, the same arm: the searched
    # placement and the joint path must be the z-up ones turned with the world.
    R = pin.utils.rotate("x", math.pi / 2)    # world' = R world: up is -y', as in a camera's frame
    up = R @ np.array([0.0, 0.0, 1.0])
    result = door_result(radius=0.3, degrees=80, duration=3.0, center=(0.6, 0.0, 0.5))
    arm = load_arm("panda")
    level = plan(result, arm, "slip")
    turned = plan(_rotated(result, R, up), arm, "slip")
    assert level.feasible and turned.feasible, turned.infeasible_reason
    assert np.allclose(turned.world_T_base.rotation[:, 2], up, atol=1e-9)   # standing upright
    assert np.allclose(turned.world_T_base.rotation, R @ level.world_T_base.rotation, atol=1e-9)
    assert np.allclose(turned.world_T_base.translation, R @ level.world_T_base.translation, atol=1e-9)
    assert np.allclose(turned.q, level.q, atol=1e-6)
    # Without up, the base would stand on a floor that is not there: z' is the camera's forward.
    unaware = plan({**_rotated(result, R, up), "up": None}, arm, "slip")
    assert not np.allclose(unaware.world_T_base.rotation[:, 2], up, atol=0.1)
