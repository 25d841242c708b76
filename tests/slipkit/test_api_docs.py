"""The API reference builds from the docstrings (pdoc), and every public name has one."""

import inspect
import subprocess
import sys

import pytest

PUBLIC_PACKAGES = ("slipkit", "recognize", "execute", "robots", "slipkit.viewer")


@pytest.mark.parametrize("package", PUBLIC_PACKAGES)
def test_every_public_name_has_a_docstring(package):
    import importlib

    module = importlib.import_module(package)
    assert inspect.getdoc(module)
    for name in dir(module):
        value = getattr(module, name)
        if inspect.isclass(value) or inspect.isfunction(value):
            assert inspect.getdoc(value), f"{package}.{name} has no docstring"
            for method_name, method in inspect.getmembers(value, inspect.isfunction):
                if not method_name.startswith("_") and method.__module__ == value.__module__:
                    assert inspect.getdoc(method), f"{package}.{name}.{method_name} has no docstring"


def test_pdoc_builds_the_reference(tmp_path):
    completed = subprocess.run([sys.executable, "-m", "pdoc", "slipkit", "recognize", "execute", "robots",
                                "-o", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr[-3000:]
    for page in ("slipkit.html", "slipkit/core/validation.html", "execute/planner.html", "robots/arms.html",
                 "recognize/recognizer.html", "slipkit/viewer/show.html"):
        assert (tmp_path / page).is_file(), page
    assert "check_result" in (tmp_path / "slipkit/core/validation.html").read_text()
