"""Every teaching demo in demos/ runs start to finish, recognizes what it says, and writes its page and its lesson."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEMOS = {
    "toaster_door": "recognized: axial, interaction slip",
    "crank": "recognized: axial, interaction slip",
    "drawer": "recognized: prismatic, interaction rigid",
    "planar_wipe": "recognized: planar, interaction rigid",
    "real_kitchen_door": "recognized: axial, interaction rigid",
}

#: What a demo's own text says of its table (the docstring, printed first): the door and the
#: crank turn the pull past a still hand further than 2 atan(mu), so slip between flat pads is
#: refused (execute.pull_cone; physics loses the grasp, tests/execute/physics) and rigid is used.
SAID = {
    "toaster_door": ("slip: refused", "slip: infeasible: the pull on the turning handle", "recommended: rigid"),
    "crank": ("slip: infeasible: the pull on the turning handle", "the pull sweeps 360 deg", "recommended: rigid"),
}


def test_there_are_at_least_five_demos_and_the_real_data_keeps_its_licence():
    scripts = [f for f in os.listdir(os.path.join(ROOT, "demos")) if f.endswith(".py") and not f.startswith("_")]
    assert set(DEMOS) <= {s[:-3] for s in scripts} and len(scripts) >= 5
    assert "Redistribution" in open(os.path.join(ROOT, "demos", "data", "LICENSE-tum-articulation.txt")).read()


@pytest.mark.parametrize("name", sorted(DEMOS))
def test_demo_runs_and_writes_its_page(name, tmp_path):
    page, lesson = tmp_path / f"{name}.html", tmp_path / f"{name}.lesson.html"
    completed = subprocess.run([sys.executable, os.path.join(ROOT, "demos", f"{name}.py"), "--html", str(page),
                                "--lesson", str(lesson)],
                               capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert completed.returncode == 0, completed.stderr[-2000:]
    # It explains itself first, then says what was recognized and compares the plans.
    first_line = open(os.path.join(ROOT, "demos", f"{name}.py")).read().split('"""')[1].splitlines()[0]
    assert completed.stdout.startswith(first_line)
    assert DEMOS[name] in completed.stdout
    assert "recommended:" in completed.stdout
    for said in SAID.get(name, ()):
        assert said in completed.stdout, said
    text = page.read_text()
    assert text.lstrip().startswith("<!DOCTYPE html>") and len(text) > 1_000_000   # meshes inlined
    # The lesson: one page with the scene, the evidence and both plans, smaller than the plain page
    # (each arm model's meshes once, deflated).
    lesson_text = lesson.read_text()
    assert f"wrote {lesson} (lesson" in completed.stdout and '<script id="slipkit-lesson"' in lesson_text
    assert 1_000_000 < len(lesson_text) < len(text) / 2
