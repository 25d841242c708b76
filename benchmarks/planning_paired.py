"""Planning time against another checkout of slipkit, trajectory by trajectory, in turn.

    python benchmarks/planning_paired.py --baseline DIR [--arms panda ur5] [--rounds 2]

``DIR`` is another checkout of this repository (for example
``git worktree add /tmp/slipkit-base <commit>``), run with this environment's
packages. One persistent process per tree imports that tree (its planner and
its own ``benchmarks/planning.py`` tasks) and plans what
``benchmarks/planning.py --repeat 1`` times: per task the placement search,
then per strategy the plan from the best placement (the next ones while it
fails, that time counted) and the plan again, timed. The two processes are
told in turn (the order swapped every task) to plan the same task, so both
see the same load within a second; each reports the wall and CPU time
(``time.process_time``, which a busy machine inflates less) per trajectory.
Printed per arm: each tree's median and quartiles, the ratio of the medians
and the median of the per-trajectory ratios, with the load average. Run by
hand; nothing here is a test.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parents[1]

# Runs inside each timed process: the tree at sys.argv[1] is imported, not the installed one.
WORKER = """
import sys
sys.meta_path[:] = [f for f in sys.meta_path if "editable" not in str(getattr(f, "__module__", "")).lower()]
sys.path[:0] = [sys.argv[1], sys.argv[1] + "/benchmarks"]
import inspect, json, time
from planning import RATE, tasks
from execute.compare import applicable_strategies
from execute.environment import environment_for
from execute.placement import placements
from execute.planner import plan_task
try:  # as slipkit plan: one placement for a slip plan that no still hand can hold
    from execute.planner import placement_attempts as _attempts
except ImportError:  # a checkout from before it
    def _attempts(task, strategy, settings):
        return settings.placement_attempts
def placement_attempts(task, strategy, settings, arm, environment):  # the tree's own rule
    if len(inspect.signature(_attempts).parameters) > 3:  # it knows the hand blocked from every grasp
        return _attempts(task, strategy, settings, arm, environment)
    return _attempts(task, strategy, settings)
from execute.task import task_from_result
from robots.arms import load_arm
try:
    from execute.planner_cache import PlannerCache
    from execute.settings import PlanSettings
except ImportError:  # a checkout from before issue 14's names
    from execute.options import PlanOptions as PlanSettings
    from execute.workspace import Workspace as PlannerCache

settings, caches, catalogue = PlanSettings(), {}, tasks()
print("ready", flush=True)
for line in sys.stdin:
    arm_name, index = line.split()
    if arm_name not in caches:
        caches[arm_name] = PlannerCache(load_arm(arm_name))
    cache = caches[arm_name]
    name, result = catalogue[int(index)]
    task = task_from_result(result, RATE)
    environment = environment_for(task, result)
    strategies = applicable_strategies(task.interaction)
    ranked = placements(task, cache, list(strategies), settings, environment)
    tried, rows = [next(ranked)], []
    for strategy in strategies:
        retry_wall = retry_cpu = 0.0
        index, attempts = 0, placement_attempts(task, strategy, settings, cache.arm, environment)
        while True:
            wall, cpu = time.perf_counter(), time.process_time()
            trajectory = plan_task(task, cache, strategy, tried[index][0], settings, environment=environment)
            if trajectory.feasible or index + 1 >= attempts:
                break
            retry_wall += time.perf_counter() - wall
            retry_cpu += time.process_time() - cpu
            if index + 1 == len(tried):
                following = next(ranked, None)
                if following is None:
                    break
                tried.append(following)
            index += 1
        wall, cpu = time.perf_counter(), time.process_time()
        trajectory = plan_task(task, cache, strategy, tried[index][0], settings, environment=environment)
        rows.append({"task": name, "strategy": strategy, "feasible": bool(trajectory.feasible),
                     "wall_ms": 1e3 * (retry_wall + time.perf_counter() - wall),
                     "cpu_ms": 1e3 * (retry_cpu + time.process_time() - cpu)})
    print(json.dumps(rows), flush=True)
"""


def _environment() -> dict:
    return {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def task_count(tree: Path) -> int:
    code = f"import sys; sys.path.insert(0, {str(tree / 'benchmarks')!r}); import planning; print(len(planning.tasks()))"
    return int(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                              cwd=tree, env=_environment()).stdout)


def paired_rows(trees: dict, arms: list[str], rounds: int) -> dict:
    """{tree name: [row per trajectory]}: each task planned by both trees in turn, ``rounds`` times."""
    workers = {name: subprocess.Popen([sys.executable, "-c", WORKER, str(tree)], stdin=subprocess.PIPE,
                                      stdout=subprocess.PIPE, text=True, env=_environment(), cwd=tree)
               for name, tree in trees.items()}
    for worker in workers.values():
        worker.stdout.readline()  # "ready"
    count = min(task_count(tree) for tree in trees.values())
    rows = {name: [] for name in trees}
    turn = 0
    for round_ in range(rounds):
        for arm in arms:
            for index in range(count):
                for name in (list(trees) if turn % 2 == 0 else list(trees)[::-1]):
                    workers[name].stdin.write(f"{arm} {index}\n")
                    workers[name].stdin.flush()
                    rows[name] += [{**row, "arm": arm, "round": round_}
                                   for row in json.loads(workers[name].stdout.readline())]
                turn += 1
    for worker in workers.values():
        worker.stdin.close()
        worker.wait()
    return rows


def _quartiles(values) -> str:
    q1, q2, q3 = np.percentile(values, [25, 50, 75])
    return f"{q2:6.1f} ({q1:5.1f}-{q3:5.1f})"


def report(rows: dict, arms: list[str], rounds: int) -> None:
    ours, theirs = rows["this tree"], rows["baseline"]
    for arm in arms:
        for round_ in range(rounds):
            mine = [r for r in ours if r["arm"] == arm and r["round"] == round_]
            base = [r for r in theirs if r["arm"] == arm and r["round"] == round_]
            print(f"{arm:6s} round {round_ + 1}: feasible {sum(r['feasible'] for r in mine)}/{len(mine)} "
                  f"(baseline {sum(r['feasible'] for r in base)}/{len(base)})")
            for clock in ("wall_ms", "cpu_ms"):
                a = np.array([r[clock] for r in mine])
                b = np.array([r[clock] for r in base])
                per = np.array([x / y for x, y in zip(a, b)]) if len(a) == len(b) else np.array([np.nan])
                print(f"  {clock[:-3]:4s} ms per trajectory: this tree {_quartiles(a)}, baseline {_quartiles(b)}; "
                      f"ratio of medians {np.median(a) / np.median(b):.2f}, median per-trajectory ratio "
                      f"{np.median(per):.2f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--baseline", required=True, type=Path, help="another checkout of slipkit")
    parser.add_argument("--arms", nargs="+", default=["panda", "ur5"])
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--json", type=Path, help="write every trajectory's row here as well")
    args = parser.parse_args()
    trees = {"this tree": HERE, "baseline": args.baseline.resolve()}
    print(f"load average at the start {' '.join(Path('/proc/loadavg').read_text().split()[:3])}")
    rows = paired_rows(trees, args.arms, args.rounds)
    report(rows, args.arms, args.rounds)
    if args.json:
        args.json.write_text(json.dumps(rows))
    print(f"load average at the end {' '.join(Path('/proc/loadavg').read_text().split()[:3])}")


if __name__ == "__main__":
    main()
