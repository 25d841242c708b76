"""Tests of recognize.readers.tongs: the tong geometry file (contract §2)."""

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from recognize.exceptions import RecognizeError
from recognize.readers.tongs import (
    DEFAULT_TONGS,
    PadGeometry,
    TongGeometry,
    geometry_from_dict,
    geometry_to_dict,
    load_tongs,
    resolve_tongs,
)
from slipkit.core.rotations import matrices_from_quaternions

# Contract §2's example, written out by hand.
CONTRACT_EXAMPLE = {
    "grasp_point": [0.20, 0.0, 0.0],
    "left": {
        "position": [0.20, 0.025, 0.0],
        "quaternion": [0, 0, 0, 1],
        "grip_axis": [0, 1, 0],
        "friction_axis": [1, 0, 0],
    },
    "right": {
        "position": [0.20, -0.025, 0.0],
        "quaternion": [1, 0, 0, 0],
        "grip_axis": [0, -1, 0],
        "friction_axis": [1, 0, 0],
    },
}


def write_json(path, data) -> str:
    path.write_text(json.dumps(data), encoding="utf-8")
    return str(path)


def assert_one_line_error(error: RecognizeError, name: str, *fragments: str) -> None:
    message = str(error)
    assert "\n" not in message and "\r" not in message
    assert message.startswith(name + ": "), message
    for fragment in fragments:
        assert fragment in message, message


def test_default_tongs_is_the_contract_example():
    as_dict = geometry_to_dict(DEFAULT_TONGS)
    assert as_dict["grasp_point"] == CONTRACT_EXAMPLE["grasp_point"]
    for side in ("left", "right"):
        for key, value in CONTRACT_EXAMPLE[side].items():
            assert as_dict[side][key] == [float(v) for v in value], (side, key)
    assert geometry_from_dict(CONTRACT_EXAMPLE) == DEFAULT_TONGS


def test_default_axes_point_the_same_way_in_the_tong_frame():
    for pad in (DEFAULT_TONGS.left, DEFAULT_TONGS.right):
        tong_R_sensor = Rotation.from_quat(pad.quaternion).as_matrix()
        np.testing.assert_allclose(tong_R_sensor @ pad.grip_axis, [0, 1, 0], atol=1e-15)
        np.testing.assert_allclose(tong_R_sensor @ pad.friction_axis, [1, 0, 0], atol=1e-15)


def test_quaternion_matrices_match_scipy():
    rotations = Rotation.random(50, random_state=3)
    np.testing.assert_allclose(matrices_from_quaternions(rotations.as_quat()), rotations.as_matrix(), atol=1e-14)
    # Both signs give the same rotation.
    np.testing.assert_allclose(matrices_from_quaternions(-rotations.as_quat()), rotations.as_matrix(), atol=1e-14)


def test_geometry_is_frozen():
    with pytest.raises(AttributeError):
        DEFAULT_TONGS.grasp_point = np.zeros(3)


def test_round_trip_through_file(tmp_path):
    rotation = Rotation.from_rotvec([0.3, -0.2, 0.5])
    data = {
        "grasp_point": [0.1, 0.02, -0.03],
        "left": {
            "position": [0.1, 0.03, 0.0],
            "quaternion": rotation.as_quat().tolist(),
            "grip_axis": rotation.inv().apply([0, 1, 0]).tolist(),
            "friction_axis": rotation.inv().apply([0, 0, 1]).tolist(),
        },
        "right": CONTRACT_EXAMPLE["right"] | {"friction_axis": [0, 0, -1]},
        "comment": "extra keys are ignored",
    }
    geometry = load_tongs(write_json(tmp_path / "t.tongs.json", data))
    again = geometry_from_dict(json.loads(json.dumps(geometry_to_dict(geometry))))
    assert again == geometry
    np.testing.assert_allclose(geometry.left.quaternion, rotation.as_quat())


def test_a_geometry_file_read_again_is_validated_once_and_a_changed_one_anew(tmp_path):
    first = load_tongs(write_json(tmp_path / "a.tongs.json", CONTRACT_EXAMPLE))
    assert load_tongs(write_json(tmp_path / "b.tongs.json", CONTRACT_EXAMPLE)) is first  # same text
    moved = CONTRACT_EXAMPLE | {"grasp_point": [0.25, 0.0, 0.0]}
    changed = load_tongs(write_json(tmp_path / "a.tongs.json", moved))
    np.testing.assert_array_equal(changed.grasp_point, [0.25, 0.0, 0.0])
    assert changed == geometry_from_dict(moved) and first == geometry_from_dict(CONTRACT_EXAMPLE)
    with pytest.raises(RecognizeError, match="c.tongs.json"):  # a bad file is never taken from the cache
        load_tongs(write_json(tmp_path / "c.tongs.json", moved | {"grasp_point": [0.0, 0.0]}))


