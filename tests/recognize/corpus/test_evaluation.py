"""Scoring a labelled corpus: ``slipkit evaluate`` against figures counted here, independently,
from ``slipkit recognize --json`` on the same recordings; the truth file's checks; the report."""

import base64
import dataclasses
import io
import json
import re
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from recognize.corpus.evaluation import confusion_labels, parameter_errors, read_truth, source_of
from recognize.exceptions import RecognizeError
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate, write_demonstration
from slipkit.cli import main

# stem: (simulated base, interaction, columns, label written in the truth file).
# Some labels are wrong on purpose, so that the corpus has misses of both kinds.
CORPUS = {
    "labA-door-001": ("axial", "slip", "pads", ("axial", "slip")),
    "labA-door-002": ("axial", "rigid", "pads", ("axial", "rigid")),
    "labA-door-003": ("axial", "slip", "pads", ("axial", "rigid")),        # interaction miss
    "labB-drawer-001": ("prismatic", "rigid", "pads", ("prismatic", "rigid")),
    "labB-drawer-002": ("prismatic", "free", "pads", ("axial", "free")),   # base miss
    "labB-drawer-003": ("prismatic", "slip", "pads", ("prismatic", "slip")),
    "labC-wipe-001": ("planar", "free", "pads", ("planar", None)),         # interaction unknown
    "labC-log-001": ("axial", "rigid", "position_only", ("axial", None)),  # nothing but positions
}


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    folder = tmp_path_factory.mktemp("labelled")
    rng = np.random.default_rng(21)
    truth = {}
    for k, (stem, (base, interaction, columns, label)) in enumerate(CORPUS.items()):
        scenario = random_scenario(base, interaction, rng)
        demo = simulate(dataclasses.replace(scenario, columns=columns), seed=k)
        write_demonstration(demo, folder / f"{stem}.csv")
        truth[stem] = {"base": label[0], "interaction": label[1], "source": "simulated"}
        if label[0] == base:
            truth[stem]["parameters"] = demo.truth["parameters"]
    (folder / "truth.json").write_text(json.dumps(truth))
    (folder / "unlabelled-001.csv").write_text((folder / "labA-door-001.csv").read_text())
    return folder, truth


@pytest.fixture(scope="module")
def results(corpus):
    """stem -> result of ``slipkit recognize --json``, one recording at a time."""
    import contextlib

    folder, truth = corpus
    out = {}
    for stem in truth:
        stream = io.StringIO()
        with contextlib.redirect_stdout(stream):
            assert main(["recognize", "--json", str(folder / f"{stem}.csv")]) == 0
        out[stem] = json.loads(stream.getvalue())
    return out


def _evaluate_json(argv, capsys):
    status = main(["evaluate", *argv, "--json"])
    return status, json.loads(capsys.readouterr().out)


def _angle(a, b):
    a, b = np.asarray(a) / np.linalg.norm(a), np.asarray(b) / np.linalg.norm(b)
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b)), abs(a @ b)))


def test_figures_match_an_independent_count(corpus, results, capsys):
    folder, truth = corpus
    status, figures = _evaluate_json([str(folder)], capsys)
    assert status == 0 and figures["errors"] == []
    recognized = {s: (r["base"], r["interaction"]) for s, r in results.items()}
    labels = {s: (t["base"], t["interaction"]) for s, t in truth.items()}
    assert figures["n"] == len(CORPUS) == 8
    assert figures["base_accuracy"] == pytest.approx(
        np.mean([recognized[s][0] == labels[s][0] for s in truth]))
    both = [s for s in truth if labels[s][1] is not None]
    assert figures["interaction_labelled"] == len(both) == 6
    assert figures["overall_accuracy"] == pytest.approx(np.mean([recognized[s] == labels[s] for s in both]))
    slips = [s for s in truth if labels[s][1] == "slip"]
    assert figures["slip_tpr"] == pytest.approx(np.mean([recognized[s][1] == "slip" for s in slips]))
    # The wrong labels are misses; the rest is recognized as simulated.
    assert recognized["labA-door-003"] == ("axial", "slip") and recognized["labB-drawer-002"][0] == "prismatic"
    missed = {m["stem"] for m in figures["misses"]}
    assert {"labA-door-003", "labB-drawer-002"} <= missed
    assert missed == {s for s in truth if recognized[s][0] != labels[s][0]
                      or (labels[s][1] is not None and recognized[s] != labels[s])}


