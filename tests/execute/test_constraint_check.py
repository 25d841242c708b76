"""The last check before a plan is called feasible: the written trajectory, by
forward kinematics, against the constraint its result describes."""

import copy
import math
import re

import numpy as np
import pytest
from conftest import PULL_BAR_STANDOFF_M, SLIP_DOOR

from execute.constraint_check import checked_against_result, constraint_distance, constraint_failures, world_tool_poses
from execute.environment import EnvironmentSettings
from execute.planner import plan
from execute.settings import PlanSettings


@pytest.fixture(scope="module")
def door_slip_plan(door_result, panda):
    # conftest.SLIP_DOOR on a pull bar: a door slip between flat pads can open (execute.pull_cone)
    result = door_result(**SLIP_DOOR, duration=3.0)
    return result, plan(result, panda, "slip",
                        PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=PULL_BAR_STANDOFF_M)))


def test_a_feasible_plan_keeps_to_its_result(door_slip_plan, panda, independent_tool_poses):
    result, trajectory = door_slip_plan
    assert trajectory.feasible, trajectory.infeasible_reason
    positions, rotations = world_tool_poses(trajectory, panda.model)
    P, R, _, _ = independent_tool_poses(trajectory.to_dict())  # the full URDF model, from the JSON
    np.testing.assert_allclose(positions, P, atol=1e-9)
    np.testing.assert_allclose(rotations, R, atol=1e-9)
    assert constraint_failures(trajectory, result, panda.model, 2e-3, 1.0) == []


def test_a_plan_off_its_result_by_50_mm_is_infeasible(door_slip_plan, panda):
    result, trajectory = door_slip_plan
    moved = copy.deepcopy(result)
    moved["parameters"]["center"] = list(np.asarray(result["parameters"]["center"]) + [0.0, 0.0, 0.05])
    failures = constraint_failures(trajectory, moved, panda.model, 2e-3, 1.0)
    assert len(failures) == 1 and failures[0].sample == 0
    # 50 mm off, give or take the plan's own error (within its 2 mm tolerance).
    off = float(re.search(r"leaves the recognized axial constraint by (\d+\.\d) mm", failures[0].why).group(1))
    assert abs(off - 50.0) <= 2.0
    judged = checked_against_result(copy.copy(trajectory), moved, panda, PlanSettings())
    assert not judged.feasible and f"{off:.1f} mm" in judged.infeasible_reason
    assert judged.to_dict()["feasible"] is False


def test_a_slip_axis_turned_by_5_degrees_is_infeasible(door_slip_plan, panda):
    result, trajectory = door_slip_plan
    tilted = copy.deepcopy(result)
    axis = np.asarray(result["parameters"]["slip_axis"])
    turned = math.cos(math.radians(5)) * axis + math.sin(math.radians(5)) * np.cross(axis, [1.0, 0, 0])
    tilted["parameters"]["slip_axis"] = list(turned / np.linalg.norm(turned))
    failures = constraint_failures(trajectory, tilted, panda.model, 2e-3, 1.0)
    (why,) = [f.why.split(" (")[0] for f in failures]
    match = re.fullmatch(r"the tool's slip axis turns (\d+\.\d+) deg from the recognized slip axis", why)
    # 5 deg, give or take the plan's own misalignment (within its 1 deg tolerance).
    assert match and abs(float(match.group(1)) - 5.0) <= (
        trajectory.metrics["orientation_rule_error_max_deg"] + 0.005)


def test_constraint_distance_of_points_off_each_constraint():
    """Points placed by hand at known distances from a circle, a line and a plane."""
    axial = {"base": "axial", "parameters": {"axis": [0, 0, 1], "center": [1, 2, 3], "radius": 0.5}}
    points = [[1.5, 2, 3], [1, 2.5, 3.03], [1.54, 2, 2.97], [1, 2, 3]]
    np.testing.assert_allclose(constraint_distance(axial, points), [0, 0.03, 0.05, 0.5], atol=1e-12)
    line = {"base": "prismatic", "parameters": {"direction": [0, 1, 0], "origin": [1, 0, 0]}}
    np.testing.assert_allclose(constraint_distance(line, [[1, 7, 0], [1.03, -2, 0.04]]), [0, 0.05], atol=1e-12)
    plane = {"base": "planar", "parameters": {"normal": [0, 0, 1], "origin": [0.5, 0, 0.4]}}
    np.testing.assert_allclose(constraint_distance(plane, [[3, -1, 0.45], [0, 0, 0.4]]), [0.05, 0], atol=1e-12)
