"""The one check of result and trajectory dictionaries: one-line messages naming file and key."""

import copy
import json
import os

import pytest
from documents import changed

from slipkit.core.errors import SlipkitError, ValidationError
from slipkit.core.validation import check_result, check_trajectory, read_json

RESULT = {"base": "axial", "interaction": "slip",
          "parameters": {"axis": [0, 0, 1], "center": [0.5, 0, 0.4], "radius": 0.3,
                         "zero_direction": [1, 0, 0], "slip_axis": [0, 0, 1]},
          "demonstration": {"t": [0.0, 0.5, 1.0], "coordinate": [0.0, 0.2, 0.4]}}
TRAJECTORY = {"robot": "panda", "urdf": "panda_description/urdf/panda.urdf", "strategy": "slip",
              "joint_names": ["a", "b"], "t": [0.0, 0.1], "q": [[0, 0], [0.1, 0.1]],
              "base_placement": {"position": [0, 0, 0], "quaternion": [0, 0, 0, 1]},
              "tool": {"frame": "hand", "position": [0, 0, 0.1], "quaternion": [0, 0, 0, 1]},
              "feasible": True}



def test_good_documents_pass_unchanged():
    assert check_result(copy.deepcopy(RESULT), "r.json") == RESULT
    assert check_trajectory(copy.deepcopy(TRAJECTORY), "t.json") == TRAJECTORY


@pytest.mark.parametrize("key, value, message", [
    ("base", "helical", "key 'base': expected one of axial, prismatic, planar, got 'helical'"),
    ("interaction", "sticky", "key 'interaction': expected one of rigid, slip, free or null"),
    ("parameters", KeyError, "key 'parameters' is missing"),
    ("parameters.axis", [0, 0], "key 'parameters.axis': expected 3 finite numbers, got [0, 0]"),
    ("parameters.axis", [0, 0, 0], "key 'parameters.axis': is a zero vector"),
    ("parameters.center", [0, "x", 0], "key 'parameters.center': expected 3 finite numbers"),
    ("parameters.radius", None, "key 'parameters.radius': expected a finite number, got None"),
    ("parameters.radius", -0.2, "key 'parameters.radius': must be positive"),
    ("parameters.radius", True, "key 'parameters.radius': expected a finite number"),
    ("parameters.slip_axis", KeyError, "key 'parameters.slip_axis' is missing"),
    ("parameters.radius", "big", "key 'parameters.radius': expected a finite number, got 'big'"),
    ("parameters.radius", [0.5], "key 'parameters.radius': expected a finite number, got [0.5]"),
    ("parameters.radius", 2e9, "key 'parameters.radius': beyond 1000 m"),
    ("parameters.center", [5e8, 0, 4e8], "key 'parameters.center': coordinates beyond 1000 m"),
    ("parameters.axis", [0, 0, 2], "key 'parameters.axis': expected a unit vector, got length 2"),
    ("parameters.slip_axis", [0, 0.5, 0.5], "key 'parameters.slip_axis': expected a unit vector"),
    ("parameters.zero_direction", [0, 0, 1], "key 'parameters.zero_direction': is not perpendicular to "
     "'parameters.axis' (angle 0.000 deg)"),
    ("parameters.zero_direction", [0.7071068, 0, 0.7071068], "key 'parameters.zero_direction': is not "
     "perpendicular to 'parameters.axis' (angle 45.000 deg)"),
    ("demonstration.t", [0.0, 1.0, 1.0], "key 'demonstration.t': is not strictly increasing"),
    ("demonstration.coordinate", [0.0, 0.1], "key 'demonstration.coordinate': does not match"),
    ("demonstration.t", "abc", "key 'demonstration.t': expected numbers"),
    ("demonstration.t", ["0", "0.5", "1"], "key 'demonstration.t': expected numbers"),
    ("demonstration.t", [True, False, True], "key 'demonstration.t': expected numbers"),
    ("demonstration.coordinate", [[0.0], 0.1, 0.2], "key 'demonstration.coordinate': expected rows of numbers"),
    # Issue 19 (7): tracebacks in the planner, or strings and booleans planned as numbers.
    ("demonstration.start_quaternion", [0, 0, 0, 0], "key 'demonstration.start_quaternion': is a zero vector"),
    ("demonstration.start_quaternion", [float("nan"), 0, 0, 1], "key 'demonstration.start_quaternion': expected 4 "
     "finite numbers"),
    ("demonstration.start_quaternion", "up", "key 'demonstration.start_quaternion': expected 4 finite numbers"),
    ("demonstration.start_quaternion", [0, 0, 1], "key 'demonstration.start_quaternion': expected 4 finite numbers"),
    ("demonstration.start_quaternion", [0, 0, 0.5, 0.5], "key 'demonstration.start_quaternion': expected a unit"),
    ("parameters.axis", ["1", "0", "0"], "key 'parameters.axis': expected 3 finite numbers, got ['1', '0', '0']"),
    ("parameters.center", [True, False, True], "key 'parameters.center': expected 3 finite numbers, got [True"),
])
def test_bad_results_name_file_and_key(key, value, message):
    with pytest.raises(ValidationError) as caught:
        check_result(changed(RESULT, key, value), "r.json")
    text = str(caught.value)
    assert text.startswith("r.json: ") and message in text and "\n" not in text
    assert caught.value.file == "r.json" and caught.value.key.split(".")[0] == key.split(".")[0]


