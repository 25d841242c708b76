"""ROS bags (ROS 1, ROS 2 sqlite3, MCAP) written with rosbags' writers, read back as recordings:
the same columns and the same recognition as the CSV of the same recording, wrenches on the
pose clock with gaps left missing, and one-line errors for every bad bag."""

import dataclasses
import json

import numpy as np
import pytest
from bags import EPOCH_NS, FORMATS, LEFT_TOPIC, NET_TOPIC, POSE_TOPIC, RIGHT_TOPIC, BagWriter, bag_path, stamps_ns, write_recording_bag
from bags import POSE_COLUMNS as POSE_COLUMNS_

from recognize.exceptions import RecognizeError
from recognize.readers.csv_text import parse_csv_columns
from recognize.readers.recording import read_recording
from recognize.readers.rosbag import BagTopics, bag_columns, is_bag, read_bag, resample_onto_clock
from recognize.recognizer import recognize
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate, write_demonstration

PADS = BagTopics(POSE_TOPIC, left_wrench=LEFT_TOPIC, right_wrench=RIGHT_TOPIC)


@pytest.fixture(scope="module")
def door(tmp_path_factory):
    """A simulated door opened with slip, as CSV (with its tongs file) and as three bags of the
    CSV's values."""
    folder = tmp_path_factory.mktemp("door")
    demo = simulate(random_scenario("axial", "slip", np.random.default_rng(3)), seed=3)
    csv_path, tongs_path, _ = write_demonstration(demo, folder / "door.csv")
    columns, _ = parse_csv_columns(csv_path.read_text(), str(csv_path))
    bags = {kind: write_recording_bag(bag_path(folder, kind), kind, columns) for kind in FORMATS}
    return columns, csv_path, tongs_path, bags


@pytest.mark.parametrize("kind", FORMATS)
def test_bag_columns_are_the_recording_columns(door, kind):
    csv_columns, _, _, bags = door
    columns = bag_columns(bags[kind], PADS)
    assert set(columns) == set(csv_columns)
    for name, values in csv_columns.items():
        np.testing.assert_array_equal(columns[name], values, err_msg=name)


def test_mcap_file_alone_reads_like_its_folder(door):
    bags = door[3]
    (mcap_file,) = bags["mcap"].glob("*.mcap")
    assert is_bag(mcap_file) and is_bag(bags["mcap"]) and is_bag(bags["ros1"])
    for name, values in bag_columns(bags["mcap"], PADS).items():
        np.testing.assert_array_equal(bag_columns(mcap_file, PADS)[name], values)


@pytest.mark.parametrize("kind", ("ros1", "sqlite3"))
def test_bag_recognized_like_the_csv(door, kind):
    _, csv_path, tongs_path, bags = door
    from_csv = recognize(read_recording(csv_path)).result.to_dict()
    from_bag = recognize(read_bag(bags[kind], PADS, tongs=tongs_path)).result.to_dict()
    assert (from_bag["base"], from_bag["interaction"]) == ("axial", "slip")
    # The bag's poses are in frame 'world' (z up, REP-105), which the CSV cannot say.
    assert from_bag.pop("up") == [0.0, 0.0, 1.0] and "up" not in from_csv
    assert json.dumps(from_bag, sort_keys=True) == json.dumps(from_csv, sort_keys=True)


def test_dropouts_are_missing_rows_and_missing_wrenches(tmp_path):
    scenario = dataclasses.replace(random_scenario("prismatic", "rigid", np.random.default_rng(5)),
                                   dropout_fraction=0.08)
    demo = simulate(scenario, seed=5)
    bag = write_recording_bag(tmp_path / "drawer.bag", "ros1", demo.columns)
    columns = bag_columns(bag, PADS)
    pose_rows = np.isfinite(demo.columns["qw"]) & np.isfinite(demo.columns["x"])
    wrench_rows = np.isfinite(demo.columns["left_fx"])
    assert (~pose_rows).sum() > 10 and (~wrench_rows[pose_rows]).sum() > 10
    # One row per pose message; t from the first pose stamp.
    t = demo.columns["t"]
    np.testing.assert_allclose(columns["t"], t[pose_rows] - t[pose_rows][0], rtol=0, atol=1e-12)
    # A pose inside a wrench dropout has its wrench missing, never filled in.
    np.testing.assert_array_equal(np.isfinite(columns["left_fx"]), wrench_rows[pose_rows])
    kept = wrench_rows[pose_rows]
    np.testing.assert_array_equal(columns["right_mz"][kept], demo.columns["right_mz"][pose_rows & wrench_rows])


