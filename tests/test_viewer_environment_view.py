"""The environment drawn in the viewer (slipkit.viewer.environment_view)."""

import numpy as np
import view_cases

from execute.environment import EnvironmentSettings, environment_for
from execute.task import task_from_result
from slipkit.viewer import environment_view


class RecordingNode:
    """Stands in for a meshcat node: records objects and transforms by path."""

    def __init__(self, log, path=()):
        self.log, self.path = log, path

    def __getitem__(self, name):
        return RecordingNode(self.log, self.path + (name,))

    def set_object(self, geometry, material):
        self.log.setdefault(self.path, {})["object"] = geometry

    def set_transform(self, matrix):
        self.log.setdefault(self.path, {})["transform"] = np.asarray(matrix)


def _planned(trajectory, settings):
    return {**trajectory, "metrics": {**trajectory.get("metrics", {}),
                                      "environment": {"settings": settings}}}


def test_obstacles_are_boxes_of_their_size_fixed_or_moving_with_the_handle():
    result = view_cases.toaster_result()
    trajectory = _planned(view_cases.cached_trajectory("toaster", "slip"), {"leaf_half_height_m": 0.2})
    environment = environment_view.environment_of(result, trajectory)
    # The sizes the trajectory was planned with, the rest the defaults.
    assert environment.settings.leaf_half_height_m == 0.2
    assert environment.settings.clearance_m == EnvironmentSettings().clearance_m
    expected = environment_for(task_from_result(result, 100.0), result, environment.settings)
    log = {}
    environment_view.draw_environment(RecordingNode(log, ("fixed",)), RecordingNode(log, ("moving",)),
                                      environment)
    for index, obstacle in enumerate(expected.obstacles):
        drawn = log[("moving" if obstacle.moving else "fixed", f"obstacle_{index}")]
        assert np.allclose(drawn["transform"], obstacle.at(0))
        assert np.allclose(drawn["object"].lengths, obstacle.size)


def test_nothing_is_drawn_for_a_plan_without_an_environment():
    result = view_cases.toaster_result()
    trajectory = view_cases.cached_trajectory("toaster", "slip")
    assert environment_view.environment_of(result, trajectory) is None
    assert environment_view.environment_of(result, _planned(trajectory, None) | {"metrics": {}}) is None
