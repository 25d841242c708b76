"""How well recognition does on a labelled corpus: the figures of ``slipkit evaluate``.

A truth file (JSON) maps each recording's file stem to its labels::

    {"door-001": {"base": "axial", "interaction": "slip",
                  "parameters": {"axis": [0, 0, 1], "center": [0.6, 0.4, 0.9], "slip_axis": [0, 0, 1]}},
     "drawer-004": {"base": "prismatic", "interaction": null}}

``base`` and ``interaction`` are null where unknown (a log without orientation cannot
say its interaction); ``parameters`` is optional and uses the result's names (contract
§3); other keys are ignored. :func:`evaluate` compares results against it.

Definitions (as the recognition benchmark counts them):

- base accuracy: right base, over the recordings whose base is labelled;
- overall accuracy: right base and interaction, over those whose base and interaction are
  both labelled;
- slip true-positive rate: recognized interaction slip, over those labelled slip;
- axis error: the angle (deg, sign-free) between the true and recognized axis, direction
  or normal, where the truth gives it and the base is right; centre error: the distance
  (m) between the true and recognized centre of an axial constraint; slip-axis error
  likewise where both are slip;
- source: the stem before its last ``-`` (``lab-door-007`` comes from ``lab-door``);
- a miss: base wrong, or interaction labelled and wrong. Its runner-up is the model
  recognition ranked second at the step that went wrong: the base with the next-fewest
  exceedances (a base miss), or the chosen base's next most probable interaction;
- the confusion matrix has rows truth and columns recognized, over the recordings whose
  base is labelled; its labels are ``base/interaction``, and the bare ``base`` where the
  interaction is unlabelled or was not recognized (no orientation), each base's labels
  together.
"""

from __future__ import annotations

import json

import numpy as np

from recognize.corpus.reliability import reliability
from recognize.exceptions import RecognizeError
from recognize.readers.tongs import display_name
from slipkit.core.vocabulary import BASES, INTERACTIONS

AXIS_KEYS = {"axial": "axis", "prismatic": "direction", "planar": "normal"}


def read_truth(path) -> dict[str, dict]:
    """The labels of a truth file, checked; one-line errors naming the file and stem."""
    name = display_name(path)
    try:
        with open(path, encoding="utf-8") as stream:
            truth = json.load(stream)
    except OSError as error:
        raise RecognizeError(f"{name}: cannot read: {error.strerror or error}", file=name) from None
    except (ValueError, UnicodeDecodeError) as error:
        raise RecognizeError(f"{name}: not JSON: {error}", file=name) from None
    if not isinstance(truth, dict):
        raise RecognizeError(f"{name}: expected an object of file stems", file=name)
    for stem, label in truth.items():
        _check_label(label, name, stem)
    return truth


def _check_label(label, name: str, stem: str) -> None:
    where = f"{name}: {stem!r}"
    if not isinstance(label, dict):
        raise RecognizeError(f"{where}: expected an object with 'base' and 'interaction'", file=name, key=stem)
    for key, choices in (("base", BASES), ("interaction", INTERACTIONS)):
        if key not in label:
            raise RecognizeError(f"{where}: missing key '{key}' (null where unknown)", file=name, key=stem)
        if label[key] is not None and label[key] not in choices:
            raise RecognizeError(f"{where}: '{key}' must be one of {', '.join(choices)} or null, not {label[key]!r}", file=name, key=stem)
    parameters = label.get("parameters", {})
    if not isinstance(parameters, dict):
        raise RecognizeError(f"{where}: 'parameters' must be an object", file=name, key=stem)
    for key in ("axis", "direction", "normal", "center", "slip_axis"):
        value = parameters.get(key)
        if value is not None and (not isinstance(value, list) or len(value) != 3
                                  or not all(isinstance(v, (int, float)) for v in value)):
            raise RecognizeError(f"{where}: parameters '{key}' must be three numbers", file=name, key=stem)


def source_of(stem: str) -> str:
    """The source of a recording: its stem before the last ``-`` (the stem itself without one)."""
    return stem.rsplit("-", 1)[0]


def model_label(base: str, interaction: str | None) -> str:
    return base if interaction is None else f"{base}/{interaction}"


def confusion_labels(pairs) -> list[str]:
    """Every ``base/interaction`` label, and each bare ``base`` that occurs in ``pairs``."""
    used = {label for pair in pairs for label in pair}
    return [label for base in BASES
            for label in [f"{base}/{m}" for m in INTERACTIONS] + [base]
            if "/" in label or label in used]