PLANE = {"base": "planar", "interaction": "rigid",
         "parameters": {"normal": [0, 0, 1], "origin": [0.5, 0, 0.4], "plane_axes": [[1, 0, 0], [0, 1, 0]]}}


@pytest.mark.parametrize("axes, message", [
    ([[1, 0, 0], [0, 0.6, 0.8]], "key 'parameters.plane_axes[1]': is not perpendicular to 'parameters.normal' "
     "(angle 36.870 deg)"),
    ([[1, 0, 0], [1, 0, 0]], "key 'parameters.plane_axes[0]': is not perpendicular to 'parameters.plane_axes[1]'"),
    ([[1, 0, 0], [0, 2, 0]], "key 'parameters.plane_axes[1]': expected a unit vector, got length 2"),
    ([[1, 0, 0]], "key 'parameters.plane_axes': expected two 3-vectors"),
])
def test_plane_axes_must_be_orthonormal_and_in_the_plane(axes, message):
    assert check_result(copy.deepcopy(PLANE), "p.json") == PLANE
    with pytest.raises(ValidationError, match="^p.json: ") as caught:
        check_result(changed(PLANE, "parameters.plane_axes", axes), "p.json")
    assert message in str(caught.value)


@pytest.mark.parametrize("key, value, message", [
    ("q", KeyError, "key 'q' is missing"),
    ("feasible", KeyError, "key 'feasible' is missing"),
    ("feasible", "yes", "key 'feasible': expected true or false"),
    ("strategy", "grab", "key 'strategy': expected one of rigid, slip, free"),
    ("joint_names", [], "key 'joint_names': expected a list of joint names"),
    ("t", [0.1, 0.0], "key 't': expected strictly increasing finite times"),
    ("q", [[0, 0]], "key 'q': expected 2 rows of 2 finite numbers"),
    ("t", ["0", "0.1"], "key 't': expected numbers"),
    ("q", [[0, 0], [0, "x"]], "key 'q': expected numbers"),
    ("q", [[0, 0], [0]], "key 'q': expected rows of numbers"),
    ("t", [0.0], "key 't': expected 2 to 3600000 samples, got 1"),
    ("urdf", 5, "key 'urdf': expected a name, got 5"),
    ("robot", "", "key 'robot': expected a name"),
    ("grip_force_N", [1.0], "key 'grip_force_N': expected 2 finite numbers"),
    ("base_placement.quaternion", [0, 0, 0, 0], "key 'base_placement.quaternion': is a zero vector"),
    ("base_placement.position", [1e9, 0, 0], "key 'base_placement.position': coordinates beyond 1000 m"),
    ("tool.frame", 5, "key 'tool.frame': expected a frame name"),
])
def test_bad_trajectories_name_file_and_key(key, value, message):
    with pytest.raises(ValidationError, match="^t.json: ") as caught:
        check_trajectory(changed(TRAJECTORY, key, value), "t.json")
    assert message in str(caught.value)


@pytest.mark.parametrize("content, message", [
    (None, "no such JSON file"), ("FIFO", "is a FIFO, not a JSON file"), ("{", "not JSON"), ("[1, 2]", "expected a JSON object, got list"),
    ("[" * 100000 + "]" * 100000, "not usable JSON: nested too deeply"),
])
def test_read_json_says_what_is_wrong_with_the_file(tmp_path, content, message):
    path = tmp_path / "x.json"
    if content == "FIFO":
        os.mkfifo(path)
    elif content is not None:
        path.write_text(content)
    with pytest.raises(SlipkitError, match=message):
        read_json(path)
    path.unlink(missing_ok=True)
    path.write_text(json.dumps(RESULT))
    assert read_json(path) == RESULT
