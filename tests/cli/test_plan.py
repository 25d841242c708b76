"""``slipkit plan`` and ``slipkit compare`` end to end, and their user errors."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
from conftest import PULL_BAR_STANDOFF_M, SLIP_DOOR

from slipkit.cli import main

#: Slip between flat pads opens conftest.SLIP_DOOR (50 deg) when its handle stands on a bar
#: (execute.pull_cone); with a 5 cm standoff the hand across the door's motion meets the leaf.
PULL_BAR = ["--handle-standoff", str(PULL_BAR_STANDOFF_M)]


@pytest.fixture(scope="module")
def door_file(door_result, tmp_path_factory):
    path = tmp_path_factory.mktemp("plan") / "door.json"
    path.write_text(json.dumps(door_result(duration=2.0, **SLIP_DOOR)))
    return path


def test_plan_writes_a_contract_trajectory(door_file, tmp_path, capsys):
    out = tmp_path / "traj.json"
    assert main(["plan", str(door_file), "--robot", "panda", "--strategy", "slip", *PULL_BAR, "-o", str(out)]) == 0
    traj = json.loads(out.read_text())
    for key in ("robot", "urdf", "strategy", "joint_names", "t", "q", "base_placement", "tool",
                "tool_slip_axis", "feasible"):
        assert key in traj
    assert traj["robot"] == "panda" and traj["strategy"] == "slip" and traj["feasible"]
    assert len(traj["q"]) == len(traj["t"]) and len(traj["q"][0]) == len(traj["joint_names"])
    assert "feasible" in capsys.readouterr().out


def test_compare_prints_one_column_per_strategy_and_a_recommendation(door_file, capsys):
    assert main(["compare", str(door_file), *PULL_BAR]) == 0
    text = capsys.readouterr().out
    header = text.splitlines()[0]
    assert "rigid" in header and "slip" in header and "free" in header
    assert "recommended: slip" in text and "hand turn (deg)" in text


def test_range_and_duration_replace_the_demonstration(door_result, door_file, tmp_path):
    out = tmp_path / "traj.json"
    code = main(["plan", str(door_file), "--strategy", "slip", "--range", "0", "45",
                 "--duration", "1.5", *PULL_BAR, "-o", str(out)])
    traj = json.loads(out.read_text())
    assert code == 0 and traj["t"][-1] == pytest.approx(1.5 * traj["time_scale"])
    path = np.asarray(traj["task"]["tool_position_world"])
    center = np.asarray(door_result(**SLIP_DOOR)["parameters"]["center"])
    first, last = path[0] - center, path[-1] - center
    angle = math.degrees(math.acos(first @ last / np.linalg.norm(first) / np.linalg.norm(last)))
    assert angle == pytest.approx(45, abs=1e-6)


@pytest.mark.parametrize("content, args, message", [
    (None, [], "no such result file"),
    ("FIFO", [], "is a FIFO, not a result file"),
    ("ZERO", [], "is a device, not a result file"),
    ("{not json", [], "not valid JSON: line 1"),
    ('{"base": "axial"}\n{"base": "axial"}\n', [], "holds 2 JSON lines"),
    (json.dumps({"base": "axial", "interaction": "slip"}), [], "key 'parameters' is missing"),
    ("DOOR", ["--robot", "kuka"], "unknown robot 'kuka'"),
    ("DOOR", ["--range", "0", "10"], "--range and --duration go together"),
    ("DOOR", ["--range", "0,1", "10", "--duration", "2"], "an axial range is two numbers"),
    ("DOOR", ["--range", "nan", "10", "--duration", "2"], "--range: not a finite number"),
    ("DOOR", ["--range", "zero", "10", "--duration", "2"], "--range: not a number: 'zero'"),
    ("DOOR", ["--base-position", "nan", "0", "0"], "--base-position/--base-yaw: not finite numbers"),
    ("DOOR", ["--base-position", "0.5", "0", "0", "--base-yaw", "nan"], "not finite numbers"),
    ("DOOR", ["--base-position", "1e9", "0", "0"], "--base-position [1000000000.0, 0.0, 0.0]: beyond 1000 m"),
    ("DOOR", ["--base-yaw", "30"], "--base-yaw goes with --base-position"),
    ("DOOR", ["--rate", "1e12"], "rate 1e+12 Hz: expected 1 to 1000 Hz"),
    ("DOOR", ["--rate", "1e-6"], "rate 1e-06 Hz: expected 1 to 1000 Hz"),
    ("DOOR", ["--range", "0", "30", "--duration", "1e9"], "a 1e+09 s motion is longer than the 3600 s"),
    ("DOOR", ["--range", "0", "30", "--duration", "3000", "--rate", "100"], "300000 samples, more than the 200000"),
    ("DOOR", ["--range", "0", "30", "--duration", "1e-9"], "the motion is too fast"),
    ("DOOR", ["--mu", "nan"], "--mu must be positive"),
    (bytes(range(256)) * 8, [], "not UTF-8 text"),
    ("[" * 100000 + "]" * 100000, [], "not usable JSON: nested too deeply"),
    ("RADIUS", None, "key 'parameters.radius': expected a finite number, got None"),
    ("RADIUS", "big", "key 'parameters.radius': expected a finite number, got 'big'"),
    ("RADIUS", [0.5], "key 'parameters.radius': expected a finite number, got [0.5]"),
    ("TIMES", None, "key 'demonstration.t': expected numbers"),
    ("QUATERNION", [0, 0, 0, 0], "key 'demonstration.start_quaternion': is a zero vector"),
    ("QUATERNION", "up", "key 'demonstration.start_quaternion': expected 4 finite numbers, got 'up'"),
    ("HUGE", None, "key 'parameters.center': coordinates beyond 1000 m"),
    ("DOOR", ["--urdf", "arm.urdf"], "--urdf needs --tool-frame"),
    ("DOOR", ["--urdf", "none.urdf", "--tool-frame", "x"], "none.urdf: no such URDF file"),
    ("DOOR", ["--max-acceleration", "1", "2"], "--max-acceleration: give 1 or 7"),
    ("DOOR", ["--max-acceleration", "1e-9"], "--max-acceleration 1e-09: expected 0.001 to 10000 rad/s^2"),
    ("DOOR", ["--leaf-height", "-1"], "--leaf-height must be a non-negative length"),
    ("DOOR", ["--srdf", "x.srdf"], "--srdf goes with --urdf"),
])
def test_user_errors_exit_2_with_one_line_naming_the_fault(door_result, tmp_path, capsys, content, args, message):
    path = tmp_path / "bad.json"
    door = door_result(duration=1.0)
    if content == "RADIUS":
        content, args = json.dumps({**door, "parameters": {**door["parameters"], "radius": args}}), []
    elif content == "TIMES":
        content, args = json.dumps({**door, "demonstration": {**door["demonstration"], "t": [
            str(t) for t in door["demonstration"]["t"]]}}), []
    elif content == "QUATERNION":  # issue 19 (7): a traceback in execute/environment.py
        content, args = json.dumps({**door, "demonstration": {**door["demonstration"], "start_quaternion": args}}), []
    elif content == "HUGE":
        scaled = {**door["parameters"], "center": [1e9 * c for c in door["parameters"]["center"]],
                  "radius": 1e9 * door["parameters"]["radius"]}
        content, args = json.dumps({**door, "parameters": scaled}), []
    elif content == "DOOR":
        content = json.dumps(door)
    elif content in ("FIFO", "ZERO"):  # issue 19 (4): these hung, or filled memory
        if content == "FIFO":
            os.mkfifo(path)
        else:
            path.symlink_to("/dev/zero")
        content = None
    if isinstance(content, bytes):
        path.write_bytes(content)
    elif content is not None:
        path.write_text(content)
    out = tmp_path / "traj.json"
    assert main(["plan", str(path), "--strategy", "slip", "-o", str(out), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1 and err.startswith("slipkit plan: error:")
    assert not out.exists()


def test_infeasible_plan_exits_1_and_still_says_why(door_file, tmp_path, capsys):
    out = tmp_path / "traj.json"
    code = main(["plan", str(door_file), "--strategy", "slip", "--base-position", "4", "0", "0",
                 "-o", str(out)])
    traj = json.loads(out.read_text())
    assert code == 1 and traj["feasible"] is False and "reach" in traj["infeasible"][0]["why"]
    assert "INFEASIBLE" in capsys.readouterr().out


@pytest.mark.parametrize("values, message", [
    (["0.1", "0.2,0.3"], "a planar range is two U,V pairs"),
    (["0.1,0.2,0.9", "0.2,0.3"], "a planar range is two U,V pairs"),
])
def test_planar_range_needs_two_pairs(values, message):
    from execute.exceptions import ExecuteError
    from slipkit.cli.plan import parse_range

    with pytest.raises(ExecuteError, match=message):
        parse_range(values, "planar")
    assert parse_range(["0.1,0.2", "0.3,-0.4"], "planar") == ((0.1, 0.2), (0.3, -0.4))
    assert parse_range(["0", "90"], "axial") == pytest.approx((0.0, math.pi / 2))


def test_plan_warns_in_one_line_on_an_ambiguous_result(door_result, tmp_path, capsys):
    result = door_result(duration=2.0, **SLIP_DOOR)
    result["confidence"] = {"ambiguous": True, "base_runner_up": "prismatic", "interaction_runner_up": "rigid",
                            "base_margin": 0.1, "interaction_margin": 1.5}
    path = tmp_path / "ambiguous.json"
    path.write_text(json.dumps(result))
    assert main(["plan", str(path), "--robot", "panda", "--strategy", "slip", *PULL_BAR]) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert len(warnings) == 1
    assert "ambiguous" in warnings[0] and "over prismatic by a factor 1.3" in warnings[0]
    assert "interaction" not in warnings[0]  # its margin is clear


def test_plan_is_silent_on_a_clear_result(door_file, capsys):
    assert main(["plan", str(door_file), "--robot", "panda", "--strategy", "slip", *PULL_BAR]) == 0
    assert "warning" not in capsys.readouterr().err


def test_an_empty_output_path_is_an_error(door_file, capsys):
    assert main(["plan", str(door_file), "--strategy", "slip", "-o", ""]) == 2
    assert capsys.readouterr().err.strip() == "slipkit plan: error: -o: empty path"


def test_both_writes_the_recognized_strategy_when_none_is_feasible(door_file, tmp_path, capsys):
    out = tmp_path / "traj.json"
    code = main(["plan", str(door_file), "--strategy", "both", "--base-position", "4", "0", "0", "-o", str(out)])
    traj = json.loads(out.read_text())
    assert code == 1 and traj["feasible"] is False and traj["strategy"] == "slip"
    assert "reach" in traj["infeasible"][0]["why"]
    assert "no applicable strategy is feasible" in capsys.readouterr().out


@pytest.mark.parametrize("args, message", [
    (["plan", "r.json", "--strategy", "bogus"], "slipkit plan: error: argument --strategy: invalid choice: 'bogus'"),
    (["plan", "r.json", "--rate", "x"], "slipkit plan: error: argument --rate: invalid float value: 'x'"),
    (["plan"], "slipkit plan: error: the following arguments are required: RESULT.json"),
    (["frobnicate"], "slipkit: error: argument COMMAND: invalid choice: 'frobnicate'"),
])
def test_usage_errors_are_one_line_with_status_2(args, message):
    completed = subprocess.run([sys.executable, "-m", "slipkit.cli", *args], capture_output=True, text=True)
    assert completed.returncode == 2
    assert completed.stderr.startswith(message) and completed.stderr.count("\n") == 1, completed.stderr
    assert completed.stderr.rstrip().endswith("--help)")


def test_a_planar_result_whose_axes_leave_the_plane_is_refused(tmp_path, capsys):
    """The plan used to follow plane_axes 50 mm off the plane its normal gives, and call it feasible."""
    n = 201
    u = np.linspace(0.0, 0.2, n)
    result = {"base": "planar", "interaction": "rigid",
              "parameters": {"normal": [0.0, 0.0, 1.0], "origin": [0.55, 0.0, 0.4],
                             "plane_axes": [[1.0, 0.0, 0.0], [0.0, 0.6, 0.8]]},
              "demonstration": {"t": np.linspace(0, 2, n).tolist(), "coordinate": np.column_stack(
                  [u, 0.3 * u]).tolist()}}
    path, out = tmp_path / "plane.json", tmp_path / "traj.json"
    path.write_text(json.dumps(result))
    assert main(["plan", str(path), "--strategy", "rigid", "-o", str(out)]) == 2
    assert "key 'parameters.plane_axes[1]': is not perpendicular to 'parameters.normal'" in capsys.readouterr().err
    assert not out.exists()
    result["parameters"]["plane_axes"][1] = [0.0, 1.0, 0.0]
    path.write_text(json.dumps(result))
    assert main(["plan", str(path), "--strategy", "rigid", "-o", str(out)]) == 0
    traj = json.loads(out.read_text())
    assert traj["feasible"] and "constraint" not in json.dumps(traj.get("infeasible", []))


def test_ros_moveit_csv_and_bag_exports(door_file, tmp_path):
    from ros_yaml import build
    from ruamel.yaml import YAML

    from execute.ros_messages import typestore

    store = typestore()
    yaml_path, bag = tmp_path / "plan.yaml", tmp_path / "bag"
    assert main(["plan", str(door_file), "--strategy", "both", "-o", str(yaml_path), *PULL_BAR,
                 "--bag", str(bag), "--stamp", "1765850000.5"]) == 0
    # One JointTrajectory per file: the recommended one at -o, each strategy beside it.
    for name in ("plan.yaml", "plan.rigid.yaml", "plan.slip.yaml"):
        message = build(store, "trajectory_msgs/msg/JointTrajectory",
                        YAML(typ="safe").load((tmp_path / name).read_text()))
        assert message.header.frame_id == "panda_link0" and len(message.joint_names) == 7
        assert (message.header.stamp.sec, message.header.stamp.nanosec) == (1765850000, 500_000_000)
        assert list(message.points[0].velocities) == [0.0] * 7   # starts at rest
    assert "slip" in (tmp_path / "plan.slip.yaml").read_text().splitlines()[0]
    assert not (tmp_path / "plan.free.yaml").exists()   # free is n/a for a slip result
    assert all((tmp_path / name / "metadata.yaml").exists() for name in ("bag", "bag.rigid", "bag.slip"))
    moveit = tmp_path / "plan.moveit.yaml"
    assert main(["plan", str(door_file), "--strategy", "slip", "--format", "moveit", *PULL_BAR,
                 "-o", str(moveit)]) == 0
    display = build(store, "moveit_msgs/msg/DisplayTrajectory", YAML(typ="safe").load(moveit.read_text()))
    assert display.model_id == "panda" and len(display.trajectory_start.joint_state.position) == 7
    # -o x.csv without --format is CSV.
    csv_path = tmp_path / "plan.csv"
    assert main(["plan", str(door_file), "--strategy", "slip", *PULL_BAR, "-o", str(csv_path)]) == 0
    header = csv_path.read_text().splitlines()[0].split(",")
    assert header[0] == "t" and "qdd_panda_joint7" in header


@pytest.mark.parametrize("args, message", [
    (["--format", "ros"], "--format ros needs -o FILE"),
    (["-o", "OUT/x.csv", "--format", "json"], "a .csv file holds csv, not --format json"),
    (["-o", "OUT/none/x.json"], "cannot write: no folder"),
    (["--bag", "OUT/taken"], "exists already"),
    (["--strategy", "both", "--bag", "OUT/new", "--stamp", "-1"], "--stamp must be a time"),
])
def test_outputs_are_checked_before_planning(door_file, tmp_path, capsys, args, message):
    (tmp_path / "taken").mkdir()
    args = [a.replace("OUT", str(tmp_path)) for a in args]
    assert main(["plan", str(door_file), "--strategy", "slip", *args]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and message in err  # nothing was planned
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken"]


def test_given_mu_is_labelled_and_a_grip_beyond_the_hand_is_infeasible(door_file, tmp_path):
    out = tmp_path / "traj.json"
    assert main(["plan", str(door_file), "--strategy", "rigid", "--mu", "1e-9", "-o", str(out)]) == 1
    traj = json.loads(out.read_text())
    grip = traj["metrics"]["grip_force_N"]
    assert grip["mu_source"] == "given" and grip["mu"] == 1e-9 and not grip["within_rating"]
    why = " ".join(f["why"] for f in traj["infeasible"])
    assert "more than the gripper's 70 N continuous rating" in why


def test_a_user_urdf_plans_and_no_environment_drops_the_obstacles(door_file, tmp_path):
    from robots.arms import load_arm

    panda = load_arm("panda")
    out = tmp_path / "traj.json"
    args = ["plan", str(door_file), "--strategy", "slip", "--urdf", panda.urdf_path,
            "--tool-frame", "panda_hand_tcp", "--slip-axis", "1", "0", "0",
            "--no-environment", "-o", str(out)]
    for directory in panda.package_dirs:
        args += ["--package-dir", directory]
    assert main(args) == 0
    traj = json.loads(out.read_text())
    assert traj["robot"] == "panda" and traj["urdf"] == panda.urdf_path
    assert traj["tool"]["frame"] == "panda_hand_tcp" and traj["metrics"]["environment"] is None
    assert "defaults" in traj["limits"]["source"]


def test_environment_flags_state_the_settings_defaults():
    from execute.environment import EnvironmentSettings
    from slipkit.cli.plan import ENVIRONMENT_FLAGS

    settings = EnvironmentSettings()
    for _, key, _, default in ENVIRONMENT_FLAGS:
        assert getattr(settings, key) == default


def test_a_user_urdf_finds_its_packages_or_says_where_it_looked(door_file, tmp_path, capsys):
    import shutil

    from robots.arms import load_arm

    panda = load_arm("panda")
    out = tmp_path / "traj.json"
    # No --package-dir: the URDF lies inside its package (example-robot-data's folder).
    args = ["plan", str(door_file), "--strategy", "slip", "--urdf", panda.urdf_path,
            "--tool-frame", "panda_hand_tcp", "--no-environment", "-o", str(out)]
    assert main(args) == 0 and json.loads(out.read_text())["feasible"]
    # Copied out of its package: one line naming --package-dir and where it looked; exit 2.
    alone = tmp_path / "panda.urdf"
    shutil.copy(panda.urdf_path, alone)
    capsys.readouterr()
    args[args.index(panda.urdf_path)] = str(alone)
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--package-dir" in err and "ROS_PACKAGE_PATH" in err


def test_up_stands_the_base_upright_in_a_camera_frame(door_result, tmp_path, capsys):
    import pinocchio as pin

    R = pin.utils.rotate("x", math.pi / 2)   # the camera's y points down: up is -y
    result = door_result(**SLIP_DOOR, duration=3.0)
    result["parameters"] = {k: (R @ np.asarray(v, float)).tolist() if isinstance(v, list) else v
                            for k, v in result["parameters"].items()}
    path, out = tmp_path / "door.json", tmp_path / "traj.json"
    path.write_text(json.dumps(result))
    assert main(["plan", str(path), "--strategy", "slip", "--up", "0", "-2", "0", *PULL_BAR, "-o", str(out)]) == 0
    z = pin.Quaternion(np.array(json.loads(out.read_text())["base_placement"]["quaternion"])).matrix()[:, 2]
    assert z == pytest.approx([0.0, -1.0, 0.0], abs=1e-9)
    # By hand: --base-yaw turns the base about up, not about the camera's z.
    main(["plan", str(path), "--strategy", "slip", "--up", "0", "-1", "0", "--base-position", "0", "0", "0",
          "--base-yaw", "30", "-o", str(out)])
    R_base = pin.Quaternion(np.array(json.loads(out.read_text())["base_placement"]["quaternion"])).matrix()
    assert R_base[:, 2] == pytest.approx([0.0, -1.0, 0.0], abs=1e-9)
    assert R_base[:, 0] @ np.array([1.0, 0, 0]) == pytest.approx(math.cos(math.radians(30)))
    capsys.readouterr()
    assert main(["plan", str(path), "--strategy", "slip", "--up", "0", "0", "0"]) == 2
    assert "zero vector" in capsys.readouterr().err


def _notes(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith("slipkit plan: note:")]


def test_a_bare_flange_with_a_tool_offset_plans_and_says_its_defaults_once(door_file, door_result, tmp_path,
                                                                           check_planned, capsys):
    out = tmp_path / "ur10.json"
    assert main(["plan", str(door_file), "--robot", "ur10", "--strategy", "slip", "--tool-offset", "0", "0", "0.15",
                 *PULL_BAR, "-o", str(out)]) == 0
    traj = json.loads(out.read_text())
    assert traj["tool"]["frame"] == "tool0" and np.allclose(traj["tool"]["position"], [0.0, 0.0, 0.15])
    assert traj["gripper"]["stand_in"] is True and traj["gripper"]["length_m"] == pytest.approx(0.15)
    check_planned(traj, door_result(duration=2.0, **SLIP_DOOR))   # the held point on the door, from the URDF alone
    assert traj["limits"]["source"].startswith("URDF (position, velocity); defaults:")
    notes = _notes(capsys.readouterr().err)
    assert len(notes) == 1 and "no documented limits" in notes[0]
    assert "3 rad/s^2" in notes[0] and "70 N" in notes[0] and "--max-acceleration" in notes[0]


def test_a_bare_flange_without_an_offset_is_told_how_to_give_one(door_file, tmp_path, capsys):
    argv = ["plan", str(door_file), "--robot", "ur10", "--strategy", "slip", "--max-acceleration", "3",
            "--max-grip-force", "70"]
    main(argv)
    notes = _notes(capsys.readouterr().err)
    assert len(notes) == 1 and "origin of tool0" in notes[0] and "--tool-offset X Y Z" in notes[0]


def test_a_tuned_arm_plans_without_notes(door_file, capsys):
    assert main(["plan", str(door_file), "--robot", "panda", "--strategy", "rigid"]) == 0
    assert _notes(capsys.readouterr().err) == []


def test_tool_rpy_alone_is_a_one_line_error(door_file, capsys):
    assert main(["plan", str(door_file), "--tool-rpy", "0", "0", "90"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--tool-rpy goes with --tool-offset" in err


def test_the_summary_line_says_what_its_figures_are(door_file, capsys):
    assert main(["plan", str(door_file), "--robot", "panda", "--strategy", "rigid"]) == 0
    line = capsys.readouterr().out.strip()
    assert line.startswith("rigid on panda: feasible;") and "time scale" not in line
    assert "at the demonstrated pace" in line or "times the demonstrated time" in line
    assert " mm in position, " in line and " deg in orientation; the hand turns " in line


def test_a_planar_range_may_start_with_a_negative_u():
    """Issue 19 (smaller): ``-0.1,-0.1`` was read as an option."""
    from slipkit.cli import build_parser
    from slipkit.cli.plan import parse_range

    args = build_parser().parse_args(["plan", "r.json", "--range", "-0.1,-0.1", "0.1,0.1", "--duration", "2",
                                      "-o", "t.json"])
    assert (args.range, args.duration, args.output) == (["-0.1,-0.1", "0.1,0.1"], 2.0, "t.json")
    assert parse_range(args.range, "planar") == ((-0.1, -0.1), (0.1, 0.1))


CONTRACT_ONLY = {  # contract §3's keys and nothing else
    "axial": {"base": "axial", "interaction": "slip", "probabilities": {"rigid": 0.1, "slip": 0.8, "free": 0.1},
              "parameters": {"axis": [0, 0, 1], "center": [0.6, 0.0, 0.5], "radius": 0.3, "slip_axis": [0, 0, 1]}},
    "prismatic": {"base": "prismatic", "interaction": "rigid", "probabilities": {"rigid": 0.8, "slip": 0.1, "free": 0.1},
                  "parameters": {"direction": [-1, 0, 0], "origin": [0.65, 0.1, 0.4]}},
}


@pytest.mark.parametrize("base", ["axial", "prismatic"])
def test_a_result_with_only_the_contracts_keys_is_enough_to_plan(tmp_path, capsys, base):
    """Issue 19 (9): the demonstration and an axial zero_direction were required."""
    path = tmp_path / "result.json"
    path.write_text(json.dumps(CONTRACT_ONLY[base]))
    out = tmp_path / "traj.json"
    assert main(["plan", str(path), "-o", str(out)]) == 2
    assert capsys.readouterr().err == (f"slipkit plan: error: {path}: no demonstration to replay (key 'demonstration' "
                                       "is missing): give --range START END and --duration S\n")
    span = ["0", "60"] if base == "axial" else ["0", "0.2"]
    # rigid: a 60 deg turn is at the edge of what slip between flat pads holds (2 atan(mu) = 60.2 deg; a
    # still hand is planned within 2 alpha = 48.2 deg)
    assert main(["plan", str(path), "--range", *span, "--duration", "4", "--strategy", "rigid", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    tool = np.asarray(json.loads(out.read_text())["task"]["tool_position_world"])
    if base == "prismatic":
        assert err == ""
        np.testing.assert_allclose(tool[[0, -1]], [[0.65, 0.1, 0.4], [0.45, 0.1, 0.4]], atol=1e-9)
        return
    # The angle-0 direction derived, and said: y, perpendicular to the axis z; angles
    # grow about z, so 60 degrees on is cos 60 y + sin 60 (z x y = -x).
    assert err == (f"slipkit plan: note: {path}: no parameters.zero_direction: the --range angles count from "
                   "[0.000, 1.000, 0.000] (perpendicular to the axis)\n")
    center, radius = np.array([0.6, 0.0, 0.5]), 0.3
    np.testing.assert_allclose(tool[0], center + radius * np.array([0, 1, 0]), atol=1e-9)
    np.testing.assert_allclose(tool[-1], center + radius * np.array([-math.sin(math.pi / 3), 0.5, 0]), atol=1e-9)


@pytest.mark.parametrize("flags, message", [
    (["--bag", ""], "--bag: empty path"),
    (["--bag", "DANGLING"], "exists already (it names a new folder)"),
    (["--bag", "UNWRITABLE"], "is not writable"),
    (["--bag", "MISSING/bag"], "no folder"),
    (["-o", "/dev/null"], "/dev/null: cannot write: is a device"),
    (["-o", "MISSING/t.json"], "cannot write: no folder"),
    (["-o", "/"], "/: cannot write: is a folder"),
])
def test_bad_output_paths_are_refused_before_planning(door_file, tmp_path, capsys, monkeypatch, flags, message):
    """Issue 19 (6): --bag '' wrote nothing and exited 0; a dangling link or an unwritable
    place was a traceback after planning."""
    import os

    from execute import planner

    monkeypatch.setattr(planner, "plan", lambda *a, **k: pytest.fail("planned before checking"))
    flag, target = flags
    if target == "DANGLING":
        target = str(tmp_path / "link")
        os.symlink(tmp_path / "nowhere", target)
    elif target == "UNWRITABLE":
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        target = str(locked / "bag")
        if os.access(locked, os.W_OK):
            pytest.skip("running as a user who may write anywhere")
    elif target.startswith("MISSING"):
        target = str(tmp_path / target)
    assert main(["plan", str(door_file), "--strategy", "rigid", flag, target]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1 and message in captured.err


def test_plan_can_plan_the_runner_up_of_a_recognized_result(tmp_path, capsys):
    """A small door seen by positions only: --model runner-up plans the line
    its fits hold, on the demonstrated points projected onto it."""
    import dataclasses

    import numpy as np

    from recognize.simulation.scenario import random_scenario
    from recognize.simulation.simulate import simulate, write_demonstration

    scenario = dataclasses.replace(random_scenario("axial", "rigid", np.random.default_rng(3)), swing_deg=10.0,
                                   radius_m=0.5, columns="position_only")
    recording = tmp_path / "small.csv"
    write_demonstration(simulate(scenario, seed=3), recording)
    result_path = tmp_path / "small.result.json"
    assert main(["recognize", str(recording), "-o", str(result_path)]) == 0
    result = json.loads(result_path.read_text())
    capsys.readouterr()
    out = tmp_path / "runner.json"
    code = main(["plan", str(result_path), "--model", "runner-up", "--strategy", "rigid", "-o", str(out)])
    err = capsys.readouterr().err
    other = result["confidence"]["base_runner_up"]
    assert code in (0, 1)  # planned (feasible or saying why not)
    assert f"planning the runner-up {other}/None of {result['base']}/None" in err
    trajectory = json.loads(out.read_text())
    assert trajectory["strategy"] == "rigid" and len(trajectory["q"]) == len(trajectory["t"]) > 0
