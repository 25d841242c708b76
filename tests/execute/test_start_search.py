"""The start search: grasps along the handle axis, the chosen start holds the handle by independent FK,
clear of the arm itself, and candidates come best first."""

import math

import numpy as np
import pinocchio as pin
import pytest
from candidates import BASE, DOOR
from conftest import make_door_result

from execute.planner_cache import PlannerCache
from execute.settings import PlanSettings
from execute.start_search import GRASP_TILTS, choose_starts, grasp_family, grasp_orientations, joint_margin, task_progress
from execute.strategies import RIGID, SLIP
from execute.task import base_task, task_from_result


@pytest.fixture(scope="module")
def door(panda):
    task = task_from_result(make_door_result(**DOOR), 100.0)
    return task, base_task(task, BASE), PlannerCache(panda)


def test_grasps_put_the_slip_axis_along_the_handle_best_approach_first():
    axis = np.array([0.0, 0.6, 0.8])
    hint = np.array([1.0, 0.0, 0.0])
    grasps = grasp_orientations([axis], hint)
    assert len(grasps) == 16
    for R in grasps:
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.linalg.det(R) == pytest.approx(1.0)
        assert abs(R[:, 0] @ axis) == pytest.approx(1.0)          # tool x along +-axis
    approach = np.array([R[:, 2] @ hint for R in grasps])
    assert np.all(np.diff(approach) <= 1e-9)                       # best approach first (ties rounded)
    assert approach[0] == pytest.approx(1.0)                      # this axis allows approach along the hint


def test_joint_margin_is_the_distance_to_the_nearest_limit(panda):
    q = panda.lower_limits + 0.1
    q[3] = panda.upper_limits[3] - 0.02
    assert joint_margin(panda, q[None])[0] == pytest.approx(0.02)


def test_progress_never_goes_back_and_counts_the_handle_turn_only_when_the_hand_turns(door):
    task, btask, _ = door
    settings = PlanSettings()
    rigid, slip = task_progress(btask, RIGID, settings), task_progress(btask, SLIP, settings)
    assert np.all(np.diff(rigid) >= 0) and np.all(np.diff(slip) >= 0)
    assert rigid[-1] > slip[-1]     # rigid: the handle's 90 deg turn is progress too


def test_the_best_start_holds_the_handle_clear_of_itself(door, panda):
    task, btask, cache = door
    settings = PlanSettings(world_T_base=BASE)
    starts, next_grasp = choose_starts(cache, task, btask, SLIP, settings)
    assert 1 <= len(starts) and next_grasp > 0
    best = starts[0]
    data = panda.model.createData()
    pin.framesForwardKinematics(panda.model, data, best.q)
    tool = data.oMf[panda.tool_frame_id]
    assert np.linalg.norm(tool.translation - btask.positions[0]) < 2e-3
    assert np.degrees(np.linalg.norm(pin.log3(best.base_R_tool @ tool.rotation.T))) < 1.0
    assert not cache.self_collision.in_collision(best.q)
    assert np.all(best.q >= panda.lower_limits) and np.all(best.q <= panda.upper_limits)
    scored = [start for start in starts if start.quality > -math.inf]
    assert [s.key for s in scored] == sorted((s.key for s in scored), reverse=True)


def test_the_grasp_family_holds_the_handle_on_its_axis_at_every_turn_and_tilt():
    axis, hint = np.array([0.0, 0.0, 1.0]), np.array([0.8, 0.6, 0.0])
    family = grasp_family([axis], hint, np.array([1.0, 0.0, 0.0]))
    untilted = grasp_orientations([axis], hint)
    assert len(family) == len(untilted) * (1 + len(GRASP_TILTS))
    assert all(np.allclose(R, U) for (R, _), U in zip(family[:4], untilted[:4]))  # today's first four
    tilts = []
    for R, tool_axis in family:
        assert np.allclose(R.T @ R, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
        assert abs(float((R @ tool_axis) @ axis)) == pytest.approx(1.0)    # the handle on its axis
        assert tool_axis[1] == pytest.approx(0.0)                          # across the pads' normal
        # The closing axis (tool y) stays across the handle; the approach tilts towards it.
        assert float(R[:, 1] @ axis) == pytest.approx(0.0, abs=1e-12)
        tilts.append(round(math.degrees(math.atan2(tool_axis[2], tool_axis[0]))))
    assert sorted(set(tilts)) == [-60, -30, 0, 30, 60]
