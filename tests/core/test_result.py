"""The typed result: its JSON comes back byte for byte, a bad dictionary is
refused naming the key, a contract-only one loads and plans, and plan and
view give the same output for a Result as for its dictionary."""

import copy
import json
from pathlib import Path

import numpy as np
import pytest
from documents import changed

from recognize.readers.recording import read_recording
from recognize.recognizer import recognize
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate
from slipkit.core.constraints import Hinge, Plane, Rail
from slipkit.core.errors import SlipkitError, ValidationError
from slipkit.core.result import Result, as_result

REAL = Path(__file__).resolve().parents[1] / "data" / "real"
REAL_STEMS = sorted(path.stem for path in REAL.glob("*.csv"))[::4]


def _round_trip_is_byte_identical(result: Result) -> None:
    written = json.dumps(result.to_dict(), allow_nan=False)
    read = Result.from_dict(json.loads(written), "r.json")
    assert json.dumps(read.to_dict(), allow_nan=False) == written
    assert read.to_dict() == result.to_dict()


@pytest.mark.parametrize("key", ["axial/slip", "prismatic/rigid", "planar/free"])
def test_a_simulated_result_round_trips_byte_for_byte(key):
    base, interaction = key.split("/")
    demo = simulate(random_scenario(base, interaction, np.random.default_rng(3)), seed=3)
    result = recognize(demo.to_recording()).result
    assert isinstance(result.constraint, {"axial": Hinge, "prismatic": Rail, "planar": Plane}[result.base])
    _round_trip_is_byte_identical(result)


@pytest.mark.parametrize("stem", REAL_STEMS)
def test_a_real_result_round_trips_byte_for_byte(stem):
    _round_trip_is_byte_identical(recognize(read_recording(str(REAL / f"{stem}.csv"))).result)


def _containers(value) -> list:
    """Every dict and list of a JSON-like tree, the tree's root included."""
    if isinstance(value, dict):
        return [value] + [inner for item in value.values() for inner in _containers(item)]
    if isinstance(value, list):
        return [value] + [inner for item in value for inner in _containers(item)]
    return []


def test_json_object_is_to_dict_without_the_copy():
    demo = simulate(random_scenario("axial", "slip", np.random.default_rng(5)), seed=5)
    recording = demo.to_recording()
    result = recognize(recording).result
    copied, shared = result.to_dict(), result.json_object()
    assert list(shared) == list(copied) and shared == copied
    assert json.dumps(shared, allow_nan=False) == json.dumps(copied, allow_nan=False)
    # to_dict's nested values are the caller's own; json_object's are the result's.
    assert shared["evidence"] is result.extras["evidence"] and copied["evidence"] is not result.extras["evidence"]
    copied["evidence"]["noise"]["position_m"] = -1.0
    copied["parameters"]["radius"] = -1.0
    assert result.to_dict() == shared
    # Each recognition makes trees of its own: two answers share no container that
    # one caller could change under the other.
    again = recognize(recording).result.json_object()
    assert again == shared
    assert not {id(c) for c in _containers(again)} & {id(c) for c in _containers(shared)}


def test_json_object_of_a_read_result_matches_to_dict(door_result):
    result = Result.from_dict(door_result(), "door.json")
    assert json.dumps(result.json_object()) == json.dumps(result.to_dict())
    contract_only = Result.from_dict(copy.deepcopy(CONTRACT_ONLY))
    assert contract_only.json_object() == contract_only.to_dict() == CONTRACT_ONLY


def test_fields_are_typed_and_match_the_json(door_result):
    data = door_result(degrees=60.0, duration=3.0)
    result = Result.from_dict(data)
    assert result.base == "axial" and isinstance(result.constraint, Hinge)
    np.testing.assert_array_equal(result.constraint.center, data["parameters"]["center"])
    assert result.constraint.radius == data["parameters"]["radius"]
    np.testing.assert_array_equal(result.demonstration.coordinate, data["demonstration"]["coordinate"])
    # The demonstration's first coordinate is where the tool starts: on the circle.
    start = result.constraint.point_at(result.demonstration.coordinate[0])
    assert np.linalg.norm(start - result.constraint.center) == pytest.approx(result.constraint.radius)
    assert as_result(result) is result



@pytest.mark.parametrize("key, value, named", [
    ("base", KeyError, "base"),
    ("base", "hinged", "base"),
    ("interaction", "sliding", "interaction"),
    ("parameters.axis", [0, 1], "parameters.axis"),
    ("parameters.radius", -0.2, "parameters.radius"),
    ("parameters.zero_direction", [0, 0, 1], "parameters.zero_direction"),   # not perpendicular to the axis
    ("demonstration.t", [0.0, 0.0], "demonstration.t"),
    ("demonstration.start_quaternion", [0, 0, 1], "demonstration.start_quaternion"),
    ("probabilities", [0.2, 0.8], "probabilities"),
    ("up", [0, 1], "up"),
    ("up", [0.0, 0.0, 0.0], "up"),
    ("up", [0, "1", 0], "up"),
    ("up", [0, True, 0], "up"),
    ("up", [0, float("nan"), 1], "up"),
    ("up", "z", "up"),
])
def test_from_dict_refuses_bad_input_naming_the_key(door_result, key, value, named):
    data = door_result(degrees=60.0, duration=3.0)
    data["demonstration"]["start_quaternion"] = [0.0, 0.0, 0.0, 1.0]
    if key == "demonstration.t":
        value = [0.0] * len(data["demonstration"]["t"])
    with pytest.raises(ValidationError) as caught:
        Result.from_dict(changed(data, key, value), "door.json")
    assert isinstance(caught.value, SlipkitError)
    assert caught.value.key == named and caught.value.file == "door.json"
    assert str(caught.value).startswith(f"door.json: key '{named}'")


