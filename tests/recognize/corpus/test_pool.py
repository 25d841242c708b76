"""The local pool: workers die with their parent whatever ends it (a real ``slipkit recognize
--workers 2`` killed by SIGTERM, SIGHUP or SIGKILL), their number is bounded, and a worker
that dies leaves every other file answered."""

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from recognize.corpus.batch import RecognitionJob, ordered_map
from recognize.corpus.pool import check_workers, max_workers, start_worker, watch_parent
from recognize.exceptions import RecognizeError
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate, write_demonstration


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    folder = tmp_path_factory.mktemp("pool")
    demo = simulate(random_scenario("axial", "slip", np.random.default_rng(3)), seed=3)
    return str(write_demonstration(demo, folder / "door.csv")[0])


def _children(pid: int) -> set[int]:
    found = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.add(int(entry.name))
    return found


def _alive(pid: int) -> bool:
    """Running, not a zombie waiting for a parent to reap it."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")


def _wait_until(condition, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.05)
    return condition()


@pytest.fixture(scope="module")
def corpus(recording, tmp_path_factory):
    """A labelled corpus of 200 links to one recording, for ``slipkit evaluate``."""
    folder = tmp_path_factory.mktemp("corpus")
    for k in range(200):
        (folder / f"door-{k:03d}.csv").symlink_to(recording)
    (folder / "truth.json").write_text(json.dumps({f"door-{k:03d}": {"base": "axial", "interaction": "slip"}
                                                   for k in range(200)}))
    return str(folder)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("command, ending", [
    ("recognize", signal.SIGTERM), ("recognize", signal.SIGHUP), ("recognize", signal.SIGKILL),
    ("evaluate", signal.SIGTERM)], ids=lambda value: getattr(value, "name", value))
def test_no_worker_outlives_a_killed_parent(recording, corpus, command, ending):
    """Issue 19 (2): the parent killed mid-batch; within seconds no worker runs."""
    inputs = [recording] * 400 if command == "recognize" else [corpus]
    command = [sys.executable, "-m", "slipkit.cli", command, "--json", "--workers", "2", *inputs]
    parent = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers = set()
    try:
        assert _wait_until(lambda: len(_children(parent.pid)) == 2, 60), "the two workers did not start"
        workers = _children(parent.pid)
        parent.send_signal(ending)
        parent.wait(10)
        assert _wait_until(lambda: not any(_alive(pid) for pid in workers), 5), \
            f"workers {sorted(pid for pid in workers if _alive(pid))} outlived their parent"
    finally:
        for pid in [parent.pid, *workers]:  # whatever the outcome, this test leaves no process
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
        parent.wait()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="forks")
def test_a_worker_whose_parent_is_gone_ends_itself():
    """The watch of platforms without prctl, and the start-up check: a process started by a
    parent that has already died ends itself with SIGTERM."""
    pid = os.fork()
    if pid == 0:  # the child: its "parent" is a process it never had
        try:
            start_worker(os.getppid() + 1_000_000)
            time.sleep(5)
        finally:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    assert os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGTERM
    pid = os.fork()
    if pid == 0:
        try:
            watch_parent(os.getppid() + 1_000_000, interval_s=0.01)
            time.sleep(5)
        finally:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    assert os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGTERM


def test_workers_are_bounded_by_the_machine(capsys, recording):
    check_workers(max_workers())
    with pytest.raises(RecognizeError, match=rf"--workers {max_workers() + 1}: at most {max_workers()} on this "
                                             r"machine \(4 per CPU core\)"):
        check_workers(max_workers() + 1)
    from slipkit.cli import main

    assert main(["recognize", recording, recording, "--workers", "10000"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1 and "--workers 10000: at most" in captured.err


class DiesOnSecond(RecognitionJob):
    """A job whose second file kills its worker outright (as the out-of-memory killer would)."""

    def __call__(self, path):
        if path.endswith("#2"):
            os.kill(os.getpid(), signal.SIGKILL)
        return {"file": path, "base": "axial"}


def test_a_worker_that_dies_leaves_every_file_answered():
    items = [f"rec#{k}" for k in range(6)]
    answers = list(ordered_map(DiesOnSecond(), items, workers=2))
    assert [answer["file"] for answer in answers] == items
    lost = [answer for answer in answers if "error" in answer]
    assert lost and all("a worker process died" in answer["error"] for answer in lost)
    assert json.dumps(answers)  # plain answers, no exception objects
