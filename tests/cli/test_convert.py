"""``slipkit convert``: a bag becomes the contract CSV whose recognition is the bag's, with
its tongs file beside it; bad bags are refused in one line and the others still converted."""

import json

import numpy as np
import pytest
from bags import LEFT_TOPIC, POSE_TOPIC, RIGHT_TOPIC, bag_path, write_recording_bag

from recognize.readers.csv_text import parse_csv_columns
from recognize.readers.recording import read_recording
from recognize.readers.rosbag import BagTopics, bag_columns
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate, write_demonstration
from slipkit.cli import main

BAG_FLAGS = ["--pose-topic", POSE_TOPIC, "--left-wrench", LEFT_TOPIC, "--right-wrench", RIGHT_TOPIC]


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    """A drawer pulled with slip: its tongs file, and an MCAP bag of its CSV's values."""
    folder = tmp_path_factory.mktemp("drawer")
    demo = simulate(random_scenario("prismatic", "slip", np.random.default_rng(4)), seed=4)
    csv_path, tongs_path, _ = write_demonstration(demo, folder / "drawer.csv")
    columns, _ = parse_csv_columns(csv_path.read_text(), "drawer.csv")
    return write_recording_bag(bag_path(folder, "mcap", "drawer"), "mcap", columns), tongs_path


def test_converted_csv_holds_the_bag_and_recognizes_like_it(bag, tmp_path, capsys):
    bag_folder, tongs = bag
    out = tmp_path / "drawer.csv"
    assert main(["convert", str(bag_folder), "-o", str(out), "--tongs", str(tongs), *BAG_FLAGS]) == 0
    # The bag's poses are in frame 'world' (z up), which the CSV cannot carry: the user is told.
    assert capsys.readouterr().err.strip() == (f"slipkit convert: note: {bag_folder}: the poses' frame 'world' has "
                                               f"up 0 0 1; {out} cannot say it: recognize it with --up 0 0 1")
    assert (tmp_path / "drawer.tongs.json").read_text() == tongs.read_text()
    header = out.read_text().splitlines()[0]
    assert header == "t,x,y,z,qx,qy,qz,qw," + ",".join(
        f"{side}_{kind}{axis}" for side in ("left", "right") for kind in "fm" for axis in "xyz")
    columns, _ = parse_csv_columns(out.read_text(), str(out))
    for name, values in bag_columns(bag_folder, BagTopics(POSE_TOPIC, None, LEFT_TOPIC, RIGHT_TOPIC)).items():
        np.testing.assert_array_equal(columns[name], values, err_msg=name)
    assert read_recording(out).geometry_source == "sidecar"
    capsys.readouterr()
    assert main(["recognize", "--json", str(bag_folder), "--tongs", str(tongs), *BAG_FLAGS]) == 0
    from_bag = json.loads(capsys.readouterr().out)
    assert main(["recognize", "--json", str(out)]) == 0
    from_csv = json.loads(capsys.readouterr().out)
    assert from_bag.pop("file") == str(bag_folder) and from_csv.pop("file") == str(out)
    assert (from_bag["base"], from_bag["interaction"]) == ("prismatic", "slip")
    # The bag's poses are in frame 'world' (z up); the contract's CSV names no frame.
    assert from_bag.pop("up") == [0.0, 0.0, 1.0] and "up" not in from_csv
    assert from_bag == from_csv


def test_bad_bags_refused_in_one_line_others_converted(bag, tmp_path, capsys):
    bag_folder, _ = bag
    damaged = tmp_path / "cut.bag"
    damaged.write_bytes(b"#ROSBAG V2.0\n" + bytes(40))
    outputs = tmp_path / "out"
    status = main(["convert", str(damaged), str(bag_folder), str(tmp_path / "nothing.mcap"), "-o", str(outputs),
                   *BAG_FLAGS])
    err = [line for line in capsys.readouterr().err.splitlines() if ": note: " not in line]  # the good bag's up
    assert status == 2
    assert len(err) == 2 and err[0].startswith(f"slipkit convert: error: {damaged}: cannot read the bag")
    assert err[1] == f"slipkit convert: error: {tmp_path / 'nothing.mcap'}: cannot read: no such bag"
    assert sorted(p.name for p in outputs.iterdir()) == ["drawer_mcap.csv"]


