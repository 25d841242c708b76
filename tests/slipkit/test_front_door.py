"""The front door: ``import slipkit`` is cheap, every public name is what it says, and
``__all__`` and the ``TYPE_CHECKING`` imports that editors follow agree with it."""

import ast
import importlib
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

import slipkit
import slipkit.viewer

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("numpy", "scipy", "pinocchio", "meshcat", "matplotlib")
LAZY_PACKAGES = (slipkit, slipkit.viewer)


def _modules_loaded_by(code: str) -> set[str]:
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys\nprint(' '.join(sys.modules))"],
                         capture_output=True, text=True, check=True, cwd=ROOT).stdout
    return set(out.split())


@pytest.mark.parametrize("code", ["import slipkit", "import slipkit.viewer", "import recognize, execute, robots",
                                  "from slipkit.cli import build_parser; build_parser().format_help()"])
def test_import_and_help_load_no_heavy_dependency(code):
    loaded = _modules_loaded_by(code)
    assert not loaded & set(HEAVY), loaded & set(HEAVY)


def test_a_name_loads_its_module_on_first_use():
    loaded = _modules_loaded_by("import slipkit.viewer\nslipkit.viewer.export_html")
    assert {"slipkit.viewer.show", "meshcat"} <= loaded


def _exported(package):
    """(package, name, module) for every lazy name of the lazy packages."""
    return [pytest.param(package, name, module, id=f"{package.__name__}.{name}")
            for name, module in package._EXPORTS.items()]


@pytest.mark.parametrize("package, name, module", [p for package in LAZY_PACKAGES for p in _exported(package)])
def test_every_public_name_is_defined_where_the_front_door_says(package, name, module, defines):
    if not defines(module, name):  # the other parts of issue 14 add these
        pytest.skip(f"{module}.{name} is not on this branch yet")
    value = getattr(package, name)
    assert value is getattr(importlib.import_module(module), name)
    if inspect.isclass(value) or inspect.isfunction(value):
        assert value.__module__ == module, f"{name} is defined in {value.__module__}, not {module}"


@pytest.mark.parametrize("package", LAZY_PACKAGES, ids=lambda p: p.__name__)
def test_all_and_dir_list_the_exports_and_nothing_else(package):
    assert sorted(dir(package)) == sorted(package._EXPORTS)
    assert set(package.__all__) - {"__version__"} == set(package._EXPORTS)
    assert len(package.__all__) == len(set(package.__all__))
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        package.nothing  # noqa: B018


def _type_checking_imports(path: Path) -> dict[str, str]:
    """name -> module for every import under ``if TYPE_CHECKING:`` in ``path``."""
    tree = ast.parse(path.read_text())
    blocks = [node for node in tree.body
              if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING"]
    assert len(blocks) == 1, f"{path}: expected one `if TYPE_CHECKING:` block"
    return {alias.name: node.module for node in blocks[0].body if isinstance(node, ast.ImportFrom)
            for alias in node.names}


@pytest.mark.parametrize("package", LAZY_PACKAGES, ids=lambda p: p.__name__)
def test_type_checking_imports_are_the_exports(package):
    assert _type_checking_imports(Path(package.__file__)) == package._EXPORTS


def test_front_door_offers_the_decided_names():
    decided = {"Result", "Failure", "Comparison", "compare", "Recording", "read_recording", "Settings", "Scenario",
               "simulate", "PlanSettings", "PlannerCache", "recognize", "plan", "Trajectory", "load_arm",
               "load_urdf_arm", "view", "export_html", "SlipkitError"}
    assert decided <= set(slipkit.__all__)
    assert not {"PlanOptions", "Workspace", "compare_strategies"} & set(dir(slipkit))


def test_every_error_is_a_slipkit_error_carrying_what_it_is_about():
    from execute.exceptions import ExecuteError
    from recognize.exceptions import RecognizeError
    from robots.exceptions import RobotsError
    from slipkit.core.errors import ValidationError
    from slipkit.viewer.exceptions import ViewerError

    for kind in (ExecuteError, RecognizeError, RobotsError, ValidationError, ViewerError):
        assert issubclass(kind, slipkit.SlipkitError)
        error = kind("a.csv: row 3: bad", file="a.csv", row=3, key="qw", joint="j1")
        assert (error.file, error.row, error.key, error.joint, str(error)) == ("a.csv", 3, "qw", "j1",
                                                                              "a.csv: row 3: bad")
