"""``slipkit simulate --set``: a labelled corpus that ``slipkit evaluate`` scores as it is."""

import json

from slipkit.cli import main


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
