"""The API reference builds from the docstrings (pdoc), and every public name has one."""

import inspect
import subprocess
import sys

import pytest

PUBLIC_PACKAGES = ("slipkit", "recognize", "execute", "robots", "slipkit.viewer")
REFERENCE_MODULES = ("slipkit", "slipkit.core", "slipkit.viewer", "slipkit.cli", "recognize", "execute", "robots")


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
    # The README's command. slipkit's __all__ lists the public names, not its subpackages,
    # and pdoc walks only what __all__ lists: the subpackages are named.
    completed = subprocess.run([sys.executable, "-m", "pdoc", *REFERENCE_MODULES, "-o", str(tmp_path)],
                               capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr[-3000:]
    for page in ("slipkit.html", "slipkit/core/validation.html", "execute/planner.html", "robots/arms.html",
                 "recognize/recognizer.html", "slipkit/viewer/show.html"):
        assert (tmp_path / page).is_file(), page
    assert "check_result" in (tmp_path / "slipkit/core/validation.html").read_text()
