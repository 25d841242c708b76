"""Packaging as users expect: the licence in the metadata, project URLs, ``py.typed``,
the changelog, ``slipkit --version``, and the installed library, not a folder that
happens to be called slipkit, is what ``import slipkit`` finds."""

import importlib.metadata
import re
import shutil
import subprocess
import sys
from pathlib import Path

import slipkit

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("slipkit", "recognize", "execute", "robots")
DECLARED_VERSION = re.search(r'^version = "(.+)"$', (ROOT / "pyproject.toml").read_text(), re.M).group(1)


def test_version_is_the_distribution_version_everywhere():
    assert slipkit.__version__ == DECLARED_VERSION == importlib.metadata.version("slipkit")
    command = shutil.which("slipkit", path=str(Path(sys.executable).parent))
    assert command, "the slipkit command is not installed beside this Python"
    completed = subprocess.run([command, "--version"], capture_output=True, text=True, timeout=60)
    assert (completed.returncode, completed.stdout, completed.stderr) == (0, f"slipkit {DECLARED_VERSION}\n", "")


def test_metadata_carries_the_licence_urls_and_typing():
    metadata = importlib.metadata.metadata("slipkit")
    assert metadata["License-Expression"] == "BSD-3-Clause"
    assert set(metadata.get_all("License-File")) == {"LICENSE", "demos/data/LICENSE-tum-articulation.txt"}
    assert (ROOT / "LICENSE").read_text().startswith("BSD 3-Clause License\n")
    urls = dict(entry.split(", ", 1) for entry in metadata.get_all("Project-URL"))
    assert urls and all(url.startswith("https://") for url in urls.values()), urls
    assert "Typing :: Typed" in metadata.get_all("Classifier")


def test_every_package_is_marked_typed_and_ships_the_marker():
    for package in PACKAGES:
        assert (ROOT / package / "py.typed").is_file(), package
    assert '"py.typed"' in (ROOT / "pyproject.toml").read_text().split("[tool.setuptools.package-data]")[1]


def test_changelog_has_a_section_for_this_version_or_unreleased_work():
    changelog = (ROOT / "CHANGELOG.md").read_text()
    assert changelog.startswith("# Changelog\n")
    assert f"\n## [{DECLARED_VERSION}]" in changelog


def test_a_script_beside_a_clone_named_slipkit_imports_the_installed_library(tmp_path):
    # The clone (its root, with no __init__.py) and a user folder called like a top-level
    # package, beside the script: both must lose against the installed packages.
    (tmp_path / "slipkit").symlink_to(ROOT, target_is_directory=True)
    (tmp_path / "recognize").mkdir()
    (tmp_path / "script.py").write_text(
        "import execute, recognize, robots, slipkit\n"
        "for package in (slipkit, recognize, execute, robots):\n"
        "    print(package.__file__)\n"
        "print(slipkit.__version__, slipkit.SlipkitError.__module__)\n")
    completed = subprocess.run([sys.executable, "script.py"], cwd=tmp_path, capture_output=True, text=True,
                               timeout=60)
    assert completed.returncode == 0, completed.stderr[-2000:]
    *files, last = completed.stdout.splitlines()
    assert [Path(file).resolve() for file in files] == [ROOT / package / "__init__.py" for package in PACKAGES]
    assert last == f"{DECLARED_VERSION} slipkit.core.errors"
