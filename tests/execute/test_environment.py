"""The environment a constraint implies (execute.environment, execute.environment_check).

Checked with coal distances computed here, point by point, against the
geometry the docstring promises: the handle stands off the object by the
standoff on the side away from the person; sizes cover what the defaults say.
"""

import math

import coal
import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

from execute.environment import EnvironmentSettings, environment_for
from execute.environment_check import EnvironmentCheck
from execute.task import task_from_result
from robots.arms import load_arm

SETTINGS = EnvironmentSettings()


def _door_result(degrees=80.0, axis=(0, 0, 1), quaternion=None):
    n = 201
    t = np.linspace(0, 2, n)
    demo = {"t": t.tolist(), "coordinate": np.linspace(0, math.radians(degrees), n).tolist()}
    if quaternion is not None:
        demo["start_quaternion"] = list(quaternion)
    return {"base": "axial", "interaction": "rigid", "demonstration": demo,
            "parameters": {"axis": list(axis), "center": [0.6, 0.0, 0.5], "radius": 0.4,
                           "zero_direction": [0.0, -1.0, 0.0]}}


def _distance_to_point(obstacle, k, point):
    """coal distance from a point (a tiny sphere) to the obstacle's box at sample k."""
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    box_T = obstacle.at(k)
    return coal.distance(obstacle.shape(), coal.Transform3s(box_T[:3, :3], box_T[:3, 3]),
                         coal.Sphere(1e-6), coal.Transform3s(np.eye(3), np.asarray(point)),
                         request, result) + 1e-6


def _by_name(environment, name):
    return next(o for o in environment.obstacles if o.name == name)


def test_door_leaf_stands_off_the_handle_and_turns_with_the_door():
    result = _door_result()
    task = task_from_result(result, 100.0)
    environment = environment_for(task, result)
    leaf = _by_name(environment, "door leaf")
    assert leaf.moving
    for k in (0, 100, len(task.t) - 1):
        assert _distance_to_point(leaf, k, task.tool_position[k]) == pytest.approx(
            SETTINGS.handle_standoff_m, abs=1e-6)
    # The leaf at k is the leaf at 0 turned about the hinge by the door's angle.
    k = 150
    turn = Rotation.from_rotvec(task.hinge_axis * (task.coordinate[k] - task.coordinate[0]))
    assert np.allclose(turn.as_matrix() @ leaf.at(0)[:3, :3], leaf.at(k)[:3, :3], atol=1e-9)
    # It spans from the hinge to past the handle, 0.3 m above and below it.
    a, centre = task.hinge_axis, np.asarray(result["parameters"]["center"])
    behind = leaf.at(k)[:3, 2] * math.copysign(1, leaf.at(k)[:3, 2] @ (leaf.at(k)[:3, 3] - task.tool_position[k]))
    inside = task.tool_position[k] + behind * (SETTINGS.handle_standoff_m + 0.01)
    hinge_side = centre + behind * (SETTINGS.handle_standoff_m + 0.01)
    for point in (inside, hinge_side, inside + 0.29 * a, inside - 0.29 * a):
        assert _distance_to_point(leaf, k, point) < 1e-5
    assert _distance_to_point(leaf, k, inside + 0.31 * a) > 1e-3


def test_door_opens_towards_the_person_and_its_frame_lies_behind_the_closed_leaf():
    result = _door_result()
    task = task_from_result(result, 100.0)
    environment = environment_for(task, result)
    # Without tong orientation the door swings towards the person.
    swing = task.tool_position[1] - task.tool_position[0]
    assert environment.person_side @ swing > 0
    frame = _by_name(environment, "door frame")
    assert not frame.moving
    closed_handle = task.tool_position[0]
    depth = SETTINGS.handle_standoff_m + SETTINGS.leaf_thickness_m + SETTINGS.gap_m
    assert _distance_to_point(frame, 0, closed_handle) == pytest.approx(depth, abs=1e-6)
    assert _distance_to_point(frame, 0, closed_handle - environment.person_side * (depth + 0.01)) < 1e-5


