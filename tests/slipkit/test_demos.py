"""Every teaching demo in demos/ runs start to finish, recognizes what it says, and writes its page and its lesson."""

from __future__ import annotations

import os
import re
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

#: What a demo's own text says of its table (the docstring, printed first). A door or crank turns
#: the pull past a still hand further than 2 atan(mu), so the slip hand turns by the friction cone's
#: schedule (execute.slip_schedule; physics keeps the grasp, tests/execute/physics/test_pull_cone.py):
#: the crank's slip plan is feasible (recommended or not by the pace, as the table says, from the
#: placement it shares with rigid, the best of three for both; alone, from its own); the toaster door's leaf, 5 cm behind its handle,
#: meets the Panda's hand from every grasp the cone allows, so rigid is used, and on a pull bar slip plans.
SAID = {
    "toaster_door": ("slip: refused", "slip: infeasible: every grasp that keeps the pull on the turning handle "
                     "within the friction cone puts panda_", "against the door leaf",
                     "on a 15 cm pull bar: slip feasible", "recommended: rigid"),
    "crank": ("slip: feasible; the hand turns", "slip planned alone (its own placement): feasible"),
}


def assert_crank_text_true_to_its_table(stdout: str) -> None:
    """The crank's lines under the table say the table's time scales, and the step of compare's rule
    that the table's numbers make decide (the pace beyond 5 %, else the demonstrated slip) is the
    one the line names and the recommendation follows."""
    rigid, slip = map(float, re.search(r"^time scale +([0-9.]+) +([0-9.]+)$", stdout, re.M).groups())
    assert "shared base placement #" in stdout and f"planned (rigid {rigid:.2f}x, slip {slip:.2f}x" in stdout
    recommended = re.search(r"^recommended: (\w+):", stdout, re.M).group(1)
    said = f"from the shared placement slip takes {slip:.2f} times the demonstrated time, rigid {rigid:.2f}: "
    assert said in stdout
    if max(rigid, slip) / min(rigid, slip) <= 1.05:
        assert f"{said}within 5 % of each other, so the demonstrated interaction decides: slip" in stdout
        assert recommended == "slip"
    else:
        faster, longer = ("rigid", "slip") if rigid < slip else ("slip", "rigid")
        percent = 100 * (max(rigid, slip) / min(rigid, slip) - 1)
        assert f"{said}{longer} takes " in stdout and f"so the pace decides: {faster}" in stdout
        assert abs(float(re.search(rf"{longer} takes (\d+) % longer", stdout).group(1)) - percent) < 1.5
        assert recommended == faster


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
    if name == "crank":
        assert_crank_text_true_to_its_table(completed.stdout)
    text = page.read_text()
    assert text.lstrip().startswith("<!DOCTYPE html>") and len(text) > 1_000_000   # meshes inlined
    # The lesson: one page with the scene, the evidence and both plans, smaller than the plain page
    # (each arm model's meshes once, deflated).
    lesson_text = lesson.read_text()
    assert f"wrote {lesson} (lesson" in completed.stdout and '<script id="slipkit-lesson"' in lesson_text
    assert 1_000_000 < len(lesson_text) < len(text) / 2
