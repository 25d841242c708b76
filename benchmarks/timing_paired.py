"""The timing alone: every retime() the planning benchmark's plans make, replayed by this tree
and by another checkout's execute/timing.py, alternately in one process.

    python benchmarks/timing_paired.py --baseline DIR [--arms panda ur5] [--rounds 6]

The plans of ``benchmarks/planning.py --repeat 1`` (per task the placement search, per
strategy the plan from the best placement, the next ones while it fails) are made once
with this tree, recording each timing's input (joint path, demonstrated times, limits,
margin). Then both trees' ``retime`` time all of them, ``--rounds`` times in turn (the
order swapped every round); printed: CPU seconds per replay (median, min, max), the ratio,
how many timings are the same to the bit (times, velocities, accelerations, method) and
the largest duration difference, the TOPP-RA solves and seidel LPs of this tree, and the
load average. Run by hand; nothing here is a test.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
import time
from pathlib import Path

import numpy as np
from planning import RATE, tasks  # benchmarks/, next to this script

import execute.time_scaling as time_scaling
import execute.timing as timing
import execute.topp_ra as topp_ra
from execute.compare import applicable_strategies
from execute.environment import environment_for
from execute.placement import placements
from execute.planner import placement_attempts, plan_task
from execute.planner_cache import PlannerCache
from execute.settings import PlanSettings
from execute.task import task_from_result
from robots.arms import load_arm


def recorded_timings(arms: list[str]) -> list[tuple]:
    """(t_demo, Q, velocity limit, acceleration limit, margin) of every timing the plans make."""
    calls, settings = [], PlanSettings()

    def recording(t_demo, Q, velocity_limit, acceleration_limit, margin=0.03):
        calls.append((np.array(t_demo), np.array(Q), np.array(velocity_limit), np.array(acceleration_limit),
                      margin))
        return timing.retime(t_demo, Q, velocity_limit, acceleration_limit, margin)

    time_scaling.retime = recording
    try:
        for arm in arms:
            cache = PlannerCache(load_arm(arm))
            for _, result in tasks():
                task = task_from_result(result, RATE)
                environment = environment_for(task, result)
                strategies = applicable_strategies(task.interaction)
                ranked = placements(task, cache, list(strategies), settings, environment)
                tried = [next(ranked)]
                for strategy in strategies:
                    for index in range(placement_attempts(task, strategy, settings)):
                        if index == len(tried):
                            following = next(ranked, None)
                            if following is None:
                                break
                            tried.append(following)
                        if plan_task(task, cache, strategy, tried[index][0], settings,
                                     environment=environment).feasible:
                            break
    finally:
        time_scaling.retime = timing.retime
    return calls


def _module(path: Path):
    spec = importlib.util.spec_from_file_location("baseline_timing", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def _counted(calls) -> tuple[int, int]:
    """TOPP-RA solves and seidel LPs of this tree's timings."""
    counts = [0, 0]

    class Counting:
        def __init__(self, wrapper):
            self.wrapper = wrapper

        def solve_stagewise_optim(self, *args):
            counts[1] += 1
            return self.wrapper.solve_stagewise_optim(*args)

        def get_deltas(self):
            return self.wrapper.get_deltas()

    build = topp_ra.SeidelTOPPRA.__init__

    def counting_build(self, *args):
        build(self, *args)
        counts[0] += 1
        self.solver_wrapper = Counting(self.solver_wrapper)

    topp_ra.SeidelTOPPRA.__init__ = counting_build
    try:
        for call in calls:
            timing.retime(*call)
    finally:
        topp_ra.SeidelTOPPRA.__init__ = build
    return counts[0], counts[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--baseline", required=True, type=Path, help="another checkout of slipkit")
    parser.add_argument("--arms", nargs="+", default=["panda", "ur5"])
    parser.add_argument("--rounds", type=int, default=6)
    args = parser.parse_args()
    calls = recorded_timings(args.arms)
    trees = {"this tree": timing, "baseline": _module(args.baseline / "execute" / "timing.py")}
    print(f"{len(calls)} timings; load average {' '.join(Path('/proc/loadavg').read_text().split()[:3])}")
    seconds = {name: [] for name in trees}
    for round_ in range(args.rounds):
        for name in list(trees) if round_ % 2 == 0 else list(trees)[::-1]:
            start = time.process_time()
            for call in calls:
                trees[name].retime(*call)
            seconds[name].append(time.process_time() - start)
    for name, values in seconds.items():
        print(f"{name}: {np.median(values):.3f} s CPU per replay (min {min(values):.3f}, max {max(values):.3f}), "
              f"{1e3 * np.median(values) / len(calls):.2f} ms per timing")
    print(f"ratio of medians {np.median(seconds['this tree']) / np.median(seconds['baseline']):.2f}")
    ours = [timing.retime(*call) for call in calls]
    theirs = [trees["baseline"].retime(*call) for call in calls]
    same = sum(np.array_equal(a.t, b.t) and np.array_equal(a.qd, b.qd) and np.array_equal(a.qdd, b.qdd)
               and a.method == b.method for a, b in zip(ours, theirs))
    largest = max(abs(a.duration_s - b.duration_s) for a, b in zip(ours, theirs))
    solves, lps = _counted(calls)
    print(f"the same to the bit: {same} of {len(calls)}; largest duration difference {largest:.3g} s")
    print(f"this tree: {solves} TOPP-RA solves ({solves / len(calls):.2f} per timing), {lps} seidel LPs "
          f"({lps / len(calls):.0f} per timing)")
    print(f"load average at the end {' '.join(Path('/proc/loadavg').read_text().split()[:3])}")


if __name__ == "__main__":
    main()
