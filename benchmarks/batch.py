"""Batch benchmark: throughput of ``slipkit recognize --json --workers N`` on many recordings.

    python benchmarks/batch.py [--count 500] [--workers 1 2] [--repeats 3] [--folder DIR]

Writes ``--count`` simulated recordings (the nine models in turn, nominal scenarios,
seeded; kept in ``--folder`` for the next run), then runs the real command line in a
subprocess (start-up, reading, recognition and JSON output included) with each number
of workers, ``--repeats`` times in alternation, and checks that every run printed
exactly the same bytes. Prints the wall time, throughput and CPU time of each run (CPU
over wall: the cores the run actually got), the speed-up over one worker (of the
medians, of the best runs, and of each run against the one just before it), and the
load average: other work on the machine slows the parallel runs most. Run by hand; nothing here is a test.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from recognize.models import MODEL_KEYS
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate, write_demonstration


def write_corpus(folder: Path, count: int, seed: int) -> list[str]:
    """``count`` recordings in ``folder`` (made once: files already there are kept)."""
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    paths = []
    for k in range(count):
        base, interaction = MODEL_KEYS[k % len(MODEL_KEYS)].split("/")
        scenario = random_scenario(base, interaction, rng)
        path = folder / f"sim-{k:04d}.csv"
        demo_seed = int(rng.integers(2**31))
        if not path.exists():
            write_demonstration(simulate(scenario, seed=demo_seed), path)
        paths.append(str(path))
    return paths


def _children_cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_once(paths: list[str], workers: int) -> tuple[float, float, str, int]:
    """(wall seconds, CPU seconds of the command and its workers, sha256 of stdout, exit status)."""
    command = [sys.executable, "-m", "slipkit.cli", "recognize", "--json", "--workers", str(workers), *paths]
    cpu = _children_cpu_s()
    start = time.perf_counter()
    completed = subprocess.run(command, capture_output=True, check=False)
    elapsed = time.perf_counter() - start
    return elapsed, _children_cpu_s() - cpu, hashlib.sha256(completed.stdout).hexdigest(), completed.returncode


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=500)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--folder", type=Path, default=Path(tempfile.gettempdir()) / "slipkit-batch-benchmark")
    args = parser.parse_args()
    paths = write_corpus(args.folder, args.count, args.seed)
    print(f"{len(paths)} recordings in {args.folder}; {os.cpu_count()} cores; "
          f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    times = {workers: [] for workers in args.workers}
    digests = set()
    for repeat in range(args.repeats):
        for workers in args.workers:
            elapsed, cpu, digest, status = run_once(paths, workers)
            if status != 0:
                raise SystemExit(f"--workers {workers}: exit status {status}")
            digests.add(digest)
            times[workers].append(elapsed)
            # CPU / wall: how many cores the run got; below `workers`, other users had the rest.
            print(f"  run {repeat + 1}, {workers} worker(s): {elapsed:6.2f} s, "
                  f"{len(paths) / elapsed:6.1f} recordings/s, CPU {cpu:6.2f} s ({cpu / elapsed:.2f} cores), "
                  f"load {os.getloadavg()[0]:.2f}")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print("output identical across all runs" if len(digests) == 1 else f"OUTPUT DIFFERS: {len(digests)} versions")
    first = args.workers[0]
    for workers in args.workers:
        median = np.median(times[workers])
        # Paired: each run against the run of `first` workers just before it, which saw
        # about the same load from the machine's other users.
        ratios = np.array(times[first]) / np.array(times[workers])
        print(f"{workers} worker(s): median {median:.2f} s (min {min(times[workers]):.2f}, "
              f"max {max(times[workers]):.2f}), {len(paths) / median:.1f} recordings/s; speed-up over "
              f"{first}: {np.median(times[first]) / median:.2f}x of the medians, {min(times[first]) / min(times[workers]):.2f}x "
              f"of the best runs, paired runs median {np.median(ratios):.2f}x "
              f"(min {ratios.min():.2f}, max {ratios.max():.2f})")


if __name__ == "__main__":
    main()
