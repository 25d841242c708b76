"""Tests of recognize.readers.recording: the recording CSV (contract §1) and in-memory columns."""

import dataclasses
import json
import string
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from recognize.exceptions import RecognizeError
from recognize.readers.recording import (
    KNOWN_COLUMNS,
    MIN_GRIP_FORCE_N,
    MIN_POSE_SAMPLES,
    PAD_COLUMNS,
    read_recording,
    recording_from_columns,
)
from recognize.readers.tongs import DEFAULT_TONGS, geometry_to_dict

REAL_DATA = Path(__file__).resolve().parents[2] / "data" / "real"
HALF_GAP = 0.025  # m, DEFAULT_TONGS pads at +-0.025 in tong y


def cell(value: float) -> str:
    return "" if np.isnan(value) else repr(float(value))


def write_csv(path: Path, columns: dict, order=None) -> str:
    names = list(order or columns)
    n = len(columns[names[0]])
    lines = [",".join(names)]
    for i in range(n):
        lines.append(",".join(cell(columns[name][i]) if np.ndim(columns[name]) else "" for name in names))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return str(path)


def pose_columns(n: int, seed: int = 0) -> tuple[dict, Rotation]:
    rng = np.random.default_rng(seed)
    rotation = Rotation.from_rotvec(np.cumsum(rng.normal(0, 0.05, (n, 3)), axis=0))
    quaternion = rotation.as_quat()
    columns = {"t": np.arange(n) * 0.01 + 3.0}
    for axis in "xyz":
        columns[axis] = rng.normal(0, 0.3, n)
    for k, name in enumerate(("qx", "qy", "qz", "qw")):
        columns[name] = quaternion[:, k]
    return columns, rotation


def pad_columns(rotation: Rotation, tong_force, tong_moment, squeeze, friction) -> dict:
    """Pad wrenches (sensor frames) of DEFAULT_TONGS: external load shared equally,
    squeeze and friction couple opposite on the two pads (left at +y pushes -y, drags +x)."""
    n = len(squeeze)
    internal = np.stack([friction, -squeeze, np.zeros(n)], axis=1)
    columns = {}
    for side, pad, sign in (("left", DEFAULT_TONGS.left, 1.0), ("right", DEFAULT_TONGS.right, -1.0)):
        to_sensor = Rotation.from_quat(pad.quaternion).inv()
        wrench = np.hstack([to_sensor.apply(tong_force / 2 + sign * internal), to_sensor.apply(tong_moment / 2)])
        for k, name in enumerate(("fx", "fy", "fz", "mx", "my", "mz")):
            columns[f"{side}_{name}"] = wrench[:, k]
    return columns


def physical_pad_recording(n: int = 60, seed: int = 0):
    rng = np.random.default_rng(seed + 100)
    columns, rotation = pose_columns(n, seed)
    squeeze = rng.uniform(2, 20, n)
    friction = rng.uniform(0, 8, n)
    tong_force = np.stack([np.zeros(n), np.zeros(n), rng.normal(0, 5, n)], axis=1)  # off the pad axes
    tong_moment = rng.normal(0, 0.4, (n, 3))
    columns |= pad_columns(rotation, tong_force, tong_moment, squeeze, friction)
    truth = dict(rotation=rotation, squeeze=squeeze, friction=friction, tong_force=tong_force, tong_moment=tong_moment)
    return columns, truth


def assert_one_line_error(error: RecognizeError, name: str, *fragments: str) -> None:
    message = str(error)
    assert "\n" not in message and "\r" not in message, message
    assert message.startswith(name + ": "), message
    for fragment in fragments:
        assert fragment in message, message


def assert_same_recording(a, b):
    for field in ("t", "position", "quaternion", "force", "moment", "grip_force", "friction_force"):
        x, y = getattr(a, field), getattr(b, field)
        assert (x is None) == (y is None), field
        if x is not None:
            np.testing.assert_array_equal(x, y, err_msg=field)


# --- physics through the file ------------------------------------------------------------