def test_axes_and_quaternions_are_normalised(tmp_path):
    data = json.loads(json.dumps(CONTRACT_EXAMPLE))
    data["left"]["grip_axis"] = [0, 5, 0]
    data["left"]["friction_axis"] = [3, 0, 0.0]
    data["right"]["quaternion"] = [2, 0, 0, 0]
    data["right"]["grip_axis"] = [0, -0.1, 0]
    geometry = load_tongs(write_json(tmp_path / "t.json", data))
    assert geometry == DEFAULT_TONGS
    for pad in (geometry.left, geometry.right):
        for vector in (pad.quaternion, pad.grip_axis, pad.friction_axis):
            assert np.linalg.norm(vector) == pytest.approx(1.0, abs=1e-15)


def mutated(path: str, value):
    data = json.loads(json.dumps(CONTRACT_EXAMPLE))
    keys = path.split(".")
    target = data
    for key in keys[:-1]:
        target = target[key]
    if value is KeyError:
        del target[keys[-1]]
    else:
        target[keys[-1]] = value
    return data


GEOMETRY_ERRORS = [
    (mutated("grasp_point", KeyError), ["missing key 'grasp_point'"]),
    (mutated("left", KeyError), ["missing key 'left'"]),
    (mutated("left.grip_axis", KeyError), ["missing key 'left.grip_axis'"]),
    (mutated("right.quaternion", KeyError), ["missing key 'right.quaternion'"]),
    (mutated("left.grip_axis", [0, 1]), ["key 'left.grip_axis': expected 3 numbers"]),
    (mutated("grasp_point", [0, 0, 0, 0]), ["key 'grasp_point': expected 3 numbers"]),
    (mutated("right.quaternion", [0, 0, 1]), ["key 'right.quaternion': expected 4 numbers"]),
    (mutated("left.position", [0, "a", 0]), ["key 'left.position': expected 3 numbers"]),
    (mutated("left.position", [0, True, 0]), ["key 'left.position'"]),
    (mutated("left.position", "0 0 0"), ["key 'left.position'"]),
    (mutated("left.position", {"x": 0}), ["key 'left.position'"]),
    (mutated("left.position", [0, 1e300, 0]), ["key 'left.position'", "finite"]),
    (mutated("left.position", [0, 10**400, 0]), ["key 'left.position'", "finite"]),
    (mutated("left.grip_axis", [0, 0, 0]), ["key 'left.grip_axis': zero length"]),
    (mutated("right.friction_axis", [0, 0, 0]), ["key 'right.friction_axis': zero length"]),
    (mutated("left.quaternion", [0, 0, 0, 0]), ["key 'left.quaternion': zero length"]),
    (mutated("right.grip_axis", [0, 1, 0]), ["'left.grip_axis'", "'right.grip_axis'", "same way"]),
    (mutated("right.friction_axis", [-1, 0, 0]), ["'left.friction_axis'", "'right.friction_axis'", "same way"]),
    (mutated("left.friction_axis", [0, 1, 0.1]), ["'left.grip_axis'", "'left.friction_axis'"]),
    (mutated("left", [1, 2]), ["key 'left': expected an object"]),
    ([1, 2, 3], ["expected a JSON object"]),
]


@pytest.mark.parametrize("data, fragments", GEOMETRY_ERRORS)
def test_bad_geometry_names_file_and_key(tmp_path, data, fragments):
    path = write_json(tmp_path / "tongs.json", data)
    with pytest.raises(RecognizeError) as caught:
        load_tongs(path)
    assert_one_line_error(caught.value, path, *fragments)


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("", "not valid JSON"),
        ('{"grasp_point": [0, 0, 0], ', "not valid JSON"),
        ('{"grasp_point": [NaN, 0, 0]}', "key 'grasp_point'"),
        ('{"grasp_point": [Infinity, 0, 0]}', "key 'grasp_point'"),
        ("[" * 100000, "not valid JSON"),
    ],
)
def test_bad_json_text(tmp_path, text, fragment):
    path = tmp_path / "t.tongs.json"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(RecognizeError) as caught:
        load_tongs(path)
    assert_one_line_error(caught.value, str(path), fragment)


