"""``slipkit simulate``: outputs checked before anything is simulated; what it writes,
``slipkit recognize`` reads; ``--set`` makes a labelled corpus that ``slipkit evaluate`` scores as it is."""

import json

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


def test_a_recording_recognize_would_refuse_is_not_written(tmp_path, capsys):
    """Issue 19 (smaller): ``--noise-position 1e6`` wrote positions beyond 1000 m."""
    out = tmp_path / "far.csv"
    assert main(["simulate", "axial", "slip", "-o", str(out), "--noise-position", "1e6"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"slipkit simulate: error: {out}: row ")
    assert "farther than 1000 m from the origin" in err and err.endswith("(not written: recognize would refuse it)\n")
    assert list(tmp_path.iterdir()) == []
    assert main(["simulate", "axial", "slip", "-o", str(out)]) == 0
    assert sorted(path.name for path in tmp_path.iterdir()) == ["far.csv", "far.tongs.json", "far.truth.json"]
    assert main(["recognize", str(out)]) == 0


def test_a_simulated_set_is_a_corpus_evaluate_reads(tmp_path, capsys):
    folder = tmp_path / "corpus"
    assert main(["simulate", "--set", "1", "--dir", str(folder)]) == 0
    truth = json.loads((folder / "truth.json").read_text())
    assert len(truth) == 9 and "truth.json" in capsys.readouterr().out
    for stem, label in truth.items():
        assert json.loads((folder / f"{stem}.truth.json").read_text())["base"] == label["base"]
        assert stem.startswith(f"{label['base']}-{label['interaction']}-")
    assert main(["evaluate", str(folder), "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["n"] == 9 and figures["errors"] == []
