"""``slipkit recognize`` as a user runs it: summaries, JSON Lines, batches
with bad inputs, output files, and one-line errors with exit status 2."""

import json
import subprocess
import sys

import numpy as np
import pytest

from recognize.simulate import random_scenario, simulate, write_demonstration
from slipkit.cli import main


@pytest.fixture(scope="module")
def door_csv(tmp_path_factory):
    folder = tmp_path_factory.mktemp("recordings")
    demo = simulate(random_scenario("axial", "slip", np.random.default_rng(7)), seed=7)
    csv_path, _, _ = write_demonstration(demo, folder / "door.csv")
    return csv_path


def test_summary_names_model_parameters_and_evidence(door_csv, capsys):
    assert main(["recognize", str(door_csv)]) == 0
    text = capsys.readouterr().out
    assert f"{door_csv}: axial / slip" in text
    for piece in ("hinge axis", "slip axis", "P combined", "E_r>r_SE", "mu_k"):
        assert piece in text


def test_json_lines_batch_goes_on_past_bad_recordings(door_csv, tmp_path, capsys):
    broken = tmp_path / "broken.csv"
    broken.write_text("t,x,y,z\n0,1,2\n")
    missing = tmp_path / "missing.csv"
    status = main(["recognize", "--json", str(broken), str(door_csv), str(missing)])
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert status == 2
    assert [line["file"] for line in lines] == [str(broken), str(door_csv), str(missing)]
    assert "error" in lines[0] and "broken.csv" in lines[0]["error"]
    assert "error" in lines[2] and "missing.csv" in lines[2]["error"]
    good = lines[1]
    assert (good["base"], good["interaction"]) == ("axial", "slip")
    assert set(good["probabilities"]) == {"rigid", "slip", "free"}
    assert {"axis", "center", "radius", "slip_axis"} <= set(good["parameters"])


def test_output_file_holds_the_contract_result(door_csv, tmp_path):
    out = tmp_path / "result.json"
    assert main(["recognize", str(door_csv), "-o", str(out)]) == 0
    result = json.loads(out.read_text())
    assert {"base", "interaction", "parameters", "probabilities"} <= set(result)
    assert sum(result["probabilities"].values()) == pytest.approx(1.0)


def test_bad_setting_is_one_line_and_status_2(door_csv):
    completed = subprocess.run([sys.executable, "-m", "slipkit.cli", "recognize", str(door_csv),
                                "--set", "no_such_setting=3"], capture_output=True, text=True)
    assert completed.returncode == 2
    assert completed.stderr.count("\n") == 1 and "no_such_setting" in completed.stderr
    assert "Traceback" not in completed.stderr


def test_unreadable_recording_has_no_traceback(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,y,z\n0,0,0,0\n0.1,abc,0,0\n")
    completed = subprocess.run([sys.executable, "-m", "slipkit.cli", "recognize", str(bad)],
                               capture_output=True, text=True)
    assert completed.returncode == 2
    assert "Traceback" not in completed.stderr
    assert "bad.csv" in completed.stderr and "row" in completed.stderr


def test_summary_prints_the_engaged_part_and_the_confidence(door_csv, capsys):
    assert main(["recognize", str(door_csv)]) == 0
    text = capsys.readouterr().out
    assert "engaged: " in text and "(from the grip force)" in text
    assert "confidence: " in text and "base margin" in text and "interaction margin" in text


def test_engaged_interval_given_by_hand(door_csv, tmp_path, capsys):
    out = tmp_path / "door.result.json"
    assert main(["recognize", str(door_csv), "--engaged", "1.0", "3.5", "-o", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["engaged"] == {"t_start": 1.0, "t_end": 3.5, "method": "given"}
    t = np.asarray(result["demonstration"]["t"])
    assert t.min() >= 1.0 and t.max() <= 3.5
    assert "1.00 to 3.50 s (as given)" in capsys.readouterr().out


def test_engaged_interval_outside_the_recording_is_one_line_and_status_2(door_csv, capsys):
    assert main(["recognize", str(door_csv), "--engaged", "50", "60"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "door.csv" in err[0] and "--engaged 50.0 60.0" in err[0]