def test_unreadable_geometry_files(tmp_path):
    not_utf8 = tmp_path / "latin.json"
    not_utf8.write_bytes(b'{"grasp_point": "\xe9"}')
    for path, fragment in [
        (not_utf8, "not UTF-8"),
        (tmp_path / "absent.json", "no such"),
        (tmp_path, "is a folder"),
    ]:
        with pytest.raises(RecognizeError) as caught:
            load_tongs(path)
        assert_one_line_error(caught.value, str(path), fragment)


def test_resolve_tongs_flag_sidecar_default(tmp_path):
    csv_path = tmp_path / "demo.csv"
    csv_path.write_text("t,x,y,z\n", encoding="utf-8")
    assert resolve_tongs(csv_path, None) == (DEFAULT_TONGS, "default")

    sidecar = mutated("grasp_point", [0.0, 0.0, 0.0])
    write_json(tmp_path / "demo.tongs.json", sidecar)
    geometry, source = resolve_tongs(csv_path, None)
    assert source == "sidecar"
    np.testing.assert_array_equal(geometry.grasp_point, [0, 0, 0])

    flag = mutated("grasp_point", [0.3, 0.0, 0.0])
    flag_path = write_json(tmp_path / "other.json", flag)
    geometry, source = resolve_tongs(csv_path, flag_path)
    assert source == "flag"
    np.testing.assert_array_equal(geometry.grasp_point, [0.3, 0, 0])

    # Another recording in the same folder does not pick up demo's sidecar.
    assert resolve_tongs(tmp_path / "other-demo.csv", None)[1] == "default"


def test_bad_sidecar_is_named(tmp_path):
    csv_path = tmp_path / "demo.csv"
    sidecar = tmp_path / "demo.tongs.json"
    write_json(sidecar, mutated("left.grip_axis", [1, 2]))
    with pytest.raises(RecognizeError) as caught:
        resolve_tongs(csv_path, None)
    assert_one_line_error(caught.value, str(sidecar), "left.grip_axis")


def test_hand_built_geometry_is_normalised():
    geometry = TongGeometry(
        grasp_point=(0, 0, 0),
        left=DEFAULT_TONGS.left,
        right=PadGeometry([0, -0.03, 0], [2, 0, 0, 0], [0, -2, 0], [4, 0, 0]),
    )
    assert geometry.right.grip_axis.tolist() == [0, -1, 0]
    assert geometry.right.quaternion.tolist() == [1, 0, 0, 0]


# --- property-based: mangled geometry files -------------------------------------------

json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**20), 10**20)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=5), inner, max_size=4),
    max_leaves=10,
)
KEY_PATHS = [
    "grasp_point",
    "left",
    "right",
    *[
        f"{side}.{key}"
        for side in ("left", "right")
        for key in ("position", "quaternion", "grip_axis", "friction_axis")
    ],
]


@st.composite
def geometry_texts(draw) -> bytes:
    kind = draw(st.sampled_from(["mutated", "bytes", "truncated", "vector"]))
    if kind == "bytes":
        return draw(st.binary(max_size=200))
    data = json.loads(json.dumps(CONTRACT_EXAMPLE))
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(KEY_PATHS))
        keys = path.split(".")
        target = data
        for key in keys[:-1]:
            target = target.get(key) if isinstance(target, dict) else None
        if not isinstance(target, dict):
            continue
        if kind == "vector":
            target[keys[-1]] = draw(st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=5))
        elif draw(st.booleans()):
            target.pop(keys[-1], None)
        else:
            target[keys[-1]] = draw(json_values)
    text = json.dumps(data).encode("utf-8")
    if kind == "truncated":
        text = text[: draw(st.integers(0, len(text)))]
    return text


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=geometry_texts())
def test_mangled_geometry_is_loaded_or_refused_cleanly(tmp_path, text):
    path = tmp_path / "mangled.tongs.json"
    path.write_bytes(text)
    try:
        geometry = load_tongs(path)
    except RecognizeError as error:
        assert_one_line_error(error, str(path))
        return
    for pad in (geometry.left, geometry.right):
        for vector in (pad.quaternion, pad.grip_axis, pad.friction_axis):
            assert np.linalg.norm(vector) == pytest.approx(1.0)
    left = geometry.left.tong_R_sensor @ geometry.left.grip_axis
    right = geometry.right.tong_R_sensor @ geometry.right.grip_axis
    assert left @ right >= math.cos(math.radians(45)) - 1e-12
    assert np.all(np.isfinite(geometry.grasp_point))
