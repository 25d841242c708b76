"""The front door: ``import slipkit`` is cheap, and every public name is what it says."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

import slipkit

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("numpy", "scipy", "pinocchio", "meshcat", "matplotlib")


def _modules_loaded_by(code: str) -> set[str]:
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys\nprint(' '.join(sys.modules))"],
                         capture_output=True, text=True, check=True, cwd=ROOT).stdout
    return set(out.split())


@pytest.mark.parametrize("code", ["import slipkit", "import recognize, execute, robots",
                                  "from slipkit.cli import build_parser; build_parser().format_help()"])
def test_import_and_help_load_no_heavy_dependency(code):
    loaded = _modules_loaded_by(code)
    assert not loaded & set(HEAVY), loaded & set(HEAVY)


def test_every_public_name_resolves_to_its_definition():
    from execute.compare import compare_strategies
    from execute.planner import plan
    from execute.trajectory import Trajectory
    from recognize.readers.recording import read_recording
    from recognize.recognizer import recognize
    from recognize.simulation.simulate import simulate
    from robots.arms import load_arm, load_urdf_arm
    from slipkit.viewer.show import export_html, view

    expected = {"read_recording": read_recording, "recognize": recognize, "simulate": simulate,
                "load_arm": load_arm, "load_urdf_arm": load_urdf_arm, "plan": plan, "compare": compare_strategies,
                "Trajectory": Trajectory, "view": view, "export_html": export_html}
    for name, definition in expected.items():
        assert getattr(slipkit, name) is definition
    assert set(expected) <= set(dir(slipkit))
    for name in dir(slipkit):
        assert getattr(slipkit, name) is not None
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        slipkit.nothing  # noqa: B018


def test_version_is_the_distribution_version():
    declared = re.search(r'^version = "(.+)"$', (ROOT / "pyproject.toml").read_text(), re.M).group(1)
    assert slipkit.__version__ == declared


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
