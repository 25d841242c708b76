"""mypy, strict, on what the configuration in pyproject.toml names: slipkit.core (every
file, new ones included) and the front doors (slipkit, slipkit.viewer)."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ERROR = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+): error: (?P<message>.*)  \[(?P<code>[a-z-]+)\]$")


def _mypy(*arguments: str) -> subprocess.CompletedProcess:
    mypy = shutil.which("mypy", path=str(Path(sys.executable).parent))
    assert mypy, "mypy is missing: pip install -e '.[test]'"
    return subprocess.run([mypy, *arguments], capture_output=True, text=True, cwd=ROOT, timeout=600)


FRONT_DOORS = ("slipkit/__init__.py", "slipkit/viewer/__init__.py")


def _not_yet_on_this_branch(error: re.Match) -> bool:
    """A front door's import of a module or name that the other parts of issue 14 add
    (the front door is written against the decided paths); after the merge there are none."""
    message = error.group("message")
    return error.group("file") in FRONT_DOORS and re.match(
        r'(Cannot find implementation or library stub for module named "|Module "[\w.]+" has no attribute ")',
        message) is not None


def test_core_and_front_door_are_strictly_typed():
    completed = _mypy()
    errors = [ERROR.match(line) for line in completed.stdout.splitlines() if ": error: " in line]
    assert all(errors), completed.stdout[-3000:]
    real = [e.group(0) for e in errors if not _not_yet_on_this_branch(e)]
    assert not real, "\n".join(real)
    assert completed.returncode == (1 if errors else 0), completed.stdout[-3000:] + completed.stderr[-3000:]
    pending = [e.group(0) for e in errors]
    if pending:
        pytest.skip("front door imports waiting for the rest of issue 14: " + "; ".join(pending))


def test_the_configuration_is_strict_and_catches_a_missing_annotation(tmp_path):
    untyped = tmp_path / "untyped.py"
    untyped.write_text("def twice(x):\n    return 2 * x\n")
    completed = _mypy(str(untyped))  # the [tool.mypy] settings of pyproject.toml, on another file
    assert completed.returncode == 1
    assert "[no-untyped-def]" in completed.stdout