def test_a_first_stamp_left_unset_is_refused_in_one_line(door, tmp_path):
    """Issue 19 (3): stamp 0, then epoch stamps: a gap of decades, refused by its row."""
    columns = {name: values.copy() for name, values in door[0].items()}
    columns["t"][0] = -EPOCH_NS / 1e9
    bag = write_recording_bag(tmp_path / "unset.bag", "ros1", columns)
    assert stamps_ns(columns["t"])[0] < 1e9  # within a second of the epoch's start: unset
    with pytest.raises(RecognizeError) as caught:
        read_bag(bag, PADS)
    message = str(caught.value)
    assert "\n" not in message and message.startswith(f"{bag}: row 2: t = ") and "at most 60 s between rows" in message


def _bag_with_left_pad(path, columns, shift_s: float, nan: bool):
    """A bag of ``columns`` whose left pad's stamps are ``shift_s`` late, or all NaN."""
    stamps = stamps_ns(columns["t"])
    with BagWriter(path, "ros1") as bag:
        for stamp, row in zip(stamps, np.column_stack([columns[c] for c in POSE_COLUMNS_])):
            if np.isfinite(row).all():
                bag.write(POSE_TOPIC, bag.pose_stamped(stamp, row), stamp)
        for topic, side in ((LEFT_TOPIC, "left_"), (RIGHT_TOPIC, "right_")):
            wrench = np.nan_to_num(np.column_stack([columns[f"{side}{k}{a}"] for k in "fm" for a in "xyz"]))
            left = topic == LEFT_TOPIC
            for stamp, row in zip(stamps_ns(columns["t"] + shift_s) if left else stamps, wrench):
                bag.write(topic, bag.wrench_stamped(stamp, np.full(6, np.nan) if left and nan else row), stamp)
    return path


def test_a_wrench_clock_shifted_or_all_nan_is_refused_naming_the_topic(door, tmp_path):
    """Issue 19 (smaller): a 4 s shift was accepted (and the door came out prismatic), and
    all-NaN wrenches were called "different clocks?"."""
    columns = door[0]
    span = columns["t"][-1] - columns["t"][0]
    shifted = _bag_with_left_pad(tmp_path / "shifted.bag", columns, 4.0, nan=False)
    with pytest.raises(RecognizeError) as caught:
        bag_columns(shifted, PADS)
    covered = round(100 * (span - 4.0) / span)
    assert str(caught.value).startswith(f"{shifted}: topic '{LEFT_TOPIC}': the wrenches cover only {covered}% of "
                                        "the poses' time (pose stamps ")
    assert "clocks shifted? (at least 90% needed)" in str(caught.value)
    blank = _bag_with_left_pad(tmp_path / "blank.bag", columns, 0.0, nan=True)
    with pytest.raises(RecognizeError) as caught:
        bag_columns(blank, PADS)
    assert str(caught.value) == f"{blank}: topic '{LEFT_TOPIC}': every wrench message holds NaN"
    assert np.isfinite(bag_columns(_bag_with_left_pad(tmp_path / "late.bag", columns, 0.3, nan=False), PADS)["left_fx"]).any()


def test_a_tf_frame_under_two_parents_is_refused(tmp_path):
    path = bag_path(tmp_path, "ros1", "parents")
    with BagWriter(path, "ros1") as bag:
        for k in range(12):
            stamp = EPOCH_NS + k * 10_000_000
            tongs = bag.transform_stamped(stamp, [0.1 * k, 0, 0, 0, 0, 0, 1], child="tongs")
            if k % 2:
                tongs.header.frame_id = "camera"
            bag.write("/tf", bag.type("tf2_msgs/msg/TFMessage")(transforms=[tongs]), stamp)
    with pytest.raises(RecognizeError) as caught:
        bag_columns(path, BagTopics("/tf", pose_frame="tongs"))
    assert str(caught.value) == f"{path}: topic '/tf': frame 'tongs' has 2 parents (camera, world); a TF frame has one"


