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
