"""Shell completion (argcomplete): what the shell is offered for a partly typed command line."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def completions(line: str, tmp_path) -> list[str]:
    """The words slipkit offers for ``line`` (the cursor at its end), as bash would ask."""
    out = tmp_path / "completions.txt"
    env = {**os.environ, "_ARGCOMPLETE": "1", "_ARGCOMPLETE_SHELL": "bash", "COMP_LINE": line,
           "COMP_POINT": str(len(line)), "_ARGCOMPLETE_STDOUT_FILENAME": str(out), "_ARGCOMPLETE_IFS": "\n"}
    completed = subprocess.run([sys.executable, "-m", "slipkit.cli"], env=env, capture_output=True, text=True,
                               timeout=120)
    assert completed.returncode == 0, completed.stderr[-2000:]
    return [word.strip() for word in out.read_text().split("\n") if word.strip()]


@pytest.mark.parametrize("line, expected", [("slipkit pl", ["plan"]),
                                            ("slipkit re", ["recognize"]),
                                            ("slipkit plan r.json --strat", ["--strategy"]),
                                            ("slipkit plan r.json --strategy s", ["slip"])])
def test_completion_offers_what_fits(line, expected, tmp_path):
    assert completions(line, tmp_path) == expected


def test_every_command_is_offered(tmp_path):
    from slipkit.cli import build_parser

    commands = next(a for a in build_parser()._actions if a.dest == "command").choices
    offered = completions("slipkit ", tmp_path)
    assert sorted(word for word in offered if not word.startswith("-")) == sorted(commands)


def test_the_readme_says_how_to_turn_it_on():
    lines = [line for line in (ROOT / "README.md").read_text().splitlines() if "register-python-argcomplete" in line]
    assert len(lines) == 1 and 'eval "$(.venv/bin/register-python-argcomplete slipkit)"' in lines[0]
