"""The README's two set-up commands stay true: CI runs the README's test command
verbatim, and the main-job command names a subcommand that exists."""

import re
from pathlib import Path

from slipkit.cli import build_parser

ROOT = Path(__file__).resolve().parents[2]


def _readme_commands():
    block = re.search(r"```bash\n(.*?)```", (ROOT / "README.md").read_text(), re.S).group(1)
    return [line for line in block.splitlines() if line and not line.startswith("#")]


def test_readme_opens_with_two_commands():
    commands = _readme_commands()
    assert len(commands) == 2
    assert "slipkit demo" in commands[0] and "pytest" in commands[1]


def test_ci_runs_the_readme_test_command_verbatim():
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert _readme_commands()[1] in ci


def test_main_job_subcommand_exists():
    subcommand = _readme_commands()[0].split("slipkit ")[-1].split()[0]
    actions = [a for a in build_parser()._actions if a.dest == "command"]
    assert subcommand in actions[0].choices


def test_library_use_script_runs_verbatim_and_writes_what_it_says(tmp_path, skip_while_front_door_pending):
    import json
    import subprocess
    import sys

    from slipkit.core.validation import check_trajectory

    section = (ROOT / "README.md").read_text().split("## Library use", 1)[1]
    script = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    (tmp_path / "demos").symlink_to(ROOT / "demos")   # the repository root's files, outputs kept apart
    (tmp_path / "library_use.py").write_text(script)
    completed = subprocess.run([sys.executable, "library_use.py"], cwd=tmp_path, capture_output=True,
                               text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr[-2000:]
    first, second = completed.stdout.splitlines()[:2]
    assert first.startswith("axial rigid radius") and second.startswith("feasible")
    trajectory = json.loads((tmp_path / "kitchen.rigid.json").read_text())
    check_trajectory(trajectory, "kitchen.rigid.json")
    assert trajectory["feasible"] is True and trajectory["strategy"] == "rigid"
    assert (tmp_path / "kitchen.html").read_text().lstrip().startswith("<!DOCTYPE html>")
