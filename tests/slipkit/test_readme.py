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


def test_library_use_script_runs_verbatim_and_writes_what_it_says(tmp_path, request, skip_while_front_door_pending):
    import json
    import shutil
    import subprocess
    import sys

    from slipkit.core.validation import check_trajectory

    section = (ROOT / "README.md").read_text().split("## Library use", 1)[1]
    script = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    (tmp_path / "demos").symlink_to(ROOT / "demos")   # the repository root's files
    (tmp_path / "library_use.py").write_text(script)
    completed = subprocess.run([sys.executable, "library_use.py"], cwd=tmp_path, capture_output=True,
                               text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr[-2000:]
    first, second, third = completed.stdout.splitlines()[:3]
    assert first.startswith("axial rigid radius") and second.startswith("feasible")
    # The outputs go to the temporary folder the script names, not into the folder it runs in.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["demos", "library_use.py"]
    written = re.fullmatch(r"wrote (\S+) and (\S+)", third)
    assert written, third
    trajectory_path, page_path = map(Path, written.groups())
    assert trajectory_path.parent == page_path.parent and tmp_path not in trajectory_path.parents
    request.addfinalizer(lambda: shutil.rmtree(trajectory_path.parent))
    trajectory = json.loads(trajectory_path.read_text())
    check_trajectory(trajectory, str(trajectory_path))
    assert trajectory["feasible"] is True and trajectory["strategy"] == "rigid"
    assert page_path.read_text().lstrip().startswith("<!DOCTYPE html>")


def test_the_readme_test_command_says_why_a_test_skips(tmp_path):
    # The README: the Chromium test "is skipped, saying so". With the repository's own
    # pytest configuration, a skip's reason is in the default output, not only an "s".
    import subprocess
    import sys

    (tmp_path / "test_skipping.py").write_text(
        "import pytest\n\n\ndef test_needs_a_browser():\n    pytest.skip('no browser on this machine')\n")
    completed = subprocess.run([sys.executable, "-m", "pytest", "-c", str(ROOT / "pyproject.toml"), "--rootdir",
                                str(tmp_path), "-p", "no:cacheprovider", str(tmp_path / "test_skipping.py")],
                               cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stdout[-2000:]
    assert "SKIPPED" in completed.stdout and "no browser on this machine" in completed.stdout