@pytest.mark.parametrize("towards", [1.0, -1.0])
def test_tongs_decide_the_object_side(towards):
    result = _door_result()
    task = task_from_result(result, 100.0)
    leaf_normal = np.cross(task.hinge_axis, np.array([0.0, -1.0, 0.0]))   # at angle 0
    x = towards * leaf_normal                                            # hand -> handle
    R = np.column_stack([x, task.hinge_axis, np.cross(x, task.hinge_axis)])
    result = _door_result(quaternion=Rotation.from_matrix(R).as_quat())
    task = task_from_result(result, 100.0)
    environment = environment_for(task, result)
    assert environment.side_from == "tongs"
    assert environment.person_side @ x < 0
    # The leaf lies along the tongs, from hand to handle, behind the handle.
    leaf = _by_name(environment, "door leaf")
    behind = task.tool_position[0] + x * (SETTINGS.handle_standoff_m + 0.01)
    assert _distance_to_point(leaf, 0, behind) < 1e-5
    assert _distance_to_point(leaf, 0, task.tool_position[0] - x * 0.01) > 0.05


def test_drawer_front_moves_with_the_handle_and_the_cabinet_surrounds_the_rail():
    n = 101
    result = {"base": "prismatic", "interaction": "rigid",
              "parameters": {"direction": [1.0, 0.0, 0.0], "origin": [0.5, 0.0, 0.4]},
              "demonstration": {"t": np.linspace(0, 2, n).tolist(),
                                "coordinate": np.linspace(0, -0.3, n).tolist()}}
    task = task_from_result(result, 100.0)
    environment = environment_for(task, result)
    # Pulled along -x: the person stands at -x, the cabinet at +x.
    assert environment.person_side == pytest.approx([-1.0, 0.0, 0.0])
    front = _by_name(environment, "drawer front")
    for k in (0, 60, len(task.t) - 1):
        assert _distance_to_point(front, k, task.tool_position[k]) == pytest.approx(
            SETTINGS.handle_standoff_m, abs=1e-6)
    cabinet = _by_name(environment, "cabinet")
    closed = np.array([0.5, 0.0, 0.4])
    face = closed + np.array([SETTINGS.handle_standoff_m + SETTINGS.leaf_thickness_m
                              + SETTINGS.gap_m + 1e-3, 0.0, 0.0])
    for offset in ([0, 0.39, 0], [0, -0.39, 0], [0, 0, 0.39], [0, 0, -0.39]):
        assert _distance_to_point(cabinet, 0, face + np.array(offset)) < 1e-5
    assert _distance_to_point(cabinet, 0, face + np.array([0, 0.41, 0])) > 5e-3


def test_table_lies_below_the_wiped_patch_with_its_margin():
    n = 201
    s = np.linspace(0, 1, n)
    coordinate = np.column_stack([0.3 * s, 0.1 * np.sin(2 * math.pi * s)])
    result = {"base": "planar", "interaction": "free",
              "parameters": {"normal": [0.0, 0.0, -1.0], "origin": [0.5, 0.2, 0.7],
                             "plane_axes": [[1, 0, 0], [0, 1, 0]]},
              "demonstration": {"t": np.linspace(0, 2, n).tolist(), "coordinate": coordinate.tolist()}}
    task = task_from_result(result, 100.0)
    environment = environment_for(task, result)
    assert environment.person_side == pytest.approx([0.0, 0.0, 1.0])   # the normal's sign is free
    surface = _by_name(environment, "surface")
    top = 0.7 - SETTINGS.handle_standoff_m
    low, high = task.tool_position[:, :2].min(axis=0), task.tool_position[:, :2].max(axis=0)
    for x, y in [(low[0] - 0.149, low[1] - 0.149), (high[0] + 0.149, high[1] + 0.149)]:
        assert _distance_to_point(surface, 0, [x, y, top + 0.02]) == pytest.approx(0.02, abs=1e-6)
        assert _distance_to_point(surface, 0, [x, y, top - 0.01]) < 1e-6
    assert _distance_to_point(surface, 0, [high[0] + 0.16, high[1], top - 0.01]) > 5e-3


