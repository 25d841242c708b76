"""Output files are written whole or not at all, readable by others, never in place of a special file,
with no temporary file left behind; and JSON never holds NaN."""

import json
import os
import signal
import stat
import subprocess
import sys

import numpy as np
import pytest

from slipkit.core.errors import SlipkitError
from slipkit.core.files import (
    PART_PREFIX,
    PART_SUFFIX,
    json_ready,
    remove_stale_parts,
    write_atomically,
    write_json_atomically,
)


def test_non_finite_numbers_become_null():
    assert json_ready({"a": [1.0, float("nan")], "b": (float("inf"),), "c": "x"}) == \
        {"a": [1.0, None], "b": [None], "c": "x"}


def test_a_failure_while_writing_keeps_the_old_file(tmp_path):
    target = tmp_path / "result.json"
    write_json_atomically(target, {"base": "axial"})

    def fail_half_way(stream):
        stream.write(b'{"base": "pla')
        raise RuntimeError("disk went away")

    with pytest.raises(RuntimeError):
        write_atomically(target, fail_half_way)
    assert json.loads(target.read_text()) == {"base": "axial"}
    assert os.listdir(tmp_path) == ["result.json"]


def test_files_get_the_usual_permissions(tmp_path):
    target = tmp_path / "page.html"
    mask = os.umask(0o022)
    try:
        write_atomically(target, lambda stream: stream.write(b"<html></html>"))
    finally:
        os.umask(mask)
    assert target.stat().st_mode & 0o777 == 0o644


def test_a_missing_folder_is_a_one_line_error(tmp_path):
    with pytest.raises(SlipkitError, match=r"x\.json: cannot write: folder .* does not exist"):
        write_json_atomically(tmp_path / "missing" / "x.json", {})


def test_a_symbolic_link_is_written_through_to_its_target(tmp_path):
    target = tmp_path / "real.json"
    target.write_text("{}")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    write_json_atomically(link, {"base": "planar"})
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert json.loads(target.read_text()) == {"base": "planar"}


def test_a_dangling_symbolic_link_creates_its_target(tmp_path):
    link = tmp_path / "link.json"
    link.symlink_to(tmp_path / "new.json")
    write_json_atomically(link, [1])
    assert link.is_symlink() and json.loads((tmp_path / "new.json").read_text()) == [1]


def test_a_fifo_is_refused_and_kept(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(SlipkitError, match=r"pipe: cannot write: is a FIFO, not a regular file"):
        write_json_atomically(fifo, {})
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert os.listdir(tmp_path) == ["pipe"]


def test_a_device_and_a_folder_are_refused():
    with pytest.raises(SlipkitError, match=r"/dev/null: cannot write: is a device"):
        write_json_atomically("/dev/null", {})
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    with pytest.raises(SlipkitError, match=r"cannot write: is a folder"):
        write_json_atomically(os.getcwd(), {})


@pytest.mark.parametrize("path", ["", "  "])
def test_an_empty_path_is_refused(path):
    with pytest.raises(SlipkitError, match="empty path"):
        write_json_atomically(path, {})


def test_a_path_of_the_wrong_type_is_refused():
    with pytest.raises(SlipkitError, match="expected a file path, got ndarray"):
        write_json_atomically(np.array([1.0]), {})


def _dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def test_stale_parts_of_dead_writers_are_removed_by_the_next_write(tmp_path):
    stale = tmp_path / f"{PART_PREFIX}{_dead_pid()}-abc123{PART_SUFFIX}"
    alive = tmp_path / f"{PART_PREFIX}{os.getpid()}-def456{PART_SUFFIX}"
    foreign = tmp_path / ".slipkit-notours.part"
    for part in (stale, alive, foreign):
        part.write_bytes(b"x" * 100)
    write_json_atomically(tmp_path / "out.json", {})
    assert sorted(os.listdir(tmp_path)) == sorted([alive.name, foreign.name, "out.json"])
    assert remove_stale_parts(str(tmp_path)) == []


SLOW_WRITER = """
import sys, time
from slipkit.core.files import write_atomically
def slowly(stream):
    stream.write(b"x" * 1000); stream.flush()
    print("writing", flush=True)
    time.sleep(60)
write_atomically(sys.argv[1], slowly)
"""


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_no_part_is_left_when_a_signal_ends_the_write(tmp_path, signum):
    target = tmp_path / "big.html"
    writer = subprocess.Popen([sys.executable, "-c", SLOW_WRITER, str(target)], stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True)
    try:
        assert writer.stdout.readline() == "writing\n"
        assert len(os.listdir(tmp_path)) == 1  # the part, while writing
        writer.send_signal(signum)
        writer.wait(timeout=30)
    finally:
        writer.kill()
        writer.wait()
    assert writer.returncode != 0
    assert os.listdir(tmp_path) == []
