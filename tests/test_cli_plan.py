"""``slipkit plan`` and ``slipkit compare`` end to end, and their user errors."""

import json
import math

import numpy as np
import pytest

from slipkit.cli import main


@pytest.fixture(scope="module")
def door_file(door_result, tmp_path_factory):
    path = tmp_path_factory.mktemp("plan") / "door.json"
    path.write_text(json.dumps(door_result(duration=2.0)))
    return path


def test_plan_writes_a_contract_trajectory(door_file, tmp_path, capsys):
    out = tmp_path / "traj.json"
    assert main(["plan", str(door_file), "--robot", "panda", "--strategy", "slip", "-o", str(out)]) == 0
    traj = json.loads(out.read_text())
    for key in ("robot", "urdf", "strategy", "joint_names", "t", "q", "base_placement", "tool",
                "tool_slip_axis", "feasible"):
        assert key in traj
    assert traj["robot"] == "panda" and traj["strategy"] == "slip" and traj["feasible"]
    assert len(traj["q"]) == len(traj["t"]) and len(traj["q"][0]) == len(traj["joint_names"])
    assert "feasible" in capsys.readouterr().out


def test_compare_prints_one_column_per_strategy_and_a_recommendation(door_file, capsys):
    assert main(["compare", str(door_file)]) == 0
    text = capsys.readouterr().out
    header = text.splitlines()[0]
    assert "rigid" in header and "slip" in header and "free" in header
    assert "recommended: slip" in text and "hand turn (deg)" in text


def test_range_and_duration_replace_the_demonstration(door_result, door_file, tmp_path):
    out = tmp_path / "traj.json"
    code = main(["plan", str(door_file), "--strategy", "slip", "--range", "0", "45",
                 "--duration", "1.5", "-o", str(out)])
    traj = json.loads(out.read_text())
    assert code == 0 and traj["t"][-1] == pytest.approx(1.5 * traj["time_scale"])
    path = np.asarray(traj["task"]["tool_position_world"])
    center = np.asarray(door_result()["parameters"]["center"])
    first, last = path[0] - center, path[-1] - center
    angle = math.degrees(math.acos(first @ last / np.linalg.norm(first) / np.linalg.norm(last)))
    assert angle == pytest.approx(45, abs=1e-6)


@pytest.mark.parametrize("content, args, message", [
    (None, [], "cannot read"),
    ("{not json", [], "not valid JSON: line 1"),
    ('{"base": "axial"}\n{"base": "axial"}\n', [], "holds 2 JSON lines"),
    (json.dumps({"base": "axial", "interaction": "slip"}), [], "key 'parameters' is missing"),
    ("DOOR", ["--robot", "kuka"], "unknown robot 'kuka'"),
    ("DOOR", ["--range", "0", "10"], "--range and --duration go together"),
    ("DOOR", ["--range", "0,1", "10", "--duration", "2"], "an axial range is two numbers"),
    ("DOOR", ["--range", "nan", "10", "--duration", "2"], "--range: not a finite number"),
    ("DOOR", ["--range", "zero", "10", "--duration", "2"], "--range: not a number: 'zero'"),
])
def test_user_errors_exit_2_with_one_line_naming_the_fault(door_result, tmp_path, capsys, content, args, message):
    path = tmp_path / "bad.json"
    if content == "DOOR":
        content = json.dumps(door_result(duration=1.0))
    if content is not None:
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
    result = door_result(duration=2.0)
    result["confidence"] = {"ambiguous": True, "base_runner_up": "prismatic", "interaction_runner_up": "rigid",
                            "base_margin": 0.1, "interaction_margin": 1.5}
    path = tmp_path / "ambiguous.json"
    path.write_text(json.dumps(result))
    assert main(["plan", str(path), "--robot", "panda", "--strategy", "slip"]) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert len(warnings) == 1
    assert "ambiguous" in warnings[0] and "over prismatic by a factor 1.3" in warnings[0]
    assert "interaction" not in warnings[0]  # its margin is clear


def test_plan_is_silent_on_a_clear_result(door_file, capsys):
    assert main(["plan", str(door_file), "--robot", "panda", "--strategy", "slip"]) == 0
    assert "warning" not in capsys.readouterr().err
