"""``slipkit lesson``: from a result file it plans and writes one page that says what it
cannot show; bad input is one line with exit status 2 and no page."""

from __future__ import annotations

import json
import os
import re

import pytest

import slipkit
from recognize.simulation.scenario import toaster_door_slip
from slipkit.cli import main


@pytest.fixture(scope="module")
def result_path(tmp_path_factory):
    recording = slipkit.simulate(toaster_door_slip(), seed=0).to_recording()
    path = tmp_path_factory.mktemp("lesson") / "toaster.result.json"
    path.write_text(json.dumps(slipkit.recognize(recording).result.to_dict()))
    return str(path)


def page_data(path) -> dict:
    text = open(path, encoding="utf-8").read()
    found = re.search(r'<script id="slipkit-lesson" type="application/json">(.*?)</script>', text, re.S)
    return json.loads(found.group(1))


def test_lesson_from_a_result_file(tmp_path, result_path, capsys):
    out = tmp_path / "lesson.html"
    assert main(["lesson", result_path, "-o", str(out)]) == 0
    said = capsys.readouterr().out
    assert f"wrote {out} (lesson" in said and "rigid, slip" in said
    data = page_data(out)
    assert [p["strategy"] for p in data["plans"]] == ["rigid", "slip"]
    assert data["evidence"]["residuals"] is None and "result file" in data["evidence"]["missing"][0]
    assert data["grip"]["safety_factor"] == 1.5 and data["rollouts"] is None
    assert os.path.getsize(out) < 10e6   # one arm's meshes, deflated


@pytest.mark.parametrize("arguments, message", [
    (["missing.csv"], "missing.csv"),
    (["{result}", "--rollout", "{tmp}/rollout.json"], "rollout.json: key 'success'"),
    (["{result}", "--robot", "no_such_robot"], "no_such_robot"),
])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, result_path, capsys, arguments, message):
    (tmp_path / "rollout.json").write_text(json.dumps({"figures": {}}))
    out = tmp_path / "lesson.html"
    arguments = [a.format(result=result_path, tmp=tmp_path) for a in arguments]
    assert main(["lesson", *arguments, "-o", str(out)]) == 2
    error = capsys.readouterr().err.strip()
    assert "\n" not in error and message in error, error
    assert not out.exists()