def test_wrong_topic_and_missing_pose_topic(bag, tmp_path, capsys):
    bag_folder, _ = bag
    out = tmp_path / "x.csv"
    assert main(["convert", str(bag_folder), "-o", str(out), "--pose-topic", LEFT_TOPIC]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"topic '{LEFT_TOPIC}' has message type geometry_msgs/msg/WrenchStamped" in err
    assert main(["convert", str(bag_folder), "-o", str(out)]) == 2
    assert "convert needs --pose-topic" in capsys.readouterr().err
    assert main(["convert", str(bag_folder), "-o", str(out), "--wrench", LEFT_TOPIC]) == 2
    assert "--wrench needs --pose-topic" in capsys.readouterr().err
    assert not out.exists()


def test_two_bags_of_one_stem_are_refused_before_writing(bag, tmp_path, capsys):
    bag_folder, _ = bag
    other = tmp_path / "elsewhere" / bag_folder.name
    other.parent.mkdir()
    other.symlink_to(bag_folder, target_is_directory=True)
    outputs = tmp_path / "out"
    assert main(["convert", str(bag_folder), str(other), "-o", str(outputs), *BAG_FLAGS]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{bag_folder} and {other} would both write" in err
    assert not outputs.exists()


def test_the_tongs_file_beside_the_csv_is_always_its_own(bag, tmp_path, capsys):
    """Issue 19 (1): a second conversion to the same CSV with the built-in geometry removes
    the first run's tongs file, so the CSV recognizes as its bag does."""
    bag_folder, tongs = bag
    long_tongs = json.loads(tongs.read_text())
    for part in (long_tongs, long_tongs["left"], long_tongs["right"]):  # 5 cm longer arms
        key = "grasp_point" if part is long_tongs else "position"
        part[key][0] += 0.05
    long_file = tmp_path / "long.tongs.json"
    long_file.write_text(json.dumps(long_tongs))
    out = tmp_path / "out.csv"
    beside = tmp_path / "out.tongs.json"
    assert main(["convert", str(bag_folder), "-o", str(out), "--tongs", str(long_file), *BAG_FLAGS]) == 0
    assert json.loads(beside.read_text()) == long_tongs
    assert main(["convert", str(bag_folder), "-o", str(out), *BAG_FLAGS]) == 0
    assert not beside.exists()
    assert read_recording(out).geometry_source == "default"
    capsys.readouterr()
    assert main(["recognize", "--json", str(bag_folder), *BAG_FLAGS]) == 0
    from_bag = json.loads(capsys.readouterr().out)
    assert main(["recognize", "--json", str(out)]) == 0
    from_csv = json.loads(capsys.readouterr().out)
    assert from_bag["parameters"] == from_csv["parameters"]


def test_a_folder_at_the_tongs_path_is_refused_before_the_csv_is_written(bag, tmp_path, capsys):
    bag_folder, tongs = bag
    out = tmp_path / "out.csv"
    (tmp_path / "out.tongs.json").mkdir()
    assert main(["convert", str(bag_folder), "-o", str(out), "--tongs", str(tongs), *BAG_FLAGS]) == 2
    err = capsys.readouterr().err
    assert err == f"slipkit convert: error: {tmp_path / 'out.tongs.json'}: cannot write: is a folder\n"
    assert sorted(path.name for path in tmp_path.iterdir()) == ["out.tongs.json"]


@pytest.mark.parametrize("output, message", [
    ("", "-o: empty path"),
    ("/", "/: cannot write: is a folder"),
    ("/dev/null", "/dev/null: cannot write: is a device, not a regular file"),
    ("MISSING/x.csv", "cannot write: no folder"),
])
def test_outputs_are_checked_before_the_bag_is_read(bag, tmp_path, capsys, monkeypatch, output, message):
    """Issue 19 (6)."""
    from recognize.readers import rosbag

    monkeypatch.setattr(rosbag, "bag_columns_and_frame", lambda *a, **k: pytest.fail("read before checking"))
    output = str(tmp_path / output) if output.startswith("MISSING") else output
    assert main(["convert", str(bag[0]), "-o", output, *BAG_FLAGS]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("slipkit convert: error: ") and message in err
