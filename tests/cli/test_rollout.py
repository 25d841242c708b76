"""``slipkit rollout`` end to end: exit status, the summary, --json, -o, and user errors."""

from __future__ import annotations

import json

import pytest

from slipkit.cli import main

pytest.importorskip("mujoco", reason="the physics extra is not installed")


@pytest.fixture(scope="module")
def files(toaster, tmp_path_factory):
    folder = tmp_path_factory.mktemp("rollout")
    paths = {}
    for key in ("result", "rigid", "slip"):
        paths[key] = folder / f"{key}.json"
        paths[key].write_text(json.dumps(toaster[key]))
    return paths


def test_a_rigid_plan_that_holds_exits_0_with_a_summary_and_writes_the_rollout(files, tmp_path, capsys):
    out = tmp_path / "rollout.json"
    assert main(["rollout", str(files["result"]), str(files["rigid"]), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "verdict: SUCCESS" in text and "creep" in text and "real time" in text
    written = json.loads(out.read_text())
    assert written["success"] is True and written["reasons"] == []
    assert len(written["series"]["t"]) == len(written["series"]["coordinate"]) > 100


def test_json_is_one_object_and_a_failing_plan_exits_1(files, capsys):
    assert main(["rollout", str(files["result"]), str(files["slip"]), "--json", "--grip-scale", "0.2"]) == 1
    answer = json.loads(capsys.readouterr().out)
    assert answer["success"] is False and any("grasp was lost" in r for r in answer["reasons"])
    for key in ("coordinate", "turn_in_hand_deg", "drift_along_axis_m", "pad_force_N", "grasp_lost",
                "environment_force_max_N", "creep", "contact_settings"):
        assert key in answer
    assert answer["grip_scale"] == 0.2


@pytest.mark.parametrize("arguments, message", [
    (["missing.json", "{rigid}"], "missing.json: no such file"),
    (["{result}", "{rigid}", "--mu", "-1"], "--mu -1.0: expected a positive number"),
    (["{result}", "{result}"], "key 'robot'"),
])
def test_user_errors_are_one_line_with_exit_2(files, capsys, arguments, message):
    arguments = [a.format(**{k: str(v) for k, v in files.items()}) for a in arguments]
    assert main(["rollout", *arguments]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
