"""Recognition on the real recordings in tests/data/real/ (TUM articulation data,
labelled by others, 36 distinct recordings): accuracy per source, the rigid
markers of the camera-tracked kitchen fronts decided by evidence with a margin
(not by the tie-break), and no wrong answer called clear."""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

import pytest

from recognize.readers.recording import read_recording
from recognize.recognizer import recognize

REAL = Path(__file__).resolve().parents[1] / "data" / "real"
TRUTH = json.loads((REAL / "truth.json").read_text())


def _source(stem):
    return "kitchen" if stem.startswith("kitchen-") else stem.split("-")[-2]


@pytest.fixture(scope="module")
def results():
    return {stem: recognize(read_recording(REAL / f"{stem}.csv")).result.to_dict() for stem in TRUTH}


def test_the_corpus_is_36_distinct_recordings():
    contents = {(REAL / f"{stem}.csv").read_bytes() for stem in TRUTH}
    assert len(TRUTH) == len(contents) == 36


def test_base_accuracy_per_source(results):
    right, total = defaultdict(int), defaultdict(int)
    for stem, truth in TRUTH.items():
        total[_source(stem)] += 1
        right[_source(stem)] += results[stem]["base"] == truth["base"]
    assert set(total) == {"dishwasher", "drawer", "left_door", "right_door", "kitchen"}
    for source in total:
        assert right[source] / total[source] >= 0.95, (source, right[source], total[source])


def test_kitchen_fronts_are_rigid_by_evidence_with_a_margin(results):
    kitchen = [stem for stem in TRUTH if TRUTH[stem]["interaction"] is not None]
    assert len(kitchen) == 6
    for stem in kitchen:
        result, confidence = results[stem], results[stem]["confidence"]
        assert (result["base"], result["interaction"]) == (TRUTH[stem]["base"], "rigid"), stem
        assert not confidence["tie"] and confidence["interaction_margin"] > 0.5, (stem, confidence)
        # not the 1/3, 1/3, 1/3 of a tie: the tongs' turn (or stillness) decides
        assert max(result["probabilities"].values()) > 0.8, (stem, result["probabilities"])


def test_no_wrong_answer_is_called_clear(results):
    for stem, truth in TRUTH.items():
        result = results[stem]
        wrong = result["base"] != truth["base"] or (
            truth["interaction"] is not None and result["interaction"] != truth["interaction"])
        assert not wrong or result["confidence"]["ambiguous"], stem
