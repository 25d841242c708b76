"""execute.hand_clearance: signed distances against a closed form (a box hand against a plane), the
hand's clearance against the collision check's verdict, and the cone's grasps holding the handle."""

import math

import coal
import numpy as np
import pinocchio as pin
import pytest
from conftest import make_door_result
from scipy.spatial.transform import Rotation

from execute.environment import EnvironmentSettings, environment_for
from execute.environment_check import EnvironmentCheck
from execute.hand_clearance import HandClearance, cone_grasp, signed_distance
from execute.hand_contact import HandContact
from execute.task import base_task, task_from_result

HALF = np.array([0.03, 0.1, 0.05])   # the box hand's half sides, m (a Franka Hand's size)
SLAB = np.array([1.0, 1.0, 0.2])     # the plane: a slab's face, far wider than the hand and thick


@pytest.mark.parametrize("seed", range(8))
def test_a_box_hand_against_a_plane_is_its_centre_height_less_its_support_along_the_normal(seed):
    """Closed form: a box with half sides h at R, c against the plane n.x = 0 (the slab's top face)
    is ``n.c - sum_i h_i |n . R e_i|`` away, apart or (negative) the depth it reaches in; the box
    placed near the middle of the face, so the face, not an edge, is nearest."""
    rng = np.random.default_rng(seed)
    R = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
    support = float(np.sum(HALF * np.abs(R[2])))                   # n = z
    for height in (support + 0.03, support + 0.002, support - 0.004, support - 0.02):
        centre = np.r_[rng.uniform(-0.05, 0.05, 2), height]
        d = signed_distance(coal.Box(*(2 * HALF)), pin.SE3(R, centre),
                            coal.Box(*SLAB), pin.SE3(np.eye(3), np.array([0.0, 0.0, -SLAB[2] / 2])))
        assert d == pytest.approx(height - support, abs=1e-6)


def test_the_hands_clearance_says_touching_exactly_where_the_collision_check_does(panda):
    """The Panda's hand at grasps turned and tilted on a 90 deg door's handle (5 cm off the leaf), along
    the path: the least signed distance is below the 10 mm clearance exactly where HandContact (coal's
    collision with that security margin) says the hand touches; both verdicts seen, and the nearest
    pair the distance names is one HandContact reports touching there."""
    result = make_door_result(radius=0.4, degrees=90.0, center=(0.55, 0.0, 0.45))
    task = task_from_result(result, 100.0)
    settings = EnvironmentSettings()
    hand = HandContact(EnvironmentCheck(panda, environment_for(task, result, settings), pin.SE3.Identity()))
    clearance, btask = HandClearance(hand), base_task(task, pin.SE3.Identity())
    axis = task.handle_axis / np.linalg.norm(task.handle_axis)
    finger = np.cross(axis, task.tool_position[0] - np.asarray(task.constraint.center))
    verdicts = []
    for offset in np.radians([0.0, 40.0, 90.0, 135.0]):
        for tilt in np.radians([0.0, 60.0, -90.0]):
            R0 = cone_grasp(axis, finger / np.linalg.norm(finger), 1.0, -1.0, offset, tilt)
            for k in (0, 200, 400):
                d, _, _ = clearance.nearest(btask.positions[k], R0, k)
                if abs(d - settings.clearance_m) < 1e-4:
                    continue  # on the margin itself the two may round either way
                touching = hand.touching(btask.positions[k], R0, k)
                assert (d < settings.clearance_m) == (touching is not None)
                verdicts.append(touching is not None)
    assert any(verdicts) and not all(verdicts)


@pytest.mark.parametrize("tilt_deg", [-90.0, -45.0, 0.0, 30.0, 90.0])
def test_a_cone_grasp_holds_the_handle_along_its_axis_and_keeps_its_finger_travel_at_any_tilt(tilt_deg):
    """The tilt turns the approach about the finger travel (tool y): the handle stays on its axis
    (``R R_y(-tilt) x``), the finger travel is the one turned ``offset`` about the handle, tool z =
    x cross y before the tilt; a right-handed rotation."""
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    finger = np.cross(axis, [0.0, 0.0, 1.0])
    finger /= np.linalg.norm(finger)
    offset, tilt = math.radians(7.0), math.radians(tilt_deg)
    R = cone_grasp(axis, finger, -1.0, 1.0, offset, tilt)
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.linalg.det(R) == pytest.approx(1.0)
    assert np.allclose(R @ np.array([math.cos(tilt), 0.0, math.sin(tilt)]), -axis, atol=1e-12)
    assert np.allclose(R[:, 1], Rotation.from_rotvec(offset * axis).apply(finger), atol=1e-12)
    assert R[:, 1] @ axis == pytest.approx(0.0, abs=1e-12)
