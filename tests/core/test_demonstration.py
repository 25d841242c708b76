"""The demonstration a result replays: its JSON object comes back as read, a
bad one is refused naming the key, and its coordinates put the grasp point
where the demonstration's own geometry says."""

import json

import numpy as np
import pytest

from slipkit.core.constraints import Hinge
from slipkit.core.demonstration import Demonstration
from slipkit.core.errors import ValidationError

DOOR = {"t": [0.0, 0.05, 0.1, 0.15], "coordinate_kind": "angle_rad", "coordinate": [0.0, 0.1, 0.25, 0.45],
        "start_quaternion": [0.0, 0.0, 0.3826834323650898, 0.9238795325112867], "note": "kept"}


def test_the_json_object_comes_back_as_read():
    demonstration = Demonstration.from_dict(json.loads(json.dumps(DOOR)), "axial")
    assert demonstration.samples == 4 and demonstration.extras == {"note": "kept"}
    assert json.dumps(demonstration.to_dict()) == json.dumps(DOOR)


def test_the_coordinates_are_angles_on_the_hinge():
    """Angles about z from x on a 0.3 m hinge at the origin: the grasp point is
    at (0.3 cos a, 0.3 sin a, 0), by hand."""
    demonstration = Demonstration.from_dict(DOOR, "axial")
    hinge = Hinge(np.zeros(3), np.array([0.0, 0.0, 1.0]), 0.3, np.array([1.0, 0.0, 0.0]))
    angles = np.array(DOOR["coordinate"])
    np.testing.assert_allclose(hinge.point_at(demonstration.coordinate),
                               np.column_stack([0.3 * np.cos(angles), 0.3 * np.sin(angles), np.zeros(4)]),
                               atol=1e-15)


@pytest.mark.parametrize("key, value, named", [
    ("coordinate", [[0.0, 0.0]] * 4, "demonstration.coordinate"),  # a plane's (u, v) for a hinge
    ("t", [0.0, 0.1, 0.1, 0.2], "demonstration.t"),
    ("start_quaternion", [0.0, "x", 0.0, 1.0], "demonstration.start_quaternion"),
])
def test_a_bad_demonstration_is_refused_naming_the_key(key, value, named):
    with pytest.raises(ValidationError) as caught:
        Demonstration.from_dict({**DOOR, key: value}, "axial", "door.json")
    assert caught.value.key == named and str(caught.value).startswith(f"door.json: key '{named}'")