@pytest.mark.parametrize("arm_name", ["panda", "ur5"])
def test_contacts_agree_with_coal_distances_on_a_fresh_model(arm_name):
    arm = load_arm(arm_name)
    result = _door_result()
    task = task_from_result(result, 100.0)
    environment = environment_for(task, result)
    world_T_base = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.2]))
    check = EnvironmentCheck(arm, environment, world_T_base)
    # Fresh: the arm's own collision model, its own data, coal.distance per pair.
    model, data = arm.model, arm.model.createData()
    geometry_data = arm.collision_model.createData()
    rng = np.random.default_rng(3)
    seen = set()
    for q in rng.uniform(arm.lower_limits, arm.upper_limits, (60, arm.nq)):
        k = int(rng.integers(len(task.t)))
        pin.updateGeometryPlacements(model, data, arm.collision_model, geometry_data, q)
        nearest = math.inf
        for i, geometry in enumerate(arm.collision_model.geometryObjects):
            world_T_geometry = world_T_base * geometry_data.oMg[i]
            for obstacle in environment.obstacles:
                box_T = obstacle.at(k)
                nearest = min(nearest, coal.distance(
                    geometry.geometry, coal.Transform3s(world_T_geometry.rotation,
                                                        world_T_geometry.translation),
                    obstacle.shape(), coal.Transform3s(box_T[:3, :3], box_T[:3, 3]),
                    coal.DistanceRequest(), coal.DistanceResult()))
        if abs(nearest - SETTINGS.clearance_m) < 2e-3:
            continue  # too close to the margin to call
        expected = nearest < SETTINGS.clearance_m
        if arm.spec.gripper_in_urdf or not expected:
            assert check.in_contact(q, k) >= expected
        if arm.spec.gripper_in_urdf:
            assert check.in_contact(q, k) == expected
        seen.add(expected)
    assert seen == {True, False}


def test_modelled_gripper_reaches_from_the_flange_towards_the_held_point():
    arm = load_arm("ur5")
    n = 51
    result = {"base": "planar", "interaction": "free",
              "parameters": {"normal": [0.0, 0.0, 1.0], "origin": [0.4, 0.0, 0.3],
                             "plane_axes": [[1, 0, 0], [0, 1, 0]]},
              "demonstration": {"t": np.linspace(0, 1, n).tolist(),
                                "coordinate": np.zeros((n, 2)).tolist()}}
    task = task_from_result(result, 50.0)
    environment = environment_for(task, result)
    check = EnvironmentCheck(arm, environment, pin.SE3.Identity())
    names = [g.name for g in check.geometry_model.geometryObjects]
    assert "slipkit_gripper" in names
    gripper = check.geometry_model.geometryObjects[names.index("slipkit_gripper")]
    assert gripper.geometry.halfLength * 2 == pytest.approx(
        arm.spec.tool_offset_m - SETTINGS.gripper_tip_clearance_m)


def test_frame_lies_behind_the_most_closed_leaf_of_a_demonstration_that_starts_part_open():
    # Pushed 10 deg shut from where it starts, then opened 60 deg.
    n = 301
    angle = np.radians(np.r_[np.linspace(0, -10, 100), np.linspace(-10, 50, n - 100)])
    result = _door_result()
    result["demonstration"]["t"] = np.linspace(0, 3, n).tolist()
    result["demonstration"]["coordinate"] = angle.tolist()
    task = task_from_result(result, 100.0)
    environment = environment_for(task, result)
    frame = _by_name(environment, "door frame")
    most_closed = int(np.argmin(task.coordinate))
    depth = SETTINGS.handle_standoff_m + SETTINGS.leaf_thickness_m + SETTINGS.gap_m
    assert _distance_to_point(frame, 0, task.tool_position[most_closed]) == pytest.approx(depth, abs=1e-6)
    # The leaf never enters its frame.
    leaf = _by_name(environment, "door leaf")
    for k in range(0, n, 10):
        leaf_T, frame_T = leaf.at(k), frame.at(0)
        gap = coal.distance(leaf.shape(), coal.Transform3s(leaf_T[:3, :3], leaf_T[:3, 3]),
                            frame.shape(), coal.Transform3s(frame_T[:3, :3], frame_T[:3, 3]),
                            coal.DistanceRequest(), coal.DistanceResult())
        assert gap > 0


