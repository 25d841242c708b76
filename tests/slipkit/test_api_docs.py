"""The API reference builds from the docstrings (pdoc), and every public name has one."""

import inspect
import re
import subprocess
import sys
from pathlib import Path

import pytest

PUBLIC_PACKAGES = ("slipkit", "recognize", "execute", "robots", "slipkit.viewer")
ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("package", PUBLIC_PACKAGES)
def test_every_public_name_has_a_docstring(package, defines):
    import importlib

    module = importlib.import_module(package)
    assert inspect.getdoc(module)
    exports = getattr(module, "_EXPORTS", {})
    for name in dir(module):
        if name in exports and not defines(exports[name], name):
            continue  # not on this branch yet (issue 14): tests/slipkit/test_front_door.py says so
        value = getattr(module, name)
        if inspect.isclass(value) or inspect.isfunction(value):
            assert inspect.getdoc(value), f"{package}.{name} has no docstring"
            for method_name, method in inspect.getmembers(value, inspect.isfunction):
                if not method_name.startswith("_") and method.__module__ == value.__module__:
                    assert inspect.getdoc(method), f"{package}.{name}.{method_name} has no docstring"


def test_pdoc_builds_the_reference(tmp_path, skip_while_front_door_pending):  # pdoc resolves all of __all__
    # The README's command: every name of the front doors loaded, then pdoc.
    completed = subprocess.run([sys.executable, str(ROOT / "docs" / "make_api.py"), "-o", str(tmp_path)],
                               capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr[-3000:]
    for page in ("slipkit.html", "slipkit/core/validation.html", "execute/planner.html", "robots/arms.html",
                 "recognize/recognizer.html", "slipkit/viewer/show.html"):
        assert (tmp_path / page).is_file(), page
    assert "check_result" in (tmp_path / "slipkit/core/validation.html").read_text()
    assert "does not resolve" not in completed.stderr, completed.stderr[-3000:]
    front_door = re.sub(r"<[^>]+>", "", (tmp_path / "slipkit.html").read_text())
    assert "def plan(" in front_door and "class Trajectory" in front_door  # documented as what they are