def test_pad_recording_gives_grip_friction_and_net_wrench(tmp_path):
    columns, truth = physical_pad_recording()
    recording = read_recording(write_csv(tmp_path / "pads.csv", columns))
    rotation = truth["rotation"]
    np.testing.assert_allclose(recording.grip_force, truth["squeeze"], rtol=1e-12)
    np.testing.assert_allclose(recording.friction_force, truth["friction"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(recording.mu_k, truth["friction"] / truth["squeeze"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(recording.force, rotation.apply(truth["tong_force"]), atol=1e-12)
    couple = np.zeros_like(truth["tong_moment"])
    couple[:, 2] = -2 * HALF_GAP * truth["friction"]  # opposite friction forces 2r apart
    np.testing.assert_allclose(recording.moment, rotation.apply(truth["tong_moment"] + couple), atol=1e-12)
    assert recording.wrench_source == "pads"
    assert recording.evidence_available == ("position", "orientation", "force", "moment", "pads")
    assert recording.geometry_source == "default"


def test_grasp_point_in_world_matches_scipy(tmp_path):
    columns, rotation = pose_columns(30, seed=1)
    recording = read_recording(write_csv(tmp_path / "pose.csv", columns))
    tong_position = np.stack([columns["x"], columns["y"], columns["z"]], axis=1)
    expected = tong_position + rotation.apply(DEFAULT_TONGS.grasp_point)
    np.testing.assert_allclose(recording.position, expected, atol=1e-14)
    assert (Rotation.from_quat(recording.quaternion).inv() * rotation).magnitude() == pytest.approx(
        np.zeros(30), abs=1e-7
    )
    np.testing.assert_array_equal(recording.t, columns["t"])


def test_the_rotations_are_the_quaternions_made_once(tmp_path):
    """Recording.world_R_tong: scipy's matrices of the quaternions, the reader's (kept from
    placing the grasp point), and made afresh for a copy with a field replaced."""
    columns, rotation = pose_columns(30, seed=4)
    recording = read_recording(write_csv(tmp_path / "pose.csv", columns))
    np.testing.assert_allclose(recording.world_R_tong, rotation.as_matrix(), atol=1e-12)
    assert recording.world_R_tong is recording.world_R_tong
    copy = dataclasses.replace(recording, up=np.array([0.0, 0.0, 1.0]))
    assert copy.world_R_tong is not recording.world_R_tong
    np.testing.assert_allclose(copy.world_R_tong, rotation.as_matrix(), atol=1e-12)
    without = dataclasses.replace(recording, quaternion=None)
    assert without.world_R_tong is None


def test_sign_flips_are_made_continuous(tmp_path):
    columns, rotation = pose_columns(50, seed=2)
    flips = np.random.default_rng(3).choice([-1.0, 1.0], size=50)
    for name in ("qx", "qy", "qz", "qw"):
        columns[name] = columns[name] * flips
    columns["qx"][20] = np.nan  # continuity is along the rows that have a quaternion
    recording = read_recording(write_csv(tmp_path / "flips.csv", columns))
    q = recording.quaternion
    valid = ~np.isnan(q[:, 0])
    assert valid.sum() == 49
    kept = q[valid]
    assert (np.einsum("ij,ij->i", kept[1:], kept[:-1]) >= 0).all()
    original = rotation.as_quat()[valid]
    sign = np.sign(np.einsum("ij,ij->i", kept, original))
    np.testing.assert_allclose(kept, original * sign[:, None], atol=1e-12)
    assert (sign == sign[0]).all()  # one global sign: the first row's


def test_quaternions_are_renormalised(tmp_path):
    columns, rotation = pose_columns(20, seed=4)
    scale = np.linspace(0.2, 30.0, 20)
    for name in ("qx", "qy", "qz", "qw"):
        columns[name] = columns[name] * scale
    recording = read_recording(write_csv(tmp_path / "scaled.csv", columns))
    np.testing.assert_allclose(np.linalg.norm(recording.quaternion, axis=1), 1.0, rtol=1e-14)
    np.testing.assert_allclose(recording.quaternion, rotation.as_quat(), atol=1e-14)


def test_zero_quaternion_is_a_missing_sample(tmp_path):
    columns, _ = pose_columns(20, seed=5)
    for name in ("qx", "qy", "qz", "qw"):
        columns[name][7] = 0.0
    recording = read_recording(write_csv(tmp_path / "zero.csv", columns))
    assert np.isnan(recording.quaternion[7]).all()
    assert np.isnan(recording.position[7]).all()  # grasp point 0.2 m off the tracked point: unknown
    assert np.isfinite(np.delete(recording.position, 7, axis=0)).all()

    geometry = geometry_to_dict(DEFAULT_TONGS) | {"grasp_point": [0.0, 0.0, 0.0]}
    at_marker = recording_from_columns(columns, geometry)
    np.testing.assert_array_equal(at_marker.position[7], [columns["x"][7], columns["y"][7], columns["z"][7]])


def test_missing_cells_stay_missing_for_their_group_only(tmp_path):
    columns, _ = physical_pad_recording(n=30, seed=6)
    columns["qw"][3] = np.nan  # empty cell
    columns["x"][5] = np.nan
    columns["left_mz"][8] = np.nan
    path = tmp_path / "gaps.csv"
    write_csv(path, columns)
    # One of them written as the text 'nan' rather than an empty cell.
    lines = path.read_text().splitlines()
    names = lines[0].split(",")
    fields = lines[1 + 5].split(",")
    fields[names.index("x")] = "NaN"
    lines[1 + 5] = ",".join(fields)
    path.write_text("\n".join(lines) + "\n")
    recording = read_recording(path)

    assert np.isnan(recording.quaternion[3]).all() and np.isnan(recording.position[3]).all()
    assert np.isfinite(recording.grip_force[3]) and np.isfinite(recording.friction_force[3])
    assert np.isnan(recording.force[3]).all()  # pads cannot be put in the world frame there
    assert np.isnan(recording.position[5]).all() and np.isfinite(recording.quaternion[5]).all()
    assert np.isfinite(recording.force[5]).all()
    for values in (recording.grip_force, recording.friction_force, recording.mu_k):
        assert np.isnan(values[8])
    assert np.isnan(recording.force[8]).all() and np.isnan(recording.moment[8]).all()
    assert np.isfinite(recording.position[8]).all()
    others = np.setdiff1d(np.arange(30), [3, 5, 8])
    for values in (recording.position, recording.quaternion, recording.force, recording.moment, recording.grip_force):
        assert np.isfinite(values[others]).all()
    # Nothing was zero-filled: the good rows agree with the complete recording.
    complete, _ = physical_pad_recording(n=30, seed=6)
    reference = recording_from_columns(complete, DEFAULT_TONGS)
    np.testing.assert_allclose(recording.position[others], reference.position[others], rtol=0, atol=1e-15)


def test_column_order_is_free_and_unknown_columns_ignored(tmp_path):
    columns, _ = physical_pad_recording(n=20, seed=7)
    reference = read_recording(write_csv(tmp_path / "a.csv", columns))
    order = list(columns)[::-1]
    path = tmp_path / "b.csv"
    write_csv(path, columns, order)
    lines = path.read_text().splitlines()
    lines = [lines[0] + ",label, Note "] + [line + f",row {i},x" for i, line in enumerate(lines[1:])]
    path.write_text("\r\n".join(lines) + "\r\n")
    assert_same_recording(read_recording(path), reference)


def test_columns_and_csv_give_the_same_recording(tmp_path):
    columns, _ = physical_pad_recording(n=25, seed=8)
    columns["qy"][4] = np.nan
    from_file = read_recording(write_csv(tmp_path / "c.csv", columns))
    in_memory = recording_from_columns(columns, geometry_to_dict(DEFAULT_TONGS), path="sim")
    assert_same_recording(from_file, in_memory)
    assert in_memory.path == "sim" and in_memory.geometry == DEFAULT_TONGS


def test_position_only_recording_tracks_the_grasp_point(tmp_path):
    columns, _ = pose_columns(15, seed=9)
    for name in ("qx", "qy", "qz", "qw"):
        del columns[name]
    rng = np.random.default_rng(10)
    columns |= {"fx": rng.normal(size=15), "fy": rng.normal(size=15), "fz": rng.normal(size=15)}
    recording = read_recording(write_csv(tmp_path / "p.csv", columns))
    np.testing.assert_array_equal(recording.position[:, 0], columns["x"])  # grasp_point 0.2 m ignored
    assert recording.quaternion is None and recording.moment is None and recording.grip_force is None
    assert recording.mu_k is None
    np.testing.assert_array_equal(recording.force[:, 1], columns["fy"])
    assert recording.wrench_source == "net"
    assert recording.evidence_available == ("position", "force")
    assert any("grasp_point ignored" in note for note in recording.notes)


def test_net_wrench_columns(tmp_path):
    columns, _ = pose_columns(15, seed=11)
    rng = np.random.default_rng(12)
    net = rng.normal(size=(15, 6))
    columns |= dict(zip(("fx", "fy", "fz", "mx", "my", "mz"), net.T))
    columns["my"][2] = np.nan
    recording = read_recording(write_csv(tmp_path / "n.csv", columns))
    np.testing.assert_array_equal(recording.force, net[:, :3])
    assert np.isnan(recording.moment[2]).all()
    np.testing.assert_array_equal(np.delete(recording.moment, 2, axis=0), np.delete(net[:, 3:], 2, axis=0))
    assert recording.evidence_available == ("position", "orientation", "force", "moment")


def test_evidence_available_whatever_row_holds_it(tmp_path):
    """A channel counts when any row has it: the first row missing it, or every row."""
    columns, _ = pose_columns(15, seed=11)
    rng = np.random.default_rng(12)
    net = rng.normal(size=(15, 6))
    net[:3, :3] = np.nan  # the force only from the fourth row on
    net[:, 3:] = np.nan  # no moment at all
    columns |= dict(zip(("fx", "fy", "fz", "mx", "my", "mz"), net.T))
    recording = read_recording(write_csv(tmp_path / "late.csv", columns))
    assert recording.evidence_available == ("position", "orientation", "force")
    arrays = {"position": recording.position, "orientation": recording.quaternion, "force": recording.force,
              "moment": recording.moment}
    assert recording.evidence_available == tuple(kind for kind, values in arrays.items()
                                                 if np.isfinite(values).any())


def test_pads_win_over_net_wrench_columns(tmp_path):
    columns, truth = physical_pad_recording(n=20, seed=13)
    columns |= {name: np.full(20, 99.0) for name in ("fx", "fy", "fz", "mx", "my", "mz")}
    recording = read_recording(write_csv(tmp_path / "both.csv", columns))
    np.testing.assert_allclose(recording.force, truth["rotation"].apply(truth["tong_force"]), atol=1e-12)
    assert recording.wrench_source == "pads"
    assert any("ignored" in note for note in recording.notes)


def test_pads_without_orientation(tmp_path):
    columns, truth = physical_pad_recording(n=20, seed=14)
    for name in ("qx", "qy", "qz", "qw"):
        del columns[name]
    recording = read_recording(write_csv(tmp_path / "po.csv", columns))
    np.testing.assert_allclose(recording.grip_force, truth["squeeze"], rtol=1e-12)
    assert recording.force is None and recording.wrench_source is None
    assert recording.evidence_available == ("position", "pads")
    columns |= {"fx": np.ones(20), "fy": np.zeros(20), "fz": np.zeros(20)}
    recording = read_recording(write_csv(tmp_path / "po2.csv", columns))
    np.testing.assert_array_equal(recording.force[:, 0], np.ones(20))
    assert recording.wrench_source == "net"


def test_mu_k_is_nan_for_a_light_grip():
    columns, rotation = pose_columns(12, seed=15)
    squeeze = np.array([0.0, 0.1, 0.49, 0.5, 1.0, 5.0] * 2)
    friction = np.full(12, 0.3)
    columns |= pad_columns(rotation, np.zeros((12, 3)), np.zeros((12, 3)), squeeze, friction)
    mu_k = recording_from_columns(columns, DEFAULT_TONGS).mu_k
    light = squeeze < MIN_GRIP_FORCE_N
    assert np.isnan(mu_k[light]).all()
    np.testing.assert_allclose(mu_k[~light], 0.3 / squeeze[~light], rtol=1e-12)


def test_tongs_argument_and_sidecar(tmp_path):
    columns, rotation = pose_columns(15, seed=16)
    csv_path = write_csv(tmp_path / "demo.csv", columns)
    sidecar = geometry_to_dict(DEFAULT_TONGS) | {"grasp_point": [0.0, 0.0, 0.1]}
    (tmp_path / "demo.tongs.json").write_text(json.dumps(sidecar))
    recording = read_recording(csv_path)
    assert recording.geometry_source == "sidecar"
    tong_position = np.stack([columns["x"], columns["y"], columns["z"]], axis=1)
    np.testing.assert_allclose(recording.position, tong_position + rotation.apply([0, 0, 0.1]), atol=1e-14)

    flag = tmp_path / "flag.json"
    flag.write_text(json.dumps(geometry_to_dict(DEFAULT_TONGS)))
    assert read_recording(csv_path, tongs=str(flag)).geometry_source == "flag"
    assert read_recording(csv_path, tongs=DEFAULT_TONGS).geometry_source == "flag"
    np.testing.assert_allclose(
        read_recording(csv_path, tongs=flag).position, tong_position + rotation.apply([0.2, 0, 0]), atol=1e-14
    )


# --- errors ------------------------------------------------------------------------------

GOOD_HEADER = "t,x,y,z,qx,qy,qz,qw"


def good_rows(n=12, start=0):
    return [f"{0.1 * i:.1f},{i},0,0,0,0,0,1" for i in range(start, start + n)]


def csv_text(header=GOOD_HEADER, rows=None):
    return "\n".join([header] + (good_rows() if rows is None else rows)) + "\n"


CSV_ERRORS = [
    ("", ["empty file"]),
    ("  \n\n", ["empty file"]),
    (GOOD_HEADER + "\n", ["no data rows"]),
    (csv_text(rows=good_rows(5) + ["0.5,1,2,3,0,0,0,abc"] + good_rows(6, 6)), ["row 6: column 'qw' is not a number: 'abc'"]),
    (csv_text(rows=["0,1,2,3,0,0,0,1", "\t", "0.1,1,2,3,0,0,0,1e"] + good_rows(10, 2)), ["row 3: column 'qw'", "'1e'"]),
    (csv_text(rows=good_rows(3) + ["0.3,1,2,inf,0,0,0,1"] + good_rows(8, 4)), ["row 4: column 'z'", "finite"]),
    (csv_text(rows=good_rows(3) + ["0.3,1,2,1e400,0,0,0,1"] + good_rows(8, 4)), ["row 4: column 'z'"]),
    (csv_text(rows=good_rows(3) + ["0.3,1,2,1e13,0,0,0,1"] + good_rows(8, 4)), ["row 4: column 'z'"]),
    (csv_text(rows=good_rows(3) + [",1,2,3,0,0,0,1"] + good_rows(8, 4)), ["row 4: column 't' is missing"]),
    (csv_text(rows=good_rows(3) + ["0.1,1,2,3,0,0,0,1"] + good_rows(8, 4)), ["row 4: t = 0.1", "strictly increasing"]),
    (csv_text(rows=good_rows(3) + ["0.3,1,2,3,0,0,1"] + good_rows(8, 4)), ["row 4: 7 fields, the header has 8"]),
    (csv_text(rows=good_rows(3) + ["0.3,1,2,3,0,0,0,1,"] + good_rows(8, 4)), ["row 4: 9 fields"]),
    (csv_text(header="t,x,y,qx,qy,qz,qw", rows=["0,1,2,0,0,0,1"]), ["missing required column 'z'"]),
    (csv_text(header="time,x,y", rows=["0,1,2"]), ["missing required columns 't', 'z'"]),
    (csv_text(header="t,x,y,z,qx,qy,qz", rows=["0,1,2,3,0,0,0"]), ["qx, qy, qz, qw is incomplete: missing 'qw'"]),
    (csv_text(header="t,x,y,z,qw,qx", rows=["0,1,2,3,0,0"]), ["incomplete: missing 'qy', 'qz'"]),
    (csv_text(header="t,x,y,z,fx,fy", rows=["0,1,2,3,0,0"]), ["fx, fy, fz is incomplete: missing 'fz'"]),
    (csv_text(header="t,x,y,z,mx,my,mz", rows=["0,1,2,3,0,0,0"]), ["mx, my, mz need the net force columns"]),
    (csv_text(header="t,x,y,z," + ",".join(PAD_COLUMNS[:11]), rows=["0"] * 1), ["incomplete: missing 'right_mz'"]),
    (csv_text(header="t,x,y,z,x", rows=["0,1,2,3,4"]), ["duplicate column 'x'"]),
    (csv_text(header="t,x,y,z,note,note", rows=["0,1,2,3,a,b"]), ["duplicate column 'note'"]),
    (csv_text(rows=good_rows(9)), [f"only 9 rows with a complete pose (position and orientation); at least {MIN_POSE_SAMPLES}"]),
    (csv_text(rows=[r.replace(",0,0,0,1", ",0,0,0,0") if i % 2 else r for i, r in enumerate(good_rows(16))]), ["only 8 rows"]),
]


@pytest.mark.parametrize("text, fragments", CSV_ERRORS)
def test_bad_recording_names_file_and_row(tmp_path, text, fragments):
    path = tmp_path / "bad.csv"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(RecognizeError) as caught:
        read_recording(path)
    assert_one_line_error(caught.value, str(path), *fragments)


def test_unreadable_recordings(tmp_path):
    latin = tmp_path / "latin.csv"
    latin.write_bytes(csv_text().encode() + "0.9,é,0,0,0,0,0,1\n".encode("latin-1"))
    cases = [(latin, "not UTF-8"), (tmp_path / "absent.csv", "no such recording file"), (tmp_path, "is a folder")]
    for path, fragment in cases:
        with pytest.raises(RecognizeError) as caught:
            read_recording(path)
        assert_one_line_error(caught.value, str(path), fragment)


def test_bad_cell_message_is_one_line_even_for_odd_text(tmp_path):
    path = tmp_path / "odd.csv"
    path.write_text(csv_text(rows=good_rows(4) + ["0.4,1,2,3,0,0,0,\x07" + "z" * 100] + good_rows(7, 5)))
    with pytest.raises(RecognizeError) as caught:
        read_recording(path)
    assert_one_line_error(caught.value, str(path), "row 5: column 'qw'", "\\x07")
    assert len(str(caught.value)) < 200


def test_bom_and_blank_lines_are_tolerated_and_rows_count_lines(tmp_path):
    path = tmp_path / "bom.csv"
    rows = good_rows(6) + [""] + good_rows(6, 6)
    path.write_text("\ufeff" + csv_text(rows=rows), encoding="utf-8")
    assert len(read_recording(path).t) == 12
    rows[-1] = rows[-1].replace(",1", ",x", 1)  # line 14 of the file: row 13
    path.write_text(csv_text(rows=rows), encoding="utf-8")
    with pytest.raises(RecognizeError) as caught:
        read_recording(path)
    assert_one_line_error(caught.value, str(path), "row 13: column 'x'")


@pytest.mark.parametrize(
    "change, fragments",
    [
        (lambda c: c.update(x=c["x"][:-1]), ["differ in length"]),
        (lambda c: c.update(y=np.ones((20, 2))), ["column 'y'", "1-D"]),
        (lambda c: c.update(z=["a"] * 20), ["column 'z' is not numeric"]),
        (lambda c: c["qx"].__setitem__(4, np.inf), ["row 5: column 'qx'"]),
        (lambda c: c.pop("qz"), ["missing 'qz'"]),
        (lambda c: c.update(t=c["t"][::-1].copy()), ["row 2", "strictly increasing"]),
        (lambda c: c["t"].__setitem__(-1, 1e9), ["row 20: t = 1e+09 s comes", "at most 60 s between rows"]),
        (lambda c: [c.update({k: v[:0]}) for k, v in list(c.items())], ["no data rows"]),
    ],
)
def test_bad_columns_in_memory(change, fragments):
    columns, _ = pose_columns(20, seed=17)
    change(columns)
    with pytest.raises(RecognizeError) as caught:
        recording_from_columns(columns, DEFAULT_TONGS, path="sim-7")
    assert_one_line_error(caught.value, "sim-7", *fragments)


def test_a_recording_longer_than_an_hour_is_refused():
    """Issue 19 (3): its evaluation grid would not fit in memory; a clock mistake."""
    columns, _ = pose_columns(100, seed=19)
    columns["t"] = np.arange(100) * 59.0
    with pytest.raises(RecognizeError) as caught:
        recording_from_columns(columns, DEFAULT_TONGS, path="sim-9")
    assert_one_line_error(caught.value, "sim-9", "spans 5841 s; at most 3600 s")


def test_inputs_that_are_not_regular_files_are_refused_unread(tmp_path):
    """Issue 19 (4): a FIFO (which would block), links to /dev/zero and /dev/urandom (which
    would fill memory), a file over the size bound: one line each, nothing read."""
    import os

    from slipkit.core import inputs

    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    zero, noise = tmp_path / "zero.csv", tmp_path / "noise.csv"
    zero.symlink_to("/dev/zero")
    noise.symlink_to("/dev/urandom")
    for path, kind in ((fifo, "a FIFO"), (zero, "a device"), (noise, "a device")):
        with pytest.raises(RecognizeError) as caught:
            read_recording(path)
        assert_one_line_error(caught.value, str(path), f"is {kind}, not a recording file")
    big = tmp_path / "big.csv"
    with open(big, "wb") as stream:  # sparse: no disk used
        stream.truncate(inputs.MAX_DATA_BYTES + 1)
    with pytest.raises(RecognizeError) as caught:
        read_recording(big)
    assert_one_line_error(caught.value, str(big), "1073741825 bytes, more than a recording file may hold (1 GiB)")


def test_bad_geometry_dict_in_memory():
    columns, _ = pose_columns(20, seed=18)
    geometry = geometry_to_dict(DEFAULT_TONGS)
    geometry["left"]["grip_axis"] = [0, 0]
    with pytest.raises(RecognizeError) as caught:
        recording_from_columns(columns, geometry, path="sim-8")
    assert_one_line_error(caught.value, "sim-8", "key 'left.grip_axis'")


# --- real data ---------------------------------------------------------------------------


def test_every_real_recording_loads():
    files = sorted(REAL_DATA.glob("*.csv"))
    labels = json.loads((REAL_DATA / "truth.json").read_text())
    assert sorted(p.stem for p in files) == sorted(labels) and len(files) == 36
    assert (REAL_DATA / "LICENSE-tum-articulation.txt").is_file()
    for path in files:
        recording = read_recording(path)
        lines = [line for line in path.read_text().splitlines()[1:] if line.strip()]
        assert len(recording.t) == len(lines), path.name
        assert (np.diff(recording.t) > 0).all()
        if path.name.startswith("kitchen-"):
            assert recording.geometry_source == "sidecar"
            assert "orientation" in recording.evidence_available
            # The sidecar puts the grasp point at the marker: positions are the raw columns.
            first = [float(v) for v in lines[0].split(",")[1:4]]
            np.testing.assert_allclose(recording.position[0], first)
            np.testing.assert_allclose(np.linalg.norm(recording.quaternion, axis=1), 1.0)
            dots = np.einsum("ij,ij->i", recording.quaternion[1:], recording.quaternion[:-1])
            assert (dots >= 0).all()
        else:
            assert recording.geometry_source == "default"
            assert recording.quaternion is None
            assert recording.evidence_available == ("position",)
        assert np.isfinite(recording.position).all()


# --- property-based: mangled recordings never escape as another exception ------------------



ODD_CELLS = ["", "nan", "NaN", " ", "inf", "-inf", "1e400", "1e308", "-1e300"]
ODD_CELLS += ["abc", "1e", "0x10", "1_0", ".", "+", "١"]


@st.composite
def recording_texts(draw) -> bytes:
    kind = draw(st.sampled_from(["table"] * 6 + ["bytes", "text"]))
    if kind == "bytes":
        return draw(st.binary(max_size=300))
    if kind == "text":
        return draw(st.text(alphabet=string.printable + "é\x00\u2028", max_size=300)).encode("utf-8")
    # Few draws, then a seeded generator for the bulk: keeps examples cheap to generate.
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    groups = [("t", "x", "y", "z")]
    if draw(st.booleans()):
        groups.append(("qx", "qy", "qz", "qw"))
    if draw(st.booleans()):
        groups.append(PAD_COLUMNS)
    if draw(st.booleans()):
        groups.append(("fx", "fy", "fz", "mx", "my", "mz")[: draw(st.sampled_from([3, 6]))])
    header = [name for group in groups for name in group] + (["label"] if draw(st.booleans()) else [])
    header = list(rng.permutation(header))
    mangle = draw(st.sampled_from(["none"] * 6 + ["drop", "duplicate", "swap", "rename"]))
    i, j = rng.integers(0, len(header), size=2)
    if mangle == "drop":
        header.pop(i)
    elif mangle == "duplicate":
        header.append(header[i])
    elif mangle == "swap":
        header[i], header[j] = header[j], header[i]
    elif mangle == "rename":
        header[i] = draw(st.text(max_size=4))
    n = draw(st.sampled_from([15, 25, MIN_POSE_SAMPLES, 3, 1, 0]))
    time_step = draw(st.sampled_from([0.01] * 4 + [-0.01, 0.0]))
    scale = draw(st.sampled_from([1.0, 1.0, 1e-9, 1e11]))
    values = rng.normal(size=(n, len(header))) * scale
    cells = [[repr(float(v)) for v in row] for row in values]
    if "t" in header:
        for k, row in enumerate(cells):
            row[header.index("t")] = repr(k * time_step if time_step else 1.0)
    odd_cells = draw(st.sampled_from([0, 0, 1, 3, 20]))
    for _ in range(odd_cells if n else 0):
        cells[rng.integers(n)][rng.integers(len(header))] = ODD_CELLS[rng.integers(len(ODD_CELLS))]
    rows = [",".join(row) for row in cells]
    rare = st.sampled_from([False] * 8 + [True])  # (hypothesis favours small integers: not those)
    if rows and draw(rare):
        k = rng.integers(n)
        rows[k] = rows[k][: rng.integers(len(rows[k]) + 1)]
    text = "\n".join([",".join(header)] + rows)
    if draw(rare):
        text = text[: rng.integers(len(text) + 1)]
    return text.encode("utf-8")


def check_recording_shapes(recording) -> None:
    n = len(recording.t)
    assert np.isfinite(recording.t).all() and (np.diff(recording.t) > 0).all()
    assert recording.position.shape == (n, 3)
    for values, width in (
        (recording.position, 3),
        (recording.quaternion, 4),
        (recording.force, 3),
        (recording.moment, 3),
    ):
        if values is None:
            continue
        assert values.shape == (n, width)
        missing = np.isnan(values).any(axis=1)
        assert np.isnan(values[missing]).all()  # a row is whole or wholly missing
        assert np.isfinite(values[~missing]).all()
    if recording.quaternion is not None:
        kept = recording.quaternion[~np.isnan(recording.quaternion[:, 0])]
        np.testing.assert_allclose(np.linalg.norm(kept, axis=1), 1.0)
        assert (np.einsum("ij,ij->i", kept[1:], kept[:-1]) >= 0).all()
    if recording.grip_force is not None:
        for values in (recording.grip_force, recording.friction_force):
            assert values.shape == (n,)
            assert (values[~np.isnan(values)] >= 0).all() and not np.isinf(values).any()
    pose = np.isfinite(recording.position).all(axis=1)
    if recording.quaternion is not None:
        pose &= np.isfinite(recording.quaternion).all(axis=1)
    assert pose.sum() >= MIN_POSE_SAMPLES


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    text=recording_texts(),
    tongs=st.sampled_from([None] * 5 + [json.dumps(geometry_to_dict(DEFAULT_TONGS)).encode(), b"{}", b""]),
)
def test_mangled_recording_is_read_or_refused_cleanly(tmp_path, text, tongs):
    path = tmp_path / "mangled.csv"
    path.write_bytes(text)
    sidecar = tmp_path / "mangled.tongs.json"
    if tongs is None:
        sidecar.unlink(missing_ok=True)
    else:
        sidecar.write_bytes(tongs)
    try:
        recording = read_recording(path)
    except RecognizeError as error:
        message = str(error)
        assert "\n" not in message and "\r" not in message
        assert message.startswith(str(path) + ": ") or message.startswith(str(sidecar) + ": "), message
        event("refused")
        return
    event("read")
    check_recording_shapes(recording)


@settings(max_examples=100, deadline=None)
@given(
    data=st.dictionaries(
        st.sampled_from(KNOWN_COLUMNS + ("other",)),
        st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=0, max_size=14),
        max_size=len(KNOWN_COLUMNS),
    )
)
def test_random_columns_are_read_or_refused_cleanly(data):
    columns = {name: np.array(values) for name, values in data.items()}
    try:
        recording = recording_from_columns(columns, DEFAULT_TONGS, path="mem")
    except RecognizeError as error:
        assert "\n" not in str(error) and str(error).startswith("mem: ")
        return
    check_recording_shapes(recording)


def test_errors_carry_the_file_row_and_column_they_are_about(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text(csv_text(rows=good_rows(5) + ["0.5,1,2,3,0,0,0,abc"] + good_rows(6, 6)))
    with pytest.raises(RecognizeError) as caught:
        read_recording(path)
    assert (caught.value.file, caught.value.row, caught.value.key) == (str(path), 6, "qw")
    path.write_text(csv_text(header="t,x,y", rows=["0,1,2"]))
    with pytest.raises(RecognizeError) as caught:
        read_recording(path)
    assert caught.value.file == str(path) and caught.value.row is None


@pytest.mark.parametrize("path, message", [
    ("", "empty path: name a recording file"),
    (np.array([1.0]), "expected the path of a recording file, got ndarray"),
    (5, "expected the path of a recording file, got int"),
])
def test_a_path_that_is_no_path_says_so(path, message):
    with pytest.raises(RecognizeError, match=message):
        read_recording(path)