def _angle_deg(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    cosine = abs(a @ b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return float(np.degrees(np.arccos(min(cosine, 1.0))))


def parameter_errors(label: dict, result: dict) -> dict:
    """Axis, centre and slip-axis errors where the truth gives them and the base is right."""
    truth, found = label.get("parameters") or {}, result["parameters"]
    errors = {"axis_error_deg": None, "centre_error_m": None, "slip_axis_error_deg": None}
    if result["base"] != label["base"]:
        return errors
    key = AXIS_KEYS[label["base"]]
    if truth.get(key) is not None and key in found:
        errors["axis_error_deg"] = _angle_deg(truth[key], found[key])
    if label["base"] == "axial" and truth.get("center") is not None and "center" in found:
        errors["centre_error_m"] = float(np.linalg.norm(np.subtract(truth["center"], found["center"])))
    if truth.get("slip_axis") is not None and "slip_axis" in found:
        errors["slip_axis_error_deg"] = _angle_deg(truth["slip_axis"], found["slip_axis"])
    return errors


def runner_up(label: dict, result: dict) -> dict | None:
    """The model ranked second at the step that went wrong (None when nothing did)."""
    if label["base"] is not None and result["base"] != label["base"]:
        counts = {base: result["evidence"]["base_counts"][base]["total"] for base in BASES}
        others = [base for base in BASES if base != result["base"]]
        second = min(others, key=lambda base: counts[base])  # ties: the order of BASES
        return {"label": second, "exceedances": counts[second], "chosen_exceedances": counts[result["base"]]}
    if label["interaction"] is not None and result["interaction"] not in (None, label["interaction"]):
        probabilities = result["probabilities"]
        ranked = sorted(INTERACTIONS, key=lambda m: -probabilities[m])  # stable: ties keep fewer DoF first
        second = ranked[1] if ranked[0] == result["interaction"] else ranked[0]
        return {"label": model_label(result["base"], second), "probability": probabilities[second]}
    return None


def _fraction(hits: int, count: int) -> float | None:
    return hits / count if count else None


def _statistics(values: list) -> dict | None:
    values = [v for v in values if v is not None]
    if not values:
        return None
    return {"median": float(np.median(values)), "p90": float(np.percentile(values, 90)),
            "max": float(np.max(values)), "n": len(values)}


def _row(stem: str, label: dict, result: dict) -> dict:
    base_ok = None if label["base"] is None else result["base"] == label["base"]
    labelled = label["base"] is not None and label["interaction"] is not None
    overall_ok = (base_ok and result["interaction"] == label["interaction"]) if labelled else None
    miss = base_ok is False or overall_ok is False
    return {"stem": stem, "source": source_of(stem),
            "truth": None if label["base"] is None else model_label(label["base"], label["interaction"]),
            "recognized": model_label(result["base"], result["interaction"]),
            "base_ok": base_ok, "overall_ok": overall_ok, "miss": miss,
            "slip_truth": label["interaction"] == "slip", "slip_found": result["interaction"] == "slip",
            "probabilities": result.get("probabilities"),
            "probability": (result.get("confidence") or {}).get("probability"),
            "ambiguous": (result.get("confidence") or {}).get("ambiguous"),
            **parameter_errors(label, result),
            "runner_up": runner_up(label, result) if miss else None}


def _scores(rows: list) -> dict:
    base = [row["base_ok"] for row in rows if row["base_ok"] is not None]
    overall = [row["overall_ok"] for row in rows if row["overall_ok"] is not None]
    slip = [row["slip_found"] for row in rows if row["slip_truth"]]
    return {"n": len(rows), "base_accuracy": _fraction(sum(base), len(base)),
            "overall_accuracy": _fraction(sum(overall), len(overall)), "interaction_labelled": len(overall),
            "slip_tpr": _fraction(sum(slip), len(slip)), "slip_labelled": len(slip)}


def evaluate(truth: dict, results: dict) -> dict:
    """The figures of a corpus.

    Args:
        truth: stem -> label (as :func:`read_truth` returns).
        results: stem -> recognition result (contract §3 plus ``evidence``), for the
            stems recognized; stems of ``truth`` missing here are not scored.

    Returns:
        a JSON-ready dictionary: ``n``, ``base_accuracy``, ``overall_accuracy``,
        ``interaction_labelled``, ``slip_tpr``, ``slip_labelled``, ``confusion``
        (``labels``, ``counts``: rows truth), ``axis_error_deg``, ``centre_error_m``,
        ``slip_axis_error_deg`` (``median``, ``p90``, ``max``, ``n``, or None),
        ``per_source`` (source -> the scores), ``misses`` (rows with runner-up),
        ``reliability`` (``recognize.corpus.reliability``: predicted against observed
        accuracy, and where the ambiguous flag fell) and
        ``recordings`` (one row per recording, sorted by stem). Fractions are None
        where nothing is labelled.
    """
    rows = [_row(stem, truth[stem], results[stem]) for stem in sorted(results) if stem in truth]
    figures = _scores(rows)
    pairs = [(row["truth"], row["recognized"]) for row in rows if row["truth"] is not None]
    labels = confusion_labels(pairs)
    counts = np.zeros((len(labels), len(labels)), dtype=int)
    for truth_label, found in pairs:
        counts[labels.index(truth_label), labels.index(found)] += 1
    figures["confusion"] = {"labels": labels, "counts": counts.tolist()}
    for key in ("axis_error_deg", "centre_error_m", "slip_axis_error_deg"):
        figures[key] = _statistics([row[key] for row in rows])
    sources = sorted({row["source"] for row in rows})
    figures["per_source"] = {source: _scores([row for row in rows if row["source"] == source])
                             for source in sources}
    figures["misses"] = [{key: row[key] for key in ("stem", "truth", "recognized", "probabilities", "runner_up")}
                         for row in rows if row["miss"]]
    figures["reliability"] = reliability(rows)
    figures["recordings"] = rows
    return figures
