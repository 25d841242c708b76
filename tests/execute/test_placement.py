"""The placement search: every candidate upright, facing the task, the path within its reach band
(independent geometry); the best placement's start search succeeds."""

import numpy as np
import pytest
from candidates import DOOR
from conftest import make_door_result

from execute.placement import candidate_placements, search_placement
from execute.planner_cache import PlannerCache
from execute.settings import PlanSettings
from execute.start_search import choose_start
from execute.strategies import SLIP
from execute.task import base_task, task_from_result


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
