"""The environment drawn in the viewer (slipkit.viewer.environment_view)."""

import numpy as np
import view_cases

from execute.environment import environment_for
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


def test_obstacles_are_boxes_of_their_size_fixed_or_moving_with_the_handle():
    result = view_cases.toaster_result()
    environment = environment_for(task_from_result(result, 100.0), result)
    trajectory = {**view_cases.cached_trajectory("toaster", "slip"),
                  "metrics": {"environment": environment.describe()}}
    log = {}
    environment_view.draw_environment(RecordingNode(log, ("fixed",)), RecordingNode(log, ("moving",)),
                                      environment_view.obstacles_of(trajectory))
    assert len(log) == len(environment.obstacles) == 2
    for index, obstacle in enumerate(environment.obstacles):
        drawn = log[("moving" if obstacle.moving else "fixed", f"obstacle_{index}")]
        assert np.allclose(drawn["transform"], obstacle.at(0))
        assert np.allclose(drawn["object"].lengths, obstacle.size)


def test_nothing_is_drawn_for_a_plan_without_an_environment():
    trajectory = view_cases.cached_trajectory("toaster", "slip")
    assert environment_view.obstacles_of(trajectory) == []
    assert environment_view.obstacles_of({**trajectory, "metrics": {"environment": None}}) == []
