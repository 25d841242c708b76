"""Task from a result: the path on the constraint, the handle's turn, and bad input."""

import math

import numpy as np
import pytest

from execute.task import minimum_jerk_motion, task_from_result
from slipkit.core.errors import ValidationError


def axial(**over):
    result = {"base": "axial", "interaction": "rigid",
              "parameters": {"axis": [0, 0, 1.0], "center": [1, 2, 3], "radius": 0.4,
                             "zero_direction": [1, 0, 0]},
              "demonstration": {"t": [0.0, 1.0, 2.0], "coordinate": [0.0, 0.5, 1.0]}}
    result.update(over)
    return result


def test_axial_path_lies_on_the_arc_and_handle_turns_with_the_door():
    task = task_from_result(axial(), rate_hz=50, smooth_s=0)
    radial = task.tool_position - np.array([1, 2, 3])
    assert np.allclose(np.linalg.norm(radial, axis=1), 0.4)
    assert np.allclose(radial[:, 2], 0)
    angle = np.arctan2(radial[:, 1], radial[:, 0])
    assert np.allclose(angle, task.coordinate)
    # The handle's rotation maps the first radial direction to the current one.
    assert np.allclose(np.einsum("nij,j->ni", task.world_R_handle, radial[0]), radial)
    assert len(task.t) == 101 and task.t[-1] == pytest.approx(2.0)
    assert np.allclose(task.handle_axis, [0, 0, 1])  # no slip axis: the hinge


def test_prismatic_and_planar_paths():
    pris = task_from_result({"base": "prismatic", "interaction": "free",
                             "parameters": {"direction": [0, 1.0, 0], "origin": [0, 0, 1]},
                             "demonstration": {"t": [0, 1], "coordinate": [0, 0.2]}}, smooth_s=0)
    assert np.allclose(pris.tool_position[-1], [0, 0.2, 1])
    assert np.allclose(pris.world_R_handle, np.eye(3)) and pris.handle_axis is None
    plan = task_from_result({"base": "planar", "interaction": "slip",
                             "parameters": {"normal": [0, 0, 1], "origin": [0, 0, 0.8],
                                            "plane_axes": [[1, 0, 0], [0, 1, 0]],
                                            "slip_axis": [0, 0, 1]},
                             "demonstration": {"t": [0, 1], "coordinate": [[0, 0], [0.1, -0.2]]}},
                            smooth_s=0)
    assert np.allclose(plan.tool_position[-1], [0.1, -0.2, 0.8])


def test_range_and_duration_give_a_minimum_jerk_profile():
    task = task_from_result(axial(), coordinate_range=(0.0, math.pi), duration=2.0)
    assert task.coordinate[0] == 0 and task.coordinate[-1] == pytest.approx(math.pi)
    velocity = np.gradient(task.coordinate, task.t)
    assert abs(velocity[0]) < 1e-2 and abs(velocity[-1]) < 1e-2
    assert velocity.max() == pytest.approx(1.875 * math.pi / 2.0, rel=1e-3)  # 15/8 mean speed
    t, s = minimum_jerk_motion(0.0, 1.0, 1.0, 100)
    assert s[50, 0] == pytest.approx(0.5)


@pytest.mark.parametrize("change, message", [
    ({"base": "helical"}, "key 'base'"),
    ({"parameters": {"axis": [0, 0, 1], "center": [0, 0, 0], "radius": 0.3}},
     "key 'parameters.zero_direction' is missing"),
    ({"parameters": {"axis": [0, 0], "center": [0, 0, 0], "radius": 0.3,
                     "zero_direction": [1, 0, 0]}}, "key 'parameters.axis'"),
    ({"demonstration": {"t": [0, 1, 1], "coordinate": [0, 1, 2]}}, "strictly increasing"),
    ({"interaction": "slip"}, "key 'parameters.slip_axis' is missing"),
])
def test_bad_results_name_the_key(change, message):
    with pytest.raises(ValidationError, match=message):
        task_from_result(axial(**change), source="door.json")


def test_missing_demonstration_without_range_is_an_error():
    result = axial()
    del result["demonstration"]
    with pytest.raises(ValidationError, match="door.json: key 'demonstration' is missing"):
        task_from_result(result, source="door.json")


def test_the_task_replays_only_the_engaged_part_of_a_demonstration():
    """A drawer pulled after a 6 cm approach along the tongs' axis and released
    5 cm back: the recognizer hands the planner only the engaged part, so the task
    lasts as long as it and travels the drawer's travel, not the approach's."""
    import dataclasses

    from recognize import recognize, recording_from_columns
    from recognize.readers.tongs import DEFAULT_TONGS
    from recognize.simulation.scenario import random_scenario
    from recognize.simulation.simulate import simulate

    scenario = dataclasses.replace(random_scenario("prismatic", "rigid", np.random.default_rng(2)),
                                   approach_m=0.06, approach_s=1.0, release_m=0.05, release_s=1.0, travel_m=0.2)
    demo = simulate(scenario, seed=2)
    result = recognize(recording_from_columns(demo.columns, DEFAULT_TONGS)).result.to_dict()
    truth = demo.truth["engaged"]
    task = task_from_result(result)
    assert task.t[-1] == pytest.approx(truth["t_end"] - truth["t_start"], abs=0.06)
    assert np.ptp(task.coordinate) == pytest.approx(0.2, abs=0.01)
    assert demo.columns["t"][-1] - task.t[-1] > 1.9  # approach and release are not replayed
