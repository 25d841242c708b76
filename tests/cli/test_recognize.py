"""``slipkit recognize`` as a user runs it: summaries, JSON Lines, batches
with bad inputs, output files, and one-line errors with exit status 2."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate, write_demonstration
from slipkit.cli import main


@pytest.fixture(scope="module")
def door_csv(tmp_path_factory):
    folder = tmp_path_factory.mktemp("recordings")
    demo = simulate(random_scenario("axial", "slip", np.random.default_rng(7)), seed=7)
    csv_path, _, _ = write_demonstration(demo, folder / "door.csv")
    return csv_path


def test_summary_names_model_parameters_and_evidence(door_csv, capsys):
    assert main(["recognize", str(door_csv)]) == 0
    text = capsys.readouterr().out
    assert f"{door_csv}: axial / slip" in text
    for piece in ("hinge axis", "slip axis", "P combined", "E_r>r_SE", "mu_k"):
        assert piece in text


def test_json_lines_batch_goes_on_past_bad_recordings(door_csv, tmp_path, capsys):
    broken = tmp_path / "broken.csv"
    broken.write_text("t,x,y,z\n0,1,2\n")
    missing = tmp_path / "missing.csv"
    status = main(["recognize", "--json", str(broken), str(door_csv), str(missing)])
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert status == 2
    assert [line["file"] for line in lines] == [str(broken), str(door_csv), str(missing)]
    assert "error" in lines[0] and "broken.csv" in lines[0]["error"]
    assert "error" in lines[2] and "missing.csv" in lines[2]["error"]
    good = lines[1]
    assert (good["base"], good["interaction"]) == ("axial", "slip")
    assert set(good["probabilities"]) == {"rigid", "slip", "free"}
    assert {"axis", "center", "radius", "slip_axis"} <= set(good["parameters"])


def test_output_file_holds_the_contract_result(door_csv, tmp_path):
    out = tmp_path / "result.json"
    assert main(["recognize", str(door_csv), "-o", str(out)]) == 0
    result = json.loads(out.read_text())
    assert {"base", "interaction", "parameters", "probabilities"} <= set(result)
    assert sum(result["probabilities"].values()) == pytest.approx(1.0)


def test_bad_setting_is_one_line_and_status_2(door_csv):
    completed = subprocess.run([sys.executable, "-m", "slipkit.cli", "recognize", str(door_csv),
                                "--set", "no_such_setting=3"], capture_output=True, text=True)
    assert completed.returncode == 2
    assert completed.stderr.count("\n") == 1 and "no_such_setting" in completed.stderr
    assert "Traceback" not in completed.stderr


def test_unreadable_recording_has_no_traceback(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,y,z\n0,0,0,0\n0.1,abc,0,0\n")
    completed = subprocess.run([sys.executable, "-m", "slipkit.cli", "recognize", str(bad)],
                               capture_output=True, text=True)
    assert completed.returncode == 2
    assert "Traceback" not in completed.stderr
    assert "bad.csv" in completed.stderr and "row" in completed.stderr


def test_summary_prints_the_engaged_part_and_the_confidence(door_csv, capsys):
    assert main(["recognize", str(door_csv)]) == 0
    text = capsys.readouterr().out
    assert "engaged: " in text and "(from the grip force)" in text
    assert "confidence: " in text and "P(right)" in text and "base runner-up" in text and "interaction runner-up" in text


def test_engaged_interval_given_by_hand(door_csv, tmp_path, capsys):
    out = tmp_path / "door.result.json"
    assert main(["recognize", str(door_csv), "--engaged", "1.0", "3.5", "-o", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["engaged"] == {"t_start": 1.0, "t_end": 3.5, "method": "given"}
    t = np.asarray(result["demonstration"]["t"])
    assert t.min() >= 1.0 and t.max() <= 3.5
    assert "1.00 to 3.50 s (as given)" in capsys.readouterr().out


def test_engaged_interval_outside_the_recording_is_one_line_and_status_2(door_csv, capsys):
    assert main(["recognize", str(door_csv), "--engaged", "50", "60"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "door.csv" in err[0] and "--engaged 50.0 60.0" in err[0]


@pytest.mark.parametrize("start, end, message", [
    ("0", "inf", "--engaged 0 inf: START and END must be finite times (s)"),
    ("nan", "1", "--engaged nan 1: START and END must be finite times (s)"),
    ("3", "2", "--engaged: START must be less than END, got 3.0 and 2.0"),
])
def test_an_engaged_interval_that_is_no_interval_is_refused_once(door_csv, capsys, start, end, message):
    """Issue 19 (smaller): "0 inf" was called START not less than END; once, not per file."""
    assert main(["recognize", str(door_csv), str(door_csv), "--engaged", start, end]) == 2
    assert capsys.readouterr().err == f"slipkit recognize: error: {message}\n"


def _with_blank_rows(source, target, columns, every):
    lines = source.read_text().splitlines()
    header = lines[0].split(",")
    indices = [header.index(column) for column in columns]
    for row in range(1, len(lines), every):
        fields = lines[row].split(",")
        for index in indices:
            fields[index] = ""
        lines[row] = ",".join(fields)
    target.write_text("\n".join(lines) + "\n")
    return target


def test_a_batch_with_regular_gaps_answers_every_file(door_csv, tmp_path, capsys):
    """Gaps on the evaluation grid (every 10th position at 200 Hz) and dense ones
    (every 2nd quaternion) used to crash the batch at the first of them."""
    x10 = _with_blank_rows(door_csv, tmp_path / "x10.csv", ("x", "y", "z"), 10)
    q2 = _with_blank_rows(door_csv, tmp_path / "q2.csv", ("qx", "qy", "qz", "qw"), 2)
    assert main(["recognize", "--json", str(x10), str(q2), str(door_csv)]) == 0
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [(line["file"], line["base"], line["interaction"]) for line in lines] == [
        (str(x10), "axial", "slip"), (str(q2), "axial", "slip"), (str(door_csv), "axial", "slip")]


def test_an_unexpected_error_becomes_that_files_line(door_csv, tmp_path, capsys, monkeypatch):
    import recognize.recognizer as recognizer

    real = recognizer.recognize

    def fails_on_the_second(recording, settings=None, engaged=None):
        if recording.path.endswith("second.csv"):
            raise IndexError("index -1 is out of bounds")
        return real(recording, settings, engaged)

    monkeypatch.setattr(recognizer, "recognize", fails_on_the_second)
    second = tmp_path / "second.csv"
    second.write_text(door_csv.read_text())
    assert main(["recognize", "--json", str(door_csv), str(second), str(door_csv)]) == 2
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert len(lines) == 3 and lines[0]["base"] == lines[2]["base"] == "axial"
    assert lines[1] == {"file": str(second), "error": f"{second}: unexpected IndexError in recognition: index -1 "
                        "is out of bounds (a bug in slipkit: please report it with this recording)"}


@pytest.mark.parametrize("layout, message", [
    ("file", "-o {out}: is not a folder: with several recordings -o names the folder"),
    ("one stem", "{d1} and {d2} would both write {out}/door.result.json: rename one"),
])
def test_several_outputs_never_replace_each_other(door_csv, tmp_path, capsys, layout, message):
    out = tmp_path / "out"
    d1, d2 = tmp_path / "d1" / "door.csv", tmp_path / "d2" / "door.csv"
    for path in (d1, d2):
        path.parent.mkdir()
        path.write_text(door_csv.read_text())
    if layout == "file":
        out.write_text("keep me")
        inputs = [door_csv, d1.with_name("other.csv")]
        inputs[1].write_text(door_csv.read_text())
    else:
        inputs = [d1, d2]
    assert main(["recognize", *map(str, inputs), "-o", str(out)]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("slipkit recognize: error: " + message.format(out=out, d1=d1, d2=d2))
    assert "\n" not in error
    assert (out.read_text() == "keep me") if layout == "file" else not out.exists()


def test_an_empty_output_path_is_an_error(door_csv, capsys):
    assert main(["recognize", str(door_csv), "-o", ""]) == 2
    assert capsys.readouterr().err.strip() == "slipkit recognize: error: -o: empty path"


@pytest.mark.parametrize("assignments, message", [
    (["mu_k=0"], "setting 'mu_k': must be a finite number in (0, 10], got 0.0"),
    (["mu_k=inf"], "setting 'mu_k': must be a finite number in (0, 10], got inf"),
    (["arc_test_alpha=1"], "setting 'arc_test_alpha': must be a finite number in (0, 0.5], got 1.0"),
    (["prior_rigid=0", "prior_slip=0", "prior_free=0"], "at least one must be positive"),
    (["orientation_sigmas=0", "orientation_tolerance_deg=0", "orientation_tolerance_fraction=0"],
     "all zero make the orientation error level zero"),
    (["irls_iterations=2.5"], "setting 'irls_iterations': not a whole number: '2.5'"),
])
def test_settings_that_leave_nothing_to_decide_are_refused(door_csv, capsys, assignments, message):
    args = [part for item in assignments for part in ("--set", item)]
    assert main(["recognize", str(door_csv), *args]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("slipkit recognize: error: ") and message in error and "\n" not in error


def test_coordinates_in_the_wrong_unit_are_refused(door_csv, tmp_path, capsys):
    lines = door_csv.read_text().splitlines()
    header = lines[0].split(",")
    scaled = [lines[0]]
    for line in lines[1:]:
        fields = line.split(",")
        for column in ("x", "y", "z"):
            index = header.index(column)
            fields[index] = repr(float(fields[index]) * 1e9) if fields[index] else ""
        scaled.append(",".join(fields))
    big = tmp_path / "big.csv"
    big.write_text("\n".join(scaled) + "\n")
    assert main(["recognize", str(big)]) == 2
    assert "m is farther than 1000 m from the origin" in capsys.readouterr().err


@pytest.mark.parametrize("flag", ["-o", "--plot"])
@pytest.mark.parametrize("target, message", [
    ("/dev/null", "/dev/null: cannot write: is a device, not a regular file"),
    ("FIFO", "cannot write: is a FIFO, not a regular file"),
    ("FOLDER", "cannot write: is a folder"),
    ("MISSING/x", "cannot write: no folder"),
])
def test_outputs_are_checked_before_recognition(door_csv, tmp_path, capsys, monkeypatch, flag, target, message):
    """Issue 19 (6): every output refused in one line before any recording is read."""
    import os

    from recognize.readers import recording

    monkeypatch.setattr(recording, "read_recording", lambda *a, **k: pytest.fail("recognized before checking"))
    if target == "FIFO":
        target = str(tmp_path / "fifo")
        os.mkfifo(target)
    elif target == "FOLDER":
        target = str(tmp_path)
    elif target.startswith("MISSING"):
        target = str(tmp_path / target)
    assert main(["recognize", str(door_csv), flag, target]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert captured.err.startswith("slipkit recognize: error: ") and message in captured.err


def test_up_is_written_only_where_given_and_checked(door_csv, capsys):
    assert main(["recognize", "--json", str(door_csv)]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert "up" not in plain  # the contract's CSV names no frame
    assert main(["recognize", "--json", str(door_csv), "--up", "0", "-2", "0"]) == 0
    given = json.loads(capsys.readouterr().out)
    assert given.pop("up") == [0.0, -2.0, 0.0] and given == plain  # nothing else changes
    for values, message in ((["0", "0", "0"], "--up: is a zero vector"),
                            (["nan", "0", "1"], "--up: expected 3 finite numbers")):
        assert main(["recognize", str(door_csv), "--up", *values]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_a_camera_frame_bag_plans_a_base_standing_upright(tmp_path, capsys):
    """The toaster door seen from a camera (REP-103 optical frame: y down): the bag's frame
    gives the result up = -y, and the planned base stands on that floor (its z along up)."""
    import pinocchio as pin
    from bags import LEFT_TOPIC, POSE_TOPIC, RIGHT_TOPIC, write_recording_bag

    from recognize.simulation.scenario import toaster_door_slip

    demo = simulate(toaster_door_slip(), seed=0)
    R = pin.utils.rotate("x", math.pi / 2)  # camera = R world: the world's z is the camera's -y
    columns = dict(demo.columns)
    position = R @ np.array([columns["x"], columns["y"], columns["z"]])
    columns["x"], columns["y"], columns["z"] = position
    quaternion = np.array([columns[name] for name in ("qx", "qy", "qz", "qw")]).T
    turned = (Rotation.from_matrix(R) * Rotation.from_quat(quaternion)).as_quat().T
    columns.update(zip(("qx", "qy", "qz", "qw"), turned))
    bag = write_recording_bag(tmp_path / "toaster.bag", "ros1", columns, pose_frame="camera_color_optical_frame")
    (tmp_path / "toaster.tongs.json").write_text(json.dumps(demo.geometry))
    result_path, trajectory_path = tmp_path / "toaster.result.json", tmp_path / "toaster.slip.json"
    flags = ["--pose-topic", POSE_TOPIC, "--left-wrench", LEFT_TOPIC, "--right-wrench", RIGHT_TOPIC]
    assert main(["recognize", str(bag), *flags, "-o", str(result_path)]) == 0
    result = json.loads(result_path.read_text())
    assert result["up"] == [0.0, -1.0, 0.0] and (result["base"], result["interaction"]) == ("axial", "slip")
    # The hinge is horizontal in the world: perpendicular to up in the camera's frame too.
    assert abs(np.asarray(result["parameters"]["axis"]) @ [0.0, -1.0, 0.0]) < 0.05
    # --up replaces what the bag's frame says.
    capsys.readouterr()
    assert main(["recognize", str(bag), *flags, "--json", "--up", "0", "-1", "0.2"]) == 0
    assert json.loads(capsys.readouterr().out)["up"] == [0.0, -1.0, 0.2]
    main(["plan", str(result_path), "--strategy", "slip", "-o", str(trajectory_path)])
    capsys.readouterr()
    placement = json.loads(trajectory_path.read_text())["base_placement"]
    world_R_base = Rotation.from_quat(placement["quaternion"]).as_matrix()
    assert world_R_base[:, 2] == pytest.approx([0.0, -1.0, 0.0], abs=1e-9)


@pytest.mark.parametrize("answer", [
    {"file": "a.csv", "base": "axial", "values": [0.1, 2.0, -3e-12], "nested": {"k": (1, 2)}},
    {"file": "a.csv", "missing": float("nan"), "infinite": [1.0, float("inf")]},
    {"file": "a.csv", "array": np.arange(3.0), "scalar": np.float64(0.25), "count": np.int64(4)},
])
def test_a_json_line_is_the_json_of_the_answer_made_json_ready(answer):
    """The straight path and the one through json_ready write the same text."""
    from slipkit.cli.recognize import _json_line
    from slipkit.core.files import json_ready

    line = _json_line(answer)
    assert line == json.dumps(json_ready(answer), allow_nan=False)
    assert "\n" not in line and json.loads(line)["file"] == "a.csv"
