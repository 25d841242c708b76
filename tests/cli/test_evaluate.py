"""``slipkit evaluate`` as a terminal shows it: the progress bar finishes."""

import io
import json
import re

import pytest

from recognize.simulation.scenario import toaster_door_slip
from recognize.simulation.simulate import simulate, write_demonstration
from slipkit.cli import main


class FakeTerminal(io.StringIO):
    """stderr as a terminal: tqdm draws its bar here, ``\\r`` between updates."""

    def isatty(self) -> bool:
        return True


def last_bar_count(text: str) -> tuple[int, int]:
    """(done, total) of the bar's last drawn state."""
    counts = re.findall(r"(\d+)/(\d+) \[", text)
    assert counts, f"no progress bar drawn: {text!r}"
    done, total = counts[-1]
    return int(done), int(total)


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    folder = tmp_path_factory.mktemp("corpus")
    truth = {}
    for seed in range(3):
        stem = f"door-{seed:03d}"
        write_demonstration(simulate(toaster_door_slip(), seed=seed), folder / f"{stem}.csv")
        truth[stem] = {"base": "axial", "interaction": "slip"}
    (folder / "truth.json").write_text(json.dumps(truth))
    return folder


@pytest.mark.parametrize("report", [False, True])
def test_progress_bar_ends_at_the_total(corpus, tmp_path, monkeypatch, capsys, report):
    terminal = FakeTerminal()
    monkeypatch.setattr("sys.stderr", terminal)
    argv = ["evaluate", str(corpus)] + (["--report", str(tmp_path / "report.html")] if report else [])
    assert main(argv) == 0
    assert last_bar_count(terminal.getvalue()) == (3, 3)
    assert "recordings 3" in capsys.readouterr().out