def test_wrench_resampled_onto_pose_clock():
    # A wrench stream at 500 Hz, linear in time, with a dropout; the pose clock at 120 Hz.
    wrench_ns = np.arange(0, 1_000_000_000, 2_000_000, dtype=np.int64)
    wrench_ns = np.delete(wrench_ns, np.arange(200, 206))  # 12 ms without a message
    values = np.column_stack([1.0 + 3.0 * wrench_ns / 1e9, -2.0 * wrench_ns / 1e9])
    clock_ns = np.arange(-20_000_000, 1_050_000_000, 1_000_000_000 // 120, dtype=np.int64)
    out = resample_onto_clock(wrench_ns, values, clock_ns)
    inside = (clock_ns >= wrench_ns[0]) & (clock_ns <= wrench_ns[-1])
    in_gap = (clock_ns > wrench_ns[199]) & (clock_ns < wrench_ns[200])
    assert in_gap.sum() >= 1 and (~inside).sum() >= 4
    expected = np.column_stack([1.0 + 3.0 * clock_ns / 1e9, -2.0 * clock_ns / 1e9])
    ok = inside & ~in_gap
    np.testing.assert_allclose(out[ok], expected[ok], rtol=0, atol=1e-12)
    assert np.isnan(out[~ok]).all()
    # At a stamp of its own the stream gives that sample exactly, even beside a gap.
    edge = resample_onto_clock(wrench_ns, values, wrench_ns[[0, 199, 200, -1]])
    np.testing.assert_array_equal(edge, values[[0, 199, 200, -1]])


def test_stamps_not_log_order_and_net_wrench_topic(tmp_path):
    demo = simulate(dataclasses.replace(random_scenario("planar", "free", np.random.default_rng(2)),
                                        columns="net_wrench"), seed=2)
    t = demo.columns["t"]
    stamps = stamps_ns(t)
    order = np.random.default_rng(0).permutation(len(t))  # logged out of stamp order
    path = tmp_path / "wipe_mcap"
    with BagWriter(path, "mcap") as bag:
        for i in order:
            row = [demo.columns[c][i] for c in ("x", "y", "z", "qx", "qy", "qz", "qw")]
            bag.write(POSE_TOPIC, bag.transform_stamped(stamps[i], row), EPOCH_NS + 10**9 * int(i % 7))
            wrench = [demo.columns[c][i] for c in ("fx", "fy", "fz", "mx", "my", "mz")]
            bag.write(NET_TOPIC, bag.wrench_stamped(stamps[i], wrench, "world"), EPOCH_NS)
    columns = bag_columns(path, BagTopics(POSE_TOPIC, wrench=NET_TOPIC))
    assert "left_fx" not in columns
    for name in ("t", "x", "qw", "fx", "mz"):
        np.testing.assert_array_equal(columns[name], demo.columns[name], err_msg=name)


@pytest.mark.parametrize("kind", ("ros1", "sqlite3"))
def test_tf_topic_picks_the_tongs_frame(tmp_path, kind):
    path = bag_path(tmp_path, kind, "tf")
    tf_type = "tf2_msgs/msg/TFMessage"
    with BagWriter(path, kind) as bag:
        for k in range(12):
            stamp = EPOCH_NS + k * 10_000_000
            tongs = bag.transform_stamped(stamp, [0.1 * k, 0, 0, 0, 0, 0, 1], child="tongs")
            camera = bag.transform_stamped(stamp, [5, 5, 5, 0, 0, 0, 1], child="camera")
            bag.write("/tf", bag.type(tf_type)(transforms=[camera, tongs]), stamp)
    with pytest.raises(RecognizeError, match=rf"{path.name}: topic '/tf' carries frames camera, tongs: .*--pose-frame"):
        bag_columns(path, BagTopics("/tf"))
    with pytest.raises(RecognizeError, match=r"no transform to frame 'gripper' \(frames: camera, tongs\)"):
        bag_columns(path, BagTopics("/tf", pose_frame="gripper"))
    columns = bag_columns(path, BagTopics("/tf", pose_frame="tongs"))
    np.testing.assert_allclose(columns["x"], 0.1 * np.arange(12))
    np.testing.assert_allclose(columns["t"], 0.01 * np.arange(12), atol=1e-15)


@pytest.mark.parametrize("frame, up", [("camera_color_optical_frame", [0.0, -1.0, 0.0]),
                                       ("/robot1/odom", [0.0, 0.0, 1.0]), ("map", [0.0, 0.0, 1.0]),
                                       ("base_link", [0.0, 0.0, 1.0]), ("mocap", None), ("", None)])
def test_the_poses_frame_says_which_way_is_up(door, tmp_path, frame, up):
    columns, _, tongs_path, _ = door
    for pose_type in ("PoseStamped", "TransformStamped"):
        path = write_recording_bag(bag_path(tmp_path, "sqlite3", pose_type), "sqlite3", columns, pose_type, frame)
        recording = read_bag(path, PADS, tongs=tongs_path)
        assert (None if recording.up is None else recording.up.tolist()) == up
        assert any(frame in note for note in recording.notes) == (up is not None)
        result = recognize(recording).result
        assert result.to_dict().get("up") == up


def test_a_tf_parent_frame_says_which_way_is_up(tmp_path):
    path = bag_path(tmp_path, "ros1", "tf")
    with BagWriter(path, "ros1") as bag:
        for k in range(12):
            stamp = EPOCH_NS + k * 10_000_000
            tongs = bag.transform_stamped(stamp, [0.1 * k, 0, 0, 0, 0, 0, 1], child="tongs",
                                          frame="head_camera_optical")
            other = bag.transform_stamped(stamp, [5, 5, 5, 0, 0, 0, 1], child="table", frame="map")
            bag.write("/tf", bag.type("tf2_msgs/msg/TFMessage")(transforms=[other, tongs]), stamp)
    assert read_bag(path, BagTopics("/tf", pose_frame="tongs")).up.tolist() == [0.0, -1.0, 0.0]
    assert read_bag(path, BagTopics("/tf", pose_frame="table")).up.tolist() == [0.0, 0.0, 1.0]


def _one_line(error) -> str:
    text = str(error.value)
    assert "\n" not in text
    return text


def test_missing_topic_and_wrong_type_name_file_and_topic(door):
    bag = door[3]["sqlite3"]
    with pytest.raises(RecognizeError) as error:
        bag_columns(bag, BagTopics("/mocap/tongs", left_wrench=LEFT_TOPIC, right_wrench=RIGHT_TOPIC))
    text = _one_line(error)
    assert (error.value.file, error.value.key) == (str(bag), "/mocap/tongs")
    assert text.startswith(f"{bag}: no topic '/mocap/tongs'") and f"{POSE_TOPIC} (geometry_msgs/msg/PoseStamped)" in text
    with pytest.raises(RecognizeError) as error:
        bag_columns(bag, BagTopics(LEFT_TOPIC))
    assert _one_line(error) == (f"{bag}: topic '{LEFT_TOPIC}' has message type geometry_msgs/msg/WrenchStamped, "
                                "expected geometry_msgs/msg/PoseStamped or geometry_msgs/msg/TransformStamped "
                                "or tf2_msgs/msg/TFMessage")


def test_wrench_topic_of_the_wrong_type(tmp_path):
    path = tmp_path / "two_poses.bag"
    with BagWriter(path, "ros1") as bag:
        for k in range(12):
            for topic in (POSE_TOPIC, "/camera/pose"):
                bag.write(topic, bag.pose_stamped(EPOCH_NS + k, [k, 0, 0, 0, 0, 0, 1]), EPOCH_NS + k)
    with pytest.raises(RecognizeError) as error:
        bag_columns(path, BagTopics(POSE_TOPIC, wrench="/camera/pose"))
    assert _one_line(error) == (f"{path}: topic '/camera/pose' has message type geometry_msgs/msg/PoseStamped, "
                                "expected geometry_msgs/msg/WrenchStamped")


def test_bags_that_are_not_regular_files_are_refused_unread(tmp_path):
    """Issue 19 (4): a FIFO bag hung, a link to /dev/urandom filled memory."""
    import os

    fifo, noise, folder = tmp_path / "fifo.bag", tmp_path / "noise.mcap", tmp_path / "ros2_bag"
    os.mkfifo(fifo)
    noise.symlink_to("/dev/urandom")
    folder.mkdir()
    os.mkfifo(folder / "metadata.yaml")
    for path, culprit, kind in ((fifo, fifo, "a FIFO"), (noise, noise, "a device"),
                                (folder, folder / "metadata.yaml", "a FIFO")):
        with pytest.raises(RecognizeError) as caught:
            read_bag(path, PADS)
        assert str(caught.value) == f"{culprit}: is {kind}, not a bag file"


@pytest.mark.parametrize("kind", FORMATS)
def test_empty_bag_and_empty_topic(tmp_path, kind):
    with BagWriter(bag_path(tmp_path, kind), kind) as bag:
        bag.connect(POSE_TOPIC, "geometry_msgs/msg/PoseStamped")
    with pytest.raises(RecognizeError) as error:
        bag_columns(bag.path, BagTopics(POSE_TOPIC))
    assert _one_line(error) == f"{bag.path}: topic '{POSE_TOPIC}' has no pose messages"


@pytest.mark.parametrize("kind", FORMATS)
@pytest.mark.parametrize("fraction", (0.0, 0.6))
def test_truncated_bag_is_one_line(door, tmp_path, kind, fraction):
    source = door[3][kind]
    if kind != "ros1":
        (source,) = source.glob("*.mcap" if kind == "mcap" else "*.db3")
    damaged = tmp_path / f"cut{source.suffix}"
    data = source.read_bytes()
    damaged.write_bytes(data[:int(fraction * len(data))])
    with pytest.raises(RecognizeError) as error:
        bag_columns(damaged, PADS)
    assert _one_line(error).startswith(f"{damaged}: cannot read the bag")


def test_not_a_bag_and_no_such_bag(tmp_path):
    text = tmp_path / "notes.bag"
    text.write_text("not a bag\n")
    with pytest.raises(RecognizeError, match=r"notes.bag: cannot read the bag .*magic"):
        bag_columns(text, PADS)
    with pytest.raises(RecognizeError, match=r"gone.bag: cannot read: no such bag"):
        bag_columns(tmp_path / "gone.bag", PADS)
    (tmp_path / "recordings").mkdir()
    with pytest.raises(RecognizeError, match=r"recordings: cannot read: not a ROS 2 bag folder \(no metadata.yaml\)"):
        bag_columns(tmp_path / "recordings", PADS)


def test_repeated_stamps_are_refused(tmp_path):
    path = tmp_path / "unset.bag"
    with BagWriter(path, "ros1") as bag:
        for k in range(20):
            bag.write(POSE_TOPIC, bag.pose_stamped(0, [k, 0, 0, 0, 0, 0, 1]), EPOCH_NS + k)
    with pytest.raises(RecognizeError, match=r"unset.bag: topic '/tongs/pose': two messages have the header "
                                             r"stamp 0.000000000 s \(header stamps unset\?\)"):
        bag_columns(path, BagTopics(POSE_TOPIC))


def test_recording_checks_apply_to_bags(tmp_path):
    path = tmp_path / "short.bag"
    with BagWriter(path, "ros1") as bag:
        for k in range(4):
            bag.write(POSE_TOPIC, bag.pose_stamped(EPOCH_NS + k, [k, 0, 0, 0, 0, 0, 1]), EPOCH_NS + k)
    with pytest.raises(RecognizeError, match=r"short.bag: only 4 rows with a complete pose"):
        read_bag(path, BagTopics(POSE_TOPIC))


def test_topic_options_must_fit_together():
    with pytest.raises(RecognizeError, match="--left-wrench and --right-wrench go together"):
        BagTopics(POSE_TOPIC, left_wrench=LEFT_TOPIC)
    with pytest.raises(RecognizeError, match="exclude each other"):
        BagTopics(POSE_TOPIC, left_wrench=LEFT_TOPIC, right_wrench=RIGHT_TOPIC, wrench=NET_TOPIC)
    with pytest.raises(RecognizeError, match="each stream needs a topic of its own"):
        BagTopics(POSE_TOPIC, left_wrench=LEFT_TOPIC, right_wrench=LEFT_TOPIC)


def test_wrench_on_another_clock_is_refused(tmp_path):
    path = tmp_path / "clocks.bag"
    with BagWriter(path, "ros1") as bag:
        for k in range(20):
            stamp = EPOCH_NS + k * 10_000_000
            bag.write(POSE_TOPIC, bag.pose_stamped(stamp, [k, 0, 0, 0, 0, 0, 1]), stamp)
            for topic in (LEFT_TOPIC, RIGHT_TOPIC):  # stamped from the sensor's boot, not the epoch
                bag.write(topic, bag.wrench_stamped(5_000_000_000 + k * 10_000_000, [0, 5, 0, 0, 0, 0]), stamp)
    with pytest.raises(RecognizeError) as error:
        bag_columns(path, PADS)
    assert _one_line(error).startswith(f"{path}: topic '{LEFT_TOPIC}': no wrench sample falls among the pose "
                                       "messages (pose stamps 1765850000.123456789 to 1765850000.313456789 s, "
                                       "wrench 5.000000000 to 5.190000000 s: different clocks?)")
    assert error.value.key == LEFT_TOPIC