def test_confusion_matrix_rows_are_truth(corpus, results, capsys):
    folder, truth = corpus
    _, figures = _evaluate_json([str(folder)], capsys)
    def name(answer):
        return answer["base"] + ("/" + answer["interaction"] if answer["interaction"] else "")

    pairs = Counter((name(label), name(results[stem])) for stem, label in truth.items())
    labels, counts = figures["confusion"]["labels"], np.array(figures["confusion"]["counts"])
    assert labels[:3] == ["axial/rigid", "axial/slip", "axial/free"] and "axial" in labels  # the position log
    assert labels.index("axial") == 3 and "planar" in labels and "prismatic" not in labels
    assert counts.sum() == len(truth)
    for (t, g), n in pairs.items():
        assert counts[labels.index(t), labels.index(g)] == n


def test_runner_up_is_the_second_ranked_model(corpus, results, capsys):
    folder, _ = corpus
    _, figures = _evaluate_json([str(folder)], capsys)
    misses = {m["stem"]: m for m in figures["misses"]}
    # Interaction miss: the chosen base's most probable interaction other than the one chosen.
    door = results["labA-door-003"]
    others = {m: p for m, p in door["probabilities"].items() if m != door["interaction"]}
    best = max(others, key=others.get)
    assert misses["labA-door-003"]["runner_up"] == {"label": f"axial/{best}", "probability": others[best]}
    # Base miss: the base with the fewest exceedances after the chosen one.
    drawer = results["labB-drawer-002"]
    totals = {b: c["total"] for b, c in drawer["evidence"]["base_counts"].items() if b != drawer["base"]}
    second = min(totals, key=totals.get)
    assert misses["labB-drawer-002"]["runner_up"]["label"] == second
    assert misses["labB-drawer-002"]["runner_up"]["exceedances"] == totals[second]


def test_per_source_and_parameter_errors(corpus, results, capsys):
    folder, truth = corpus
    _, figures = _evaluate_json([str(folder)], capsys)
    assert set(figures["per_source"]) == {"labA-door", "labB-drawer", "labC-wipe", "labC-log"}
    for source, scores in figures["per_source"].items():
        stems = [s for s in truth if s.rsplit("-", 1)[0] == source]
        assert scores["n"] == len(stems)
        assert scores["base_accuracy"] == pytest.approx(
            np.mean([results[s]["base"] == truth[s]["base"] for s in stems]))
    # Axis errors: the sign-free angle, recomputed with a different formula (atan2).
    axis_errors = []
    for stem, label in truth.items():
        result = results[stem]
        if "parameters" in label and result["base"] == label["base"]:
            key = {"axial": "axis", "prismatic": "direction", "planar": "normal"}[label["base"]]
            axis_errors.append(_angle(label["parameters"][key], result["parameters"][key]))
    assert figures["axis_error_deg"]["n"] == len(axis_errors) == 7  # all but the mislabelled base
    assert figures["axis_error_deg"]["median"] == pytest.approx(np.median(axis_errors), abs=1e-6)
    assert figures["axis_error_deg"]["max"] == pytest.approx(max(axis_errors), abs=1e-6)
    centres = [np.linalg.norm(np.subtract(truth[s]["parameters"]["center"], results[s]["parameters"]["center"]))
               for s in truth if truth[s]["base"] == "axial" == results[s]["base"]]
    assert figures["centre_error_m"]["n"] == len(centres) == 4
    assert figures["centre_error_m"]["median"] == pytest.approx(np.median(centres))


def test_parameter_errors_closed_form():
    tilt = Rotation.from_rotvec([0.0, np.radians(30.0), 0.0]).apply([0.0, 0.0, 1.0])
    label = {"base": "axial", "interaction": "slip",
             "parameters": {"axis": [0, 0, 2], "center": [1, 2, 3], "slip_axis": [1, 0, 0]}}
    result = {"base": "axial", "parameters": {"axis": list(-tilt), "center": [1, 2, 3.5], "slip_axis": [0, 1, 0]}}
    errors = parameter_errors(label, result)
    assert errors["axis_error_deg"] == pytest.approx(30.0)  # the sign of an axis carries no meaning
    assert errors["centre_error_m"] == pytest.approx(0.5)
    assert errors["slip_axis_error_deg"] == pytest.approx(90.0)
    assert parameter_errors(label, {**result, "base": "planar"}) == dict.fromkeys(errors)


def test_sources_and_labels():
    assert source_of("mechanisms_iros_2010-dishwasher-001") == "mechanisms_iros_2010-dishwasher"
    assert source_of("kitchen-M2U00389") == "kitchen" and source_of("alone") == "alone"
    assert confusion_labels([("prismatic", "axial/rigid")])[3:8] == [
        "prismatic/rigid", "prismatic/slip", "prismatic/free", "prismatic", "planar/rigid"]


