"""Recognition benchmark: accuracy on simulated and real recordings, and speed.

    python benchmarks/recognition.py [--per-model 20] [--seed 2026] [--plot confusion.png]

Simulated sets (each ``--per-model`` recordings of each of the nine models, seeded):
- nominal: realistic random constraints at 200 Hz (recognize.simulation.scenario.random_scenario);
- faults: the same kind with 5 % dropouts and 3 marker glitches per recording;
- envelope: the hard operating envelope (short, slow, noisy, small, subtle slip);
- realistic: approach and release of 3-8 cm along the tongs' axis, 1-3 mm of slow
  wobble (``random_scenario(realistic=True)``), full pose and pads at 200 Hz;
- realistic position-only: the same at 10 Hz with only the tracked grasp point;
- camera: rigid doors and drawers seen by a marker on the front (pose only, 30 Hz)
  whose orientation lags by 0-100 ms and is scaled by 0.88-1.12.
For the realistic sets also the engaged interval against the simulator's truth.

Real recordings (tests/data/real/, labelled by others), per source, and a
leave-one-source-out figure for the settings that were chosen after looking at
real data (``hinge_max_radius_m``, ``tracker_scale_tolerance``): for each source
held out, each is chosen on a grid by the accuracy on the other sources (ties:
the value nearest the default, which physics set) and the held-out source is
scored with that choice. Sources are the objects (dishwasher, drawer, left
door, right door, kitchen fronts): 36 distinct recordings.

Then the time of ``recognize`` (reading excluded) on 5 s, 200 Hz recordings and
how it grows with length, with the machine's load average. Run by hand;
nothing here is a test.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from collections import Counter
from pathlib import Path

import numpy as np

from recognize.corpus.evaluation import evaluate
from recognize.models import MODEL_KEYS
from recognize.readers.recording import read_recording, recording_from_columns
from recognize.readers.tongs import DEFAULT_TONGS, geometry_from_dict
from recognize.recognizer import recognize
from recognize.settings import Settings
from recognize.simulation.scenario import Noise, random_scenario
from recognize.simulation.simulate import simulate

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


def _camera(scenario, rng):
    """A marker on the front tracked by a camera: pose only, 30 Hz, orientation lag and scale."""
    return dataclasses.replace(scenario, columns="pose_only", rate_hz=30.0, grasp_point_m=(0.0, 0.0, 0.0),
                               orientation_lag_s=rng.uniform(0.0, 0.1), orientation_scale=rng.uniform(0.88, 1.12),
                               noise=Noise(position_m=rng.uniform(0.3e-3, 1e-3), orientation_deg=rng.uniform(0.3, 1.0)))


def run_set(name, per_model, seed, faults=False, envelope=False, realistic=False, position_only=False,
            camera=False):
    rng = np.random.default_rng(seed)
    confusion, axis_errors, centre_errors, times, engaged_errors = Counter(), [], [], [], []
    flagged = Counter()  # (ambiguous, right) -> recordings
    keys = MODEL_KEYS
    if position_only or camera:  # one interaction per base: nothing else differs in positions
        keys = [k for k in MODEL_KEYS if k.endswith("/rigid") and (not camera or not k.startswith("planar"))]
    for key in keys:
        base, interaction = key.split("/")
        for _ in range(per_model * (3 if position_only else 1)):
            scenario = random_scenario(base, interaction, rng, envelope=envelope, realistic=realistic)
            if faults:
                scenario = dataclasses.replace(scenario, dropout_fraction=0.05, glitches=3)
            if position_only:
                scenario = dataclasses.replace(scenario, columns="position_only", rate_hz=10.0)
            if camera:
                scenario = _camera(scenario, rng)
            demo = simulate(scenario, seed=int(rng.integers(2**31)))
            recording = recording_from_columns(demo.columns, geometry_from_dict(demo.geometry, "simulated"))
            start = time.perf_counter()
            result = recognize(recording).result.to_dict()
            times.append(time.perf_counter() - start)
            got = f"{result['base']}/{result['interaction'] if not position_only else interaction}"
            confusion[(key, got)] += 1
            flagged[(result["confidence"]["ambiguous"], got == key)] += 1
            axis_error, centre_error = _errors(demo.truth, result)
            if axis_error is not None:
                axis_errors.append(axis_error)
            if centre_error is not None:
                centre_errors.append(centre_error)
            truth_engaged, found = demo.truth["engaged"], result["engaged"]
            engaged_errors.append(max(abs(found["t_start"] - truth_engaged["t_start"]),
                                      abs(found["t_end"] - truth_engaged["t_end"])))
    return {"name": name, "confusion": confusion, "axis_deg": axis_errors, "centre_m": centre_errors,
            "times_s": times, "n": sum(confusion.values()), "engaged_s": engaged_errors if realistic else None,
            "position_only": position_only, "flagged": flagged}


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
    if report["position_only"]:
        print(f"base accuracy {base:.3f}   (position only: no interaction to recognize)")
    else:
        print(f"base accuracy {base:.3f}   overall accuracy {overall:.3f}   slip true-positive rate {slip:.3f}")
    flagged = report["flagged"]
    wrong = flagged[(True, False)] + flagged[(False, False)]
    print(f"ambiguous: {flagged[(True, True)] + flagged[(True, False)]} recordings, of them wrong "
          f"{flagged[(True, False)]}; of the {wrong} wrong, {flagged[(True, False)]} flagged ambiguous")
    if report["engaged_s"]:
        e = np.array(report["engaged_s"])
        print(f"engaged interval error (larger of start and end): median {np.median(e):.2f} s, "
              f"p75 {np.percentile(e, 75):.2f} s, p90 {np.percentile(e, 90):.2f} s")
    print(f"median axis error {np.median(report['axis_deg']):.2f} deg   median centre error "
          f"{np.median(report['centre_m']) * 1e3:.1f} mm   recognize: median {np.median(t):.1f} ms "
          f"(p10 {np.percentile(t, 10):.1f}, p90 {np.percentile(t, 90):.1f})")


def source_of(stem):
    """The object a real recording shows: identical copies in two sets are one source."""
    if stem.startswith("kitchen-"):
        return "kitchen"
    return stem.split("-")[-2]  # mechanisms_iros_2010-left_door-003 -> left_door


LOSO_GRID = {"hinge_max_radius_m": (0.8, 1.0, 1.5, 2.0, 3.0, 5.0),
             "tracker_scale_tolerance": (0.0, 0.05, 0.1, 0.15, 0.2)}


def _real_outcomes(truth, settings, figures=None):
    """Per stem: (base right, base and interaction right or None without orientation, recognized,
    ambiguous), scored by ``recognize.corpus.evaluation`` as ``slipkit evaluate`` scores them; ``figures``
    (a dict) receives the whole evaluation."""
    results = {stem: recognize(read_recording(REAL / f"{stem}.csv"), settings).result.to_dict() for stem in truth}
    evaluation = evaluate(truth, results)
    if figures is not None:
        figures.update(evaluation)
    return {row["stem"]: (row["base_ok"], row["overall_ok"], row["recognized"],
                          results[row["stem"]]["confidence"]["ambiguous"]) for row in evaluation["recordings"]}


def _accuracy(outcomes, stems):
    """Right answers (base, and interaction where labelled) over the stems."""
    right = sum(outcomes[s][0] + (outcomes[s][1] or 0) for s in stems)
    total = sum(1 + (outcomes[s][1] is not None) for s in stems)
    return right / total


def run_real():
    truth = json.loads((REAL / "truth.json").read_text())
    sources = sorted({source_of(stem) for stem in truth})
    figures = {}
    default = _real_outcomes(truth, Settings(), figures)
    print(f"\n## real recordings ({len(truth)} in tests/data/real), default settings, per source")
    print(f"{'source':<12}{'files':>6}{'base':>9}{'base+interaction':>18}")
    for source in sources:
        stems = [s for s in truth if source_of(s) == source]
        base = sum(default[s][0] for s in stems)
        labelled = [s for s in stems if default[s][1] is not None]
        both = f"{sum(default[s][1] for s in labelled)}/{len(labelled)}" if labelled else "-"
        print(f"{source:<12}{len(stems):>6}{f'{base}/{len(stems)}':>9}{both:>18}")
    wrong = [f"  {s}: truth {truth[s]['base']}/{truth[s]['interaction']}, got {default[s][2]}"
             for s in sorted(truth) if not default[s][0] or default[s][1] is False]
    print("\n".join(wrong) if wrong else "  every recording right")
    ambiguous = sorted(s for s in truth if default[s][3])
    print(f"  flagged ambiguous: {len(ambiguous)}" + (f" ({', '.join(ambiguous)})" if ambiguous else ""))
    print(f"as `slipkit evaluate tests/data/real` reports it: base accuracy {figures['base_accuracy']:.3f} "
          f"({figures['n']} recordings), overall accuracy {figures['overall_accuracy']:.3f} (of "
          f"{figures['interaction_labelled']} with interaction labelled)")
    for miss in figures["misses"]:
        second = miss["runner_up"] or {}
        print(f"  miss {miss['stem']}: truth {miss['truth']}, recognized {miss['recognized']}"
              + (f", runner-up {second['label']}" if second else ""))

    print("\n## leave one source out (settings chosen on the other sources, scored on the held one)")
    defaults = Settings()
    grid = [dict(zip(LOSO_GRID, values)) for values in
            np.array(np.meshgrid(*LOSO_GRID.values(), indexing="ij")).reshape(len(LOSO_GRID), -1).T]
    outcomes = [_real_outcomes(truth, dataclasses.replace(defaults, **choice)) for choice in grid]

    def distance_to_default(choice):
        return sum(abs(v - getattr(defaults, k)) / (max(LOSO_GRID[k]) or 1) for k, v in choice.items())

    held_base, held_both, held_n, held_labelled = 0, 0, 0, 0
    for source in sources:
        held = [s for s in truth if source_of(s) == source]
        train = [s for s in truth if source_of(s) != source]
        best = max(range(len(grid)), key=lambda i: (round(_accuracy(outcomes[i], train), 9),
                                                    -distance_to_default(grid[i])))
        chosen = outcomes[best]
        base = sum(chosen[s][0] for s in held)
        labelled = [s for s in held if chosen[s][1] is not None]
        both = sum(chosen[s][1] for s in labelled)
        held_base, held_n = held_base + base, held_n + len(held)
        held_both, held_labelled = held_both + both, held_labelled + len(labelled)
        setting = ", ".join(f"{k} {v:g}" for k, v in grid[best].items())
        print(f"  held out {source:<11} chosen on the rest: {setting}; held-out base {base}/{len(held)}"
              + (f", base+interaction {both}/{len(labelled)}" if labelled else ""))
    print(f"held-out base accuracy {held_base}/{held_n} = {held_base / held_n:.3f}; base+interaction of the "
          f"rigid-marker (kitchen) recordings {held_both}/{held_labelled}")
    print("sensitivity (each setting on its grid, the other at its default): right answers per source")
    print(f"  {'setting':<28}" + "".join(f"{source:>12}" for source in sources))
    for key, values in LOSO_GRID.items():
        for value in values:
            index = next(i for i, choice in enumerate(grid) if choice[key] == value and all(
                choice[k] == getattr(defaults, k) for k in LOSO_GRID if k != key))
            cells = []
            for source in sources:
                stems = [s for s in truth if source_of(s) == source]
                right = sum(outcomes[index][s][0] + (outcomes[index][s][1] or 0) for s in stems)
                cells.append(f"{right}/{sum(1 + (outcomes[index][s][1] is not None) for s in stems)}")
            print(f"  {f'{key} {value:g}':<28}" + "".join(f"{c:>12}" for c in cells))


def run_timing(seed):
    load = Path("/proc/loadavg").read_text().split()[:3] if Path("/proc/loadavg").exists() else ["?"]
    print("\n## time of recognize() on one core (reading excluded), axial/slip with pads, 200 Hz, "
          f"full catalogue (load average {' '.join(load)} at the start)")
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
               run_set("envelope", args.per_model, args.seed + 2, envelope=True),
               run_set("realistic (approach, release, wobble; pose and pads, 200 Hz)", args.per_model,
                       args.seed + 4, realistic=True),
               run_set("realistic position-only (10 Hz)", args.per_model, args.seed + 5, realistic=True,
                       position_only=True),
               run_set("camera-tracked fronts (orientation lag 0-100 ms, scale 0.88-1.12)", args.per_model,
                       args.seed + 6, realistic=True, camera=True)]
    for report in reports:
        print_set(report)
    run_real()
    run_timing(args.seed + 3)
    if args.plot:
        plot_confusion(reports[:4], args.plot)


if __name__ == "__main__":
    main()
