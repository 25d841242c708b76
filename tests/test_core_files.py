"""Output files are written whole or not at all, readable by others, and JSON never holds NaN."""

import json
import os

import pytest

from slipkit.core.errors import SlipkitError
from slipkit.core.files import json_ready, write_atomically, write_json_atomically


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
