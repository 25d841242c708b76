"""Recognition benchmark: accuracy on simulated and real recordings, and speed.

    python benchmarks/recognition.py [--per-model 20] [--seed 2026] [--plot confusion.png]

Sets (each ``--per-model`` recordings of each of the nine models, seeded):
- nominal: realistic random constraints at 200 Hz (recognize.simulate.random_scenario);
- faults: the same kind with 5 % dropouts and 3 marker glitches per recording;
- envelope: the hard operating envelope (short, slow, noisy, small, subtle slip).
Then every recording in tests/data/real/ against its truth.json, and the
time of ``recognize`` (reading excluded) on 5 s, 200 Hz recordings and how it
grows with length. Run by hand; nothing here is a test.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from collections import Counter
from pathlib import Path

import numpy as np

from recognize.geometry import DEFAULT_TONGS
from recognize.models import MODEL_KEYS
from recognize.recognizer import recognize
from recognize.recording import read_recording, recording_from_columns
from recognize.simulate import random_scenario, simulate

REAL = Path(__file__).resolve().parents[1] / "tests" / "data" / "real"


def _angle_deg(a, b):
    return float(np.degrees(np.arccos(np.clip(abs(np.dot(a, b)), 0.0, 1.0))))


def _errors(truth, result):
    """Axis (deg) and centre (m) errors of a correctly based axial/prismatic/planar result."""
    p, truth = result["parameters"], {**truth, **truth["parameters"]}
    if result["base"] != truth["base"]:
        return None, None
    if truth["base"] == "axial":
        return _angle_deg(truth["axis"], p["axis"]), float(np.linalg.norm(np.subtract(truth["center"], p["center"])))
    key = "direction" if truth["base"] == "prismatic" else "normal"
    return _angle_deg(truth[key], p[key]), None


def run_set(name, per_model, seed, faults=False, envelope=False):
    rng = np.random.default_rng(seed)
    confusion, axis_errors, centre_errors, times = Counter(), [], [], []
    for key in MODEL_KEYS:
        base, interaction = key.split("/")
        for _ in range(per_model):
            scenario = random_scenario(base, interaction, rng, envelope=envelope)
            if faults:
                scenario = dataclasses.replace(scenario, dropout_fraction=0.05, glitches=3)
            demo = simulate(scenario, seed=int(rng.integers(2**31)))
            recording = recording_from_columns(demo.columns, DEFAULT_TONGS)
            start = time.perf_counter()
            result = recognize(recording).result
            times.append(time.perf_counter() - start)
            confusion[(key, f"{result['base']}/{result['interaction']}")] += 1
            axis_error, centre_error = _errors(demo.truth, result)
            if axis_error is not None:
                axis_errors.append(axis_error)
            if centre_error is not None:
                centre_errors.append(centre_error)
    return {"name": name, "confusion": confusion, "axis_deg": axis_errors, "centre_m": centre_errors,
            "times_s": times, "n": per_model * len(MODEL_KEYS)}


def scores(confusion):
    total = sum(confusion.values())
    base = sum(n for (t, g), n in confusion.items() if t.split("/")[0] == g.split("/")[0])
    overall = sum(n for (t, g), n in confusion.items() if t == g)
    slip_true = sum(n for (t, g), n in confusion.items() if t.endswith("/slip"))
    slip_hit = sum(n for (t, g), n in confusion.items() if t.endswith("/slip") and g.endswith("/slip"))
    return base / total, overall / total, slip_hit / max(slip_true, 1)


def print_set(report):
    confusion = report["confusion"]
    base, overall, slip = scores(confusion)
    print(f"\n## {report['name']} ({report['n']} recordings)")
    print("truth \\ recognized  " + " ".join(f"{k.replace('/', ' ')[:9]:>9}" for k in MODEL_KEYS) + "    other")
    for truth in MODEL_KEYS:
        row = [confusion[(truth, k)] for k in MODEL_KEYS]
        other = sum(n for (t, g), n in confusion.items() if t == truth and g not in MODEL_KEYS)
        print(f"{truth:<20}" + " ".join(f"{n:>9}" for n in row) + f" {other:>8}")
    t = np.array(report["times_s"]) * 1e3
    print(f"base accuracy {base:.3f}   overall accuracy {overall:.3f}   slip true-positive rate {slip:.3f}")
    print(f"median axis error {np.median(report['axis_deg']):.2f} deg   median centre error "
          f"{np.median(report['centre_m']) * 1e3:.1f} mm   recognize: median {np.median(t):.1f} ms "
          f"(p10 {np.percentile(t, 10):.1f}, p90 {np.percentile(t, 90):.1f})")


def run_real():
    truth = json.loads((REAL / "truth.json").read_text())
    rows, base_ok, both_ok, labelled = [], 0, 0, 0
    for stem, label in sorted(truth.items()):
        result = recognize(read_recording(REAL / f"{stem}.csv")).result
        base_ok += result["base"] == label["base"]
        if label["interaction"] is not None:
            labelled += 1
            both_ok += result["base"] == label["base"] and result["interaction"] == label["interaction"]
        if result["base"] != label["base"] or result["interaction"] != label["interaction"]:
            rows.append(f"  {stem}: truth {label['base']}/{label['interaction']}, "
                        f"got {result['base']}/{result['interaction']}")
    print(f"\n## real recordings ({len(truth)} in {REAL})")
    print(f"base right on {base_ok}/{len(truth)}; base and interaction right on {both_ok}/{labelled} "
          f"of those with orientation")
    print("\n".join(rows) if rows else "  every recording right")


def run_timing(seed):
    print("\n## time of recognize() on one core (reading excluded), axial/slip with pads, 200 Hz")
    rng = np.random.default_rng(seed)
    for duration in (2.5, 5.0, 10.0, 20.0):
        samples = []
        for _ in range(5):
            scenario = dataclasses.replace(random_scenario("axial", "slip", rng), duration_s=duration)
            recording = recording_from_columns(simulate(scenario, seed=int(rng.integers(2**31))).columns,
                                               DEFAULT_TONGS)
            recognize(recording)  # warm
            start = time.perf_counter()
            for _ in range(5):
                recognize(recording)
            samples.append((time.perf_counter() - start) / 5)
        ms = np.array(samples) * 1e3
        print(f"  {duration:5.1f} s ({int(duration * 200)} samples): median {np.median(ms):.1f} ms "
              f"(min {ms.min():.1f}, max {ms.max():.1f}) over 5 recordings x 5 runs")


def plot_confusion(reports, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, len(reports), figsize=(5.2 * len(reports), 5))
    for ax, report in zip(np.atleast_1d(axes), reports):
        matrix = np.array([[report["confusion"][(t, g)] for g in MODEL_KEYS] for t in MODEL_KEYS])
        ax.imshow(matrix, cmap="Blues")
        for i in range(len(MODEL_KEYS)):
            for j in range(len(MODEL_KEYS)):
                if matrix[i, j]:
                    ax.text(j, i, matrix[i, j], ha="center", va="center",
                            color="white" if matrix[i, j] > matrix.max() / 2 else "black", fontsize=8)
        labels = [k.replace("/", "\n") for k in MODEL_KEYS]
        ax.set_xticks(range(9), labels, fontsize=7)
        ax.set_yticks(range(9), [k for k in MODEL_KEYS], fontsize=7)
        base, overall, slip = scores(report["confusion"])
        ax.set_title(f"{report['name']}: base {base:.2f}, overall {overall:.2f}", fontsize=9)
        ax.set_xlabel("recognized")
        ax.set_ylabel("truth")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    print(f"\nconfusion matrices drawn to {path}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--per-model", type=int, default=20)
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--plot", metavar="PNG")
    args = parser.parse_args()
    reports = [run_set("nominal", args.per_model, args.seed),
               run_set("faults (5 % dropouts, 3 glitches)", args.per_model, args.seed + 1, faults=True),
               run_set("envelope", args.per_model, args.seed + 2, envelope=True)]
    for report in reports:
        print_set(report)
    run_real()
    run_timing(args.seed + 3)
    if args.plot:
        plot_confusion(reports, args.plot)


if __name__ == "__main__":
    main()