def _crank_result(axis, turn_deg):
    n = 201
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    zero = np.cross(axis, [0.0, 0.0, 1.0]) if abs(axis[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    zero /= np.linalg.norm(zero)
    return {"base": "axial", "interaction": "slip",
            "demonstration": {"t": np.linspace(0, 4, n).tolist(),
                              "coordinate": np.linspace(0, math.radians(turn_deg), n).tolist()},
            "parameters": {"axis": axis.tolist(), "center": [0.6, 0.0, 0.5], "radius": 0.12,
                           "zero_direction": zero.tolist(), "slip_axis": axis.tolist()}}


@pytest.mark.parametrize("axis", [(0, 1, 0), (1, 1, 0.2)])
def test_a_horizontal_cranks_machine_does_not_depend_on_the_axis_sign(axis):
    # The same crank recognized with its axis either way round (contract §3: the sign carries no
    # meaning; the turn's sign flips with it) has its machine in one place: on the side from
    # which the turn is clockwise, i.e. where the right-handed turn's axis points.
    placements = []
    for sign in (1.0, -1.0):
        result = _crank_result(sign * np.asarray(axis, float), sign * 360.0)
        environment = environment_for(task_from_result(result, 100.0), result)
        placements.append(_by_name(environment, "crank machine").at(0))
        into = placements[-1][:3, 3] - np.array([0.6, 0.0, 0.5])
        turned_about = sign * np.asarray(axis, float) * np.sign(result["demonstration"]["coordinate"][-1])
        assert into @ turned_about > 0.1
    assert np.allclose(placements[0][:3, 3], placements[1][:3, 3], atol=1e-9)
    # Turned the other way round, the machine is on the other side.
    result = _crank_result(axis, -360.0)
    other = _by_name(environment_for(task_from_result(result, 100.0), result), "crank machine").at(0)
    assert np.allclose(other[:3, 3] - [0.6, 0.0, 0.5], -(placements[0][:3, 3] - [0.6, 0.0, 0.5]), atol=1e-9)


def test_a_slope_lies_below_its_patch_for_either_sign_of_the_normal():
    # Tilted 30 deg from vertical, wiped with the tongs beside a knob (no tong evidence): the
    # surface lies below the patch whichever way round the normal was recognized.
    n = 201
    s = np.linspace(0, 1, n)
    coordinate = np.column_stack([0.2 * s, 0.05 * np.sin(2 * math.pi * s)])
    centres = []
    for sign in (1.0, -1.0):
        normal = sign * np.array([math.cos(math.radians(30)), 0.0, math.sin(math.radians(30))])
        axes = [[0.0, 1.0, 0.0], np.cross(normal, [0.0, 1.0, 0.0]).tolist()]
        result = {"base": "planar", "interaction": "slip",
                  "parameters": {"normal": normal.tolist(), "origin": [0.5, 0.2, 0.7], "plane_axes": axes,
                                 "slip_axis": normal.tolist()},
                  "demonstration": {"t": np.linspace(0, 2, n).tolist(), "coordinate": coordinate.tolist()}}
        task = task_from_result(result, 100.0)
        surface = _by_name(environment_for(task, result), "surface")
        centres.append(surface.at(0)[:3, 3])
        assert (centres[-1] - task.tool_position.mean(axis=0)) @ [0.0, 0.0, 1.0] < 0
    assert np.allclose(centres[0], centres[1], atol=1e-9)
