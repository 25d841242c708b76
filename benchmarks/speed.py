"""Speed of recognition against another checkout of slipkit, run alternately.

    python benchmarks/speed.py --baseline DIR [--rounds 3] [--batch 200]
    python benchmarks/speed.py --baseline DIR --paired 40

``DIR`` is another checkout of this repository (for example
``git worktree add /tmp/slipkit-base <commit>``), run with this
environment's packages. Each round times both trees, one after the other,
each in its own process on one thread (OMP/OpenBLAS threads 1), so both see
the same load:

- ``recognize()``: CPU time (``time.process_time``, which a busy machine
  inflates less than wall time) of the full catalogue on 5 s, 200 Hz
  axial/slip recordings with pads, 5 recordings x 5 runs, median;
- the batch: ``slipkit recognize --json`` on ``--batch`` simulated
  recordings (4-6 s, 200 Hz, pads, the nine models in turn), one worker, in
  recordings per CPU second of the process and per wall second.

Both trees are byte-compiled first (``compileall``), as ``pip install`` leaves a
package: where ``PYTHONDONTWRITEBYTECODE`` is set, every timed process would
otherwise compile each tree's modules again (about 80 ms a process), which
no installed slipkit pays.

The load average is printed with each round. Run by hand; nothing here is a test.
"""

from __future__ import annotations

import argparse
import compileall
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]

# Runs inside the timed process: the tree at sys.argv[1] is imported, not the installed one.
PRELUDE = """
import sys
sys.meta_path[:] = [f for f in sys.meta_path if "editable" not in str(getattr(f, "__module__", "")).lower()]
sys.path.insert(0, sys.argv[1])
"""

RECORDINGS = PRELUDE + """
import dataclasses, json, time
import numpy as np
from recognize.recognizer import recognize
try:
    from recognize.readers.recording import recording_from_columns
    from recognize.readers.tongs import DEFAULT_TONGS
    from recognize.simulation.scenario import random_scenario
    from recognize.simulation.simulate import simulate
except ImportError:  # a checkout from before the recognition wings
    from recognize.geometry import DEFAULT_TONGS
    from recognize.recording import recording_from_columns
    from recognize.simulate import random_scenario, simulate
rng = np.random.default_rng(2029)
recordings = []
for _ in range(5):
    scenario = dataclasses.replace(random_scenario("axial", "slip", rng), duration_s=5.0)
    recordings.append(recording_from_columns(simulate(scenario, seed=int(rng.integers(2**31))).columns, DEFAULT_TONGS))
"""

RECOGNIZE = RECORDINGS + """
times = []
for recording in recordings:
    recognize(recording)
    start = time.process_time()
    for _ in range(5):
        recognize(recording)
    times.append((time.process_time() - start) / 5)
print(json.dumps(times))
"""

# A worker that, for each line on stdin, times the five recordings once each (ms per recognition).
PAIRED = RECORDINGS + """
for recording in recordings:
    recognize(recording)
print("ready", flush=True)
for line in sys.stdin:
    start = time.process_time()
    for recording in recordings:
        recognize(recording)
    print(json.dumps(1e3 * (time.process_time() - start) / len(recordings)), flush=True)
"""

BATCH = PRELUDE + """
import resource, sys, time
from slipkit.cli import main
start = time.perf_counter()
code = main(["recognize", "--json", *sys.argv[2:]])
wall = time.perf_counter() - start
usage = resource.getrusage(resource.RUSAGE_SELF)
print(f"TIMES {wall} {usage.ru_utime + usage.ru_stime}", file=sys.stderr)
sys.exit(code)
"""


