"""Every teaching demo in demos/ runs start to finish, recognizes what it says, and writes its page."""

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


def test_there_are_at_least_five_demos_and_the_real_data_keeps_its_licence():
    scripts = [f for f in os.listdir(os.path.join(ROOT, "demos")) if f.endswith(".py") and not f.startswith("_")]
    assert set(DEMOS) <= {s[:-3] for s in scripts} and len(scripts) >= 5
    assert "Redistribution" in open(os.path.join(ROOT, "demos", "data", "LICENSE-tum-articulation.txt")).read()


@pytest.mark.parametrize("name", sorted(DEMOS))
def test_demo_runs_and_writes_its_page(name, tmp_path):
    page = tmp_path / f"{name}.html"
    completed = subprocess.run([sys.executable, os.path.join(ROOT, "demos", f"{name}.py"), "--html", str(page)],
                               capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert completed.returncode == 0, completed.stderr[-2000:]
    # It explains itself first, then says what was recognized and compares the plans.
    first_line = open(os.path.join(ROOT, "demos", f"{name}.py")).read().split('"""')[1].splitlines()[0]
    assert completed.stdout.startswith(first_line)
    assert DEMOS[name] in completed.stdout
    assert "recommended:" in completed.stdout
    text = page.read_text()
    assert text.lstrip().startswith("<!DOCTYPE html>") and len(text) > 1_000_000   # meshes inlined
