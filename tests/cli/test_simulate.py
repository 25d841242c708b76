"""``slipkit simulate``: outputs checked before anything is simulated; what it writes,
``slipkit recognize`` reads."""

import pytest

from slipkit.cli import main


@pytest.mark.parametrize("flags, message", [
    (["axial", "slip", "-o", ""], "-o: empty path"),
    (["axial", "slip", "-o", "/dev/null"], "/dev/null: cannot write: is a device"),
    (["axial", "slip", "-o", "/"], "/: cannot write: is a folder"),
    (["--set", "1", "--dir", "/dev/null"], "--dir /dev/null: is not a folder"),
    (["--set", "1", "--dir", ""], "--dir: empty path"),
])
def test_outputs_are_checked_before_simulating(capsys, monkeypatch, flags, message):
    """Issue 19 (6)."""
    from recognize.simulation import simulate

    monkeypatch.setattr(simulate, "simulate", lambda *a, **k: pytest.fail("simulated before checking"))
    assert main(["simulate", *flags]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert captured.err.startswith(f"slipkit simulate: error: {message}")