def _environment():
    return {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def recognize_ms(tree: Path) -> float:
    out = subprocess.run([sys.executable, "-c", RECOGNIZE, str(tree)], capture_output=True, text=True,
                         env=_environment(), check=True).stdout
    times = sorted(json.loads(out.strip().splitlines()[-1]))
    return 1e3 * times[len(times) // 2]


def batch_rates(tree: Path, files: list[str]) -> tuple[float, float]:
    """(recordings per CPU second, per wall second) of ``slipkit recognize --json``."""
    run = subprocess.run([sys.executable, "-c", BATCH, str(tree), *files], capture_output=True, text=True,
                         env=_environment())
    wall, cpu = next(line for line in run.stderr.splitlines() if line.startswith("TIMES")).split()[1:]
    return len(files) / float(cpu), len(files) / float(wall)


def paired_ms(trees: dict, turns: int) -> dict:
    """ms per ``recognize()`` of each tree, ``turns`` times: one persistent process per
    tree, told in turn (the order swapped every turn) to time the five recordings, so both
    see the same load within a fraction of a second."""
    workers = {name: subprocess.Popen([sys.executable, "-c", PAIRED, str(tree)], stdin=subprocess.PIPE,
                                      stdout=subprocess.PIPE, text=True, env=_environment())
               for name, tree in trees.items()}
    for worker in workers.values():
        worker.stdout.readline()  # "ready"
    times = {name: [] for name in trees}
    for turn in range(turns):
        for name in (list(trees) if turn % 2 == 0 else list(trees)[::-1]):
            workers[name].stdin.write("time\n")
            workers[name].stdin.flush()
            times[name].append(json.loads(workers[name].stdout.readline()))
    for worker in workers.values():
        worker.stdin.close()
        worker.wait()
    return times


def _spread(values) -> str:
    ordered = sorted(values)
    def at(fraction):
        return ordered[int(fraction * (len(ordered) - 1))]
    return f"median {at(0.5):.2f} (p10 {at(0.1):.2f}, p90 {at(0.9):.2f}, min {ordered[0]:.2f})"


def report_paired(trees: dict, turns: int) -> None:
    load = " ".join(Path("/proc/loadavg").read_text().split()[:3])
    times = paired_ms(trees, turns)
    print(f"paired recognize() ({turns} turns x 5 recordings, load average {load} at the start):")
    for name, values in times.items():
        print(f"  {name:<10} ms CPU per recognize(): {_spread(values)}")
    ratios = [theirs / ours for theirs, ours in zip(times["baseline"], times["this tree"])]
    print(f"  speed-up per turn (baseline / this tree): {_spread(ratios)}")


def write_batch(folder: Path, count: int) -> list[str]:
    import dataclasses

    import numpy as np

    from recognize.simulation.scenario import random_scenario
    from recognize.simulation.simulate import simulate, write_demonstration
    from slipkit.core.vocabulary import MODEL_KEYS

    rng = np.random.default_rng(2026)
    files = []
    for k in range(count):
        base, interaction = MODEL_KEYS[k % len(MODEL_KEYS)].split("/")
        scenario = dataclasses.replace(random_scenario(base, interaction, rng), duration_s=float(rng.uniform(4, 6)))
        path = folder / f"rec-{k:04d}.csv"
        write_demonstration(simulate(scenario, seed=int(rng.integers(2**31))), path)
        files.append(str(path))
    return files


def byte_compile(tree: Path) -> None:
    """Write the ``__pycache__`` of ``tree``'s packages (module docstring)."""
    for package in ("recognize", "execute", "robots", "slipkit"):
        if (tree / package).is_dir():
            compileall.compile_dir(str(tree / package), quiet=1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--baseline", required=True, type=Path, help="another checkout of slipkit")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--batch", type=int, default=200)
    parser.add_argument("--paired", type=int, default=0, metavar="TURNS",
                        help="only recognize(), TURNS alternating turns of two persistent processes")
    args = parser.parse_args()
    trees = {"this tree": HERE, "baseline": args.baseline.resolve()}
    for tree in trees.values():
        byte_compile(tree)
    if args.paired:
        report_paired(trees, args.paired)
        return
    with tempfile.TemporaryDirectory() as folder:
        files = write_batch(Path(folder), args.batch)
        ratios = []
        for round_ in range(args.rounds):
            load = " ".join(Path("/proc/loadavg").read_text().split()[:3])
            figures = {name: (recognize_ms(tree), *batch_rates(tree, files)) for name, tree in trees.items()}
            ours, theirs = figures["this tree"], figures["baseline"]
            ratios.append((theirs[0] / ours[0], ours[1] / theirs[1]))
            print(f"round {round_ + 1} (load average {load}):")
            for name, (ms, per_cpu, per_wall) in figures.items():
                print(f"  {name:<10} recognize() {ms:6.1f} ms CPU (5 s, 200 Hz, pads; median of 5 x 5); batch of "
                      f"{len(files)}: {per_cpu:6.1f} recordings per CPU second, {per_wall:6.1f} per wall second")
            print(f"  speed-up: recognize() {ratios[-1][0]:.2f}x, batch {ratios[-1][1]:.2f}x (CPU)")
        print("speed-up over the rounds: recognize() " + ", ".join(f"{r[0]:.2f}x" for r in ratios)
              + "; batch " + ", ".join(f"{r[1]:.2f}x" for r in ratios))


if __name__ == "__main__":
    main()
