"""``slipkit view`` and ``slipkit demo``: the page path and the serving time checked before
any work, in one line (``--html ''`` is an error, not a live server)."""

import pytest

from slipkit.cli import main


@pytest.mark.parametrize("command", [["view", "r.json", "t.json"], ["demo"]])
@pytest.mark.parametrize("flags, message", [
    (["--html", ""], "--html: empty path"),
    (["--html", "/dev/null"], "/dev/null: cannot write: is a device, not a regular file (refusing to replace it)"),
    (["--html", "/"], "/: cannot write: is a folder"),
    (["--seconds", "-1"], "--seconds -1: must be a positive number of seconds"),
    (["--seconds", "nan"], "--seconds nan: must be a positive number of seconds"),
])
def test_outputs_and_seconds_are_checked_first(capsys, monkeypatch, command, flags, message):
    """Issue 19 (6) and the smaller list: nothing is read, simulated or served first."""
    from slipkit.viewer import show

    monkeypatch.setattr(show, "view", lambda *a, **k: pytest.fail("served before checking"))
    assert main([*command, *flags]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == f"slipkit {command[0]}: error: {message}\n"
