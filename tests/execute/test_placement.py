"""The placement search: every candidate upright, facing the task, the path within its reach band
(independent geometry); the best placement's start search succeeds; in a world whose up is not z."""

import math

import numpy as np
import pinocchio as pin
import pytest
from candidates import DOOR
from conftest import PULL_BAR_STANDOFF_M, SLIP_DOOR, make_door_result

from execute.environment import EnvironmentSettings
from execute.placement import candidate_placements, horizontal_axes, search_placement, upright_rotation
from execute.planner import plan
from execute.planner_cache import PlannerCache
from execute.settings import PlanSettings
from execute.start_search import choose_start
from execute.strategies import SLIP
from execute.task import base_task, task_from_result
from robots.arms import load_arm


@pytest.fixture(scope="module")
def task():
    return task_from_result(make_door_result(**DOOR), 100.0)


def test_candidates_stand_upright_face_the_task_and_keep_it_in_reach(task, panda):
    candidates = candidate_placements(task, panda)
    assert candidates
    scores = [score for score, _ in candidates]
    assert scores == sorted(scores, reverse=True)
    centroid = task.tool_position[::12].mean(axis=0)
    for _, world_T_base in candidates:
        R = world_T_base.rotation
        assert np.allclose(R[:, 2], [0, 0, 1], atol=1e-12)          # upright
        to_task = (centroid - world_T_base.act(panda.shoulder_position))[:2]
        assert R[:2, 0] @ to_task / np.linalg.norm(to_task) == pytest.approx(1.0, abs=1e-6)  # facing it
        shoulder = world_T_base.act(panda.shoulder_position)
        distance = np.linalg.norm(task.tool_position[::12] - shoulder, axis=1) / panda.reach_m
        assert 0.2 - 0.05 <= distance.min() and distance.max() <= 0.85 + 0.05


def test_the_best_placement_has_a_start_for_the_strategy(task, panda):
    cache, settings = PlannerCache(panda), PlanSettings()
    world_T_base, report = search_placement(task, cache, ["slip"], settings)
    start = choose_start(cache, task, base_task(task, world_T_base), SLIP, settings)
    assert start is not None and start.coarse_ok
    assert report["evaluated"] >= 1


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
    result = door_result(**SLIP_DOOR, duration=3.0)       # slip can open it (conftest.SLIP_DOOR)
    arm = load_arm("panda")
    settings = PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=PULL_BAR_STANDOFF_M))
    level = plan(result, arm, "slip", settings)
    turned = plan(_rotated(result, R, up), arm, "slip", settings)
    assert level.feasible and turned.feasible, turned.infeasible_reason
    assert np.allclose(turned.world_T_base.rotation[:, 2], up, atol=1e-9)   # standing upright
    assert np.allclose(turned.world_T_base.rotation, R @ level.world_T_base.rotation, atol=1e-9)
    assert np.allclose(turned.world_T_base.translation, R @ level.world_T_base.translation, atol=1e-9)
    assert np.allclose(turned.q, level.q, atol=1e-6)
    # Without up, the base would stand on a floor that is not there: z' is the camera's forward.
    unaware = plan({**_rotated(result, R, up), "up": None}, arm, "slip")
    assert not np.allclose(unaware.world_T_base.rotation[:, 2], up, atol=0.1)


def test_a_slip_plan_no_grasp_starts_from_anywhere_is_not_searched_for(panda):
    """A 90 deg door at the default 5 cm standoff: the bounded slip hand meets the leaf from every
    grasp the cone allows, whatever the placement (execute.hand_contact), so the search evaluates
    nothing for slip alone, and for rigid and slip together it ranks as it does for rigid alone."""
    from execute.environment import environment_for
    from execute.placement import placements
    from execute.start_search import hand_blocked
    from execute.strategies import strategy_for

    result = make_door_result(radius=0.4, degrees=90.0, center=(0.55, 0.0, 0.45))
    settings = PlanSettings()
    task = task_from_result(result, settings.rate_hz)
    environment = environment_for(task, result, settings.environment_settings)
    cache = PlannerCache(panda)
    assert hand_blocked(task, panda, strategy_for("slip", task, settings), settings, environment)
    assert not hand_blocked(task, panda, strategy_for("rigid", task, settings), settings, environment)
    first, report = next(placements(task, cache, ["slip"], settings, environment))
    assert report["evaluated"] == 0
    both = next(placements(task, cache, ["rigid", "slip"], settings, environment))
    rigid = next(placements(task, cache, ["rigid"], settings, environment))
    np.testing.assert_allclose(both[0].homogeneous, rigid[0].homogeneous)
    assert both[1] == rigid[1]
    pull_bar = PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=PULL_BAR_STANDOFF_M))
    bar = environment_for(task, result, pull_bar.environment_settings)
    assert not hand_blocked(task, panda, strategy_for("slip", task, pull_bar), pull_bar, bar)