@pytest.mark.parametrize("text, message", [
    ("[1, 2]", "expected an object of file stems"),
    ('{"a-1": {"base": "axial"}}', "'a-1': missing key 'interaction' (null where unknown)"),
    ('{"a-1": {"base": "hinge", "interaction": null}}', "'a-1': 'base' must be one of axial, prismatic, planar"),
    ('{"a-1": {"base": "axial", "interaction": null, "parameters": {"axis": [0, 1]}}}',
     "'a-1': parameters 'axis' must be three numbers"),
    ("{", "not JSON"),
])
def test_bad_truth_is_one_line(tmp_path, text, message):
    path = tmp_path / "truth.json"
    path.write_text(text)
    with pytest.raises(RecognizeError) as error:
        read_truth(path)
    assert str(error.value).startswith(f"{path}: ") and message in str(error.value)
    assert "\n" not in str(error.value)


def test_unreadable_recording_is_reported_and_left_out(corpus, tmp_path, capsys):
    folder, truth = corpus
    broken = {**truth, "labD-ghost-001": {"base": "axial", "interaction": None}}
    truth_path = tmp_path / "truth.json"
    truth_path.write_text(json.dumps(broken))
    status, figures = _evaluate_json([str(folder), "--truth", str(truth_path), "--workers", "2"], capsys)
    assert status == 2 and figures["n"] == len(truth)
    assert [e["file"] for e in figures["errors"]] == [str(folder / "labD-ghost-001.csv")]


def test_text_output_names_the_figures_and_misses(corpus, capsys):
    folder, _ = corpus
    assert main(["evaluate", str(folder)]) == 0
    text = capsys.readouterr().out
    assert "confusion matrix (rows truth, columns recognized)" in text
    assert re.search(r"overall accuracy \d\.\d{3} \(of 6 with interaction labelled\)", text)
    assert re.search(r"labA-door-003: truth axial/rigid, recognized axial/slip, runner-up axial/\w+ \(P 0\.\d\d\)",
                     text)
    assert "labB-drawer" in text.split("per source:")[1]


def test_report_is_one_page_with_matrix_and_evidence_links(corpus, tmp_path, capsys):
    import matplotlib.image

    folder, truth = corpus
    # Three recordings (a hit and both kinds of miss): each evidence plot takes a while to draw.
    truth = {stem: truth[stem] for stem in ("labA-door-001", "labA-door-003", "labB-drawer-002")}
    (tmp_path / "truth.json").write_text(json.dumps(truth))
    page = tmp_path / "report" / "corpus.html"
    page.parent.mkdir()
    assert main(["evaluate", str(folder), "--truth", str(tmp_path / "truth.json"), "--report", str(page),
                 "--workers", "2"]) == 0
    text = page.read_text()
    (picture,) = re.findall(r'<img alt="confusion matrix" src="data:image/png;base64,([A-Za-z0-9+/=]+)">', text)
    image = matplotlib.image.imread(io.BytesIO(base64.b64decode(picture)), format="png")
    assert image.shape[0] > 200 and image.shape[1] > 200
    links = re.findall(r'<tr><td>([^<]+)</td>.*?<a href="([^"]+)">evidence</a>', text)
    assert sorted(stem for stem, _ in links) == sorted(truth)
    for stem, href in links:
        assert href == f"corpus.evidence/{stem}.evidence.png"
        assert (page.parent / href).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert text.count('<span class="miss">') == 2 and text.count('<span class="ok">') == 1


def test_truth_error_carries_file_and_stem(tmp_path):
    path = tmp_path / "truth.json"
    path.write_text('{"a-1": {"base": "axial", "interaction": "slippy"}}')
    with pytest.raises(RecognizeError) as error:
        read_truth(path)
    assert (error.value.file, error.value.key) == (str(path), "a-1")


def test_real_corpus_scored_like_its_recognitions(capsys):
    real = Path(__file__).resolve().parents[2] / "data" / "real"
    truth = json.loads((real / "truth.json").read_text())
    status, figures = _evaluate_json([str(real), "--workers", "2"], capsys)
    assert status == 0 and figures["n"] == len(truth) == 36
    assert main(["recognize", "--json", "--workers", "2", *(str(real / f"{stem}.csv") for stem in truth)]) == 0
    results = {Path(r["file"]).stem: r for r in map(json.loads, capsys.readouterr().out.splitlines())}
    base = [results[s]["base"] == t["base"] for s, t in truth.items()]
    labelled = [s for s, t in truth.items() if t["interaction"] is not None]
    overall = [(results[s]["base"], results[s]["interaction"]) == (truth[s]["base"], truth[s]["interaction"])
               for s in labelled]
    assert figures["base_accuracy"] == pytest.approx(np.mean(base))
    assert figures["interaction_labelled"] == len(labelled) and figures["overall_accuracy"] == pytest.approx(
        np.mean(overall))
    assert len(figures["misses"]) == base.count(False) + overall.count(False) - sum(
        1 for s in labelled if results[s]["base"] != truth[s]["base"])
    assert set(figures["per_source"]) == {s.rsplit("-", 1)[0] for s in truth}
    assert sum(scores["n"] for scores in figures["per_source"].values()) == 36