CONTRACT_ONLY = {"base": "prismatic", "interaction": "rigid",
                 "parameters": {"direction": [-1.0, 0.0, 0.0], "origin": [0.6, 0.1, 0.4]},
                 "probabilities": {"rigid": 0.9, "slip": 0.05, "free": 0.05}}


def test_a_contract_only_result_loads_and_plans(panda, independent_tool_poses):
    from execute.planner import plan
    from execute.settings import PlanSettings

    result = Result.from_dict(copy.deepcopy(CONTRACT_ONLY))
    assert result.to_dict() == CONTRACT_ONLY and result.demonstration is None and result.engaged is None
    settings = PlanSettings(coordinate_range=(0.0, 0.2), duration=3.0)
    trajectory = plan(result, panda, "rigid", settings).to_dict()
    assert trajectory["feasible"], trajectory.get("infeasible")
    # By forward kinematics, the tool slid from the origin 0.2 m along the rail, and stayed on it.
    positions = independent_tool_poses(trajectory)[0]
    origin, direction = np.array([0.6, 0.1, 0.4]), np.array([-1.0, 0.0, 0.0])
    np.testing.assert_allclose(positions[0], origin, atol=2e-3)
    np.testing.assert_allclose(positions[-1], origin + 0.2 * direction, atol=2e-3)
    offset = positions - origin
    assert np.linalg.norm(offset - np.outer(offset @ direction, direction), axis=1).max() < 2e-3


def test_up_is_a_typed_field_that_round_trips(door_result):
    data = {**door_result(degrees=60.0, duration=3.0), "up": [0, -2, 0]}
    result = Result.from_dict(data, "door.json")
    assert "up" not in result.extras and result.up.tolist() == [0.0, -2.0, 0.0]
    assert result.world_up.tolist() == [0.0, -1.0, 0.0]   # any length: its direction is up
    assert result.to_dict()["up"] == [0.0, -2.0, 0.0]
    _round_trip_is_byte_identical(result)
    # Absent or null: not known, +z for the planner, and no key written.
    for unknown in (door_result(degrees=60.0, duration=3.0), {**data, "up": None}):
        result = Result.from_dict(unknown)
        assert result.up is None and "up" not in result.to_dict() and result.world_up.tolist() == [0.0, 0.0, 1.0]
    with pytest.raises(ValidationError, match="zero vector"):
        Result(result.base, result.interaction, result.constraint, up=np.zeros(3))


def test_a_contract_only_result_stands_the_base_on_a_z_up_floor(panda):
    from execute.planner import plan
    from execute.settings import PlanSettings

    settings = PlanSettings(coordinate_range=(0.0, 0.2), duration=3.0)
    trajectory = plan(copy.deepcopy(CONTRACT_ONLY), panda, "rigid", settings)
    np.testing.assert_allclose(trajectory.world_T_base.rotation[:, 2], [0.0, 0.0, 1.0], atol=1e-12)
    turned = plan({**CONTRACT_ONLY, "up": [1.0, 0.0, 0.0]}, panda, "rigid", settings)
    np.testing.assert_allclose(turned.world_T_base.rotation[:, 2], [1.0, 0.0, 0.0], atol=1e-12)


def _without_timing(trajectory: dict) -> dict:
    trajectory = copy.deepcopy(trajectory)
    for key in ("planning_time_s", "timing_s"):  # wall-clock times, which differ run to run
        trajectory["metrics"].pop(key, None)
    trajectory["metrics"].get("collision_avoidance", {}).pop("steering_s", None)  # a steered plan's, too
    return trajectory


def test_plan_gives_the_same_trajectory_for_a_result_and_its_dictionary(door_result, panda):
    from execute.planner import plan

    data = door_result(degrees=60.0, duration=3.0)
    from_dict = plan(copy.deepcopy(data), panda, "slip").to_dict()
    from_result = plan(Result.from_dict(data), panda, "slip").to_dict()
    assert json.dumps(_without_timing(from_result)) == json.dumps(_without_timing(from_dict))


def test_the_view_draws_the_same_scene_for_a_result_and_its_dictionary(door_result, panda):
    from execute.planner import plan
    from slipkit.viewer import compose
    from slipkit.viewer.recorder import recording_visualizer
    from slipkit.viewer.sources import Sources

    data = door_result(degrees=60.0, duration=3.0)
    trajectory = plan(data, panda, "slip")
    layouts = [compose.build_scene(recording_visualizer(), form, [trajectory.to_dict()], Sources("door.json", ["slip"]))
               for form in (data, Result.from_dict(data))]
    np.testing.assert_array_equal(layouts[0].points, layouts[1].points)
    np.testing.assert_array_equal(np.array(layouts[0].offsets), np.array(layouts[1].offsets))
    assert layouts[0].duration_s == layouts[1].duration_s > 0
