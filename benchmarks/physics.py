"""Physics benchmark: the planning benchmark's feasible plans tried in MuJoCo (hand mode).

    .venv/bin/python benchmarks/physics.py [--arms panda ur5] [--sweep 4] [--tasks N]

    .venv/bin/python benchmarks/physics.py --mode arm     # the whole arm instead of the hand

For every task of benchmarks/planning.py (doors, cranks, drawers, wipes; each
with the environment its constraint implies) and every arm, ``slipkit.compare``
plans every applicable strategy from one placement; each feasible plan is
rolled out (:func:`execute.physics.trial.rollout`, hand mode, the plan's own
grip force). Printed: the fraction that succeed in physics per strategy and
arm, every failure with its reasons; the sabotaged plans: each plan with its grip
x0.2, and each slip plan that turns the handle in the hand (more than 10 deg)
with its grip x5, which must all fail (a plan that holds at x0.2 is tried below half
the planner's pull, where no grasp holds, and said how far its pull lies from the
finger travel: along it the pads' normal forces hold down to N = f / 2); the slip plans the planner refuses only
because the pull leaves atan(mu) of the finger travel or the hand turns
(execute.pull_cone), rolled out as well: how many fail in physics, and which
do not (where the planner is stricter than physics); the grip window measured by
``--sweep-grip`` on the first ``--sweep`` door plans of each strategy against
:mod:`execute.physics.formulas` (ratios), and the simulation speed: simulated
seconds per wall second of the stepping loop on one thread (MuJoCo steps on one
core), median and range, with the load average.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402
from planning import tasks  # noqa: E402  the planning benchmark's tasks, same order

import slipkit  # noqa: E402
from execute.grip import GripSettings  # noqa: E402
from execute.physics.planned import planned_motion  # noqa: E402
from execute.physics.sweep import sweep_grip, sweep_summary  # noqa: E402
from execute.physics.trial import rollout  # noqa: E402
from slipkit.core.errors import SlipkitError  # noqa: E402


def sabotage(result, trajectory: dict, mode: str) -> list[dict]:
    """The plan with its grip x0.2 and (a slip plan turning the handle) x5: whether each failed.

    A plan that holds at x0.2 is tried again below half the planner's pull, ``0.8 f / (2 N)``: along
    the finger travel the pads' normal forces hold a pull down to ``N = f / 2`` whatever mu
    (tests/execute/physics/test_scene.py), and below it no grasp can."""
    factors = [0.2]
    hand_turn = abs(trajectory["metrics"].get("hand_turn_deg", 0.0))
    if trajectory["strategy"] == "slip" and result["base"] == "axial" and hand_turn < 10.0:
        factors.append(5.0)
    out = []
    for factor in factors:
        answer = rollout(result, trajectory, mode, grip_scale=factor, measure_creep=False)
        out.append({"factor": factor, "failed": not answer.success, "reasons": answer.reasons})
    if not out[0]["failed"]:
        half_pull = 0.8 * GripSettings().load_force_N / 2 / min(trajectory["grip_force_N"])
        answer = rollout(result, trajectory, mode, grip_scale=half_pull, measure_creep=False)
        out[0].update(below_half_pull={"factor": half_pull, "failed": not answer.success},
                      pull_from_travel_deg=pull_from_travel_deg(trajectory))
    return out


def pull_from_travel_deg(trajectory: dict) -> float:
    """The largest angle between the grasp point's path and the finger travel (tool y), deg, where it moves."""
    motion = planned_motion(trajectory)
    velocity = np.gradient(motion.world_T_tool[:, :3, 3], motion.t, axis=0)
    speed = np.linalg.norm(velocity, axis=1)
    moving = speed > 0.2 * speed.max()
    along = np.abs(np.einsum("ij,ij->i", velocity, motion.world_T_tool[:, :3, 1]))[moving] / speed[moving]
    return float(np.degrees(np.arccos(np.clip(along, 0.0, 1.0))).max())


#: How a slip plan refused by the pull's cone, or for a hand that turns, says so (execute.checks).
CONE_REASONS = ("the pull on the turning handle", "the hand turns", "the handle never turns in the fingers")


def refused_by_the_cone(trajectory) -> bool:
    """A slip plan infeasible only by execute.checks.pull_cone or slip_hand (physics can say if rightly)."""
    return (trajectory.strategy == "slip" and not trajectory.feasible
            and all(failure.why.startswith(CONE_REASONS) for failure in trajectory.failures))


def run(arm_names, limit=None, mode="hand"):
    rows = []
    for arm_name in arm_names:
        arm = slipkit.load_arm(arm_name)
        for name, result in tasks()[:limit]:
            comparison = slipkit.compare(result, arm)
            for strategy, trajectory in comparison.trajectories.items():
                refused = refused_by_the_cone(trajectory)
                if strategy not in comparison.applicable or not (trajectory.feasible or refused):
                    continue
                try:
                    answer = rollout(result, trajectory.to_dict(), mode)
                except SlipkitError as error:   # counted as a failure, said why
                    print(f"{arm_name:6s} {name:32s} {strategy:5s} ERROR {error}", flush=True)
                    rows.append({"arm": arm_name, "task": name, "strategy": strategy, "success": False,
                                 "reasons": [str(error)], "speed": None, "refused": refused})
                    continue
                rows.append({"arm": arm_name, "task": name, "strategy": strategy, "result": result,
                             "trajectory": trajectory.to_dict(), "success": answer.success,
                             "reasons": answer.reasons, "speed": answer.speed, "figures": answer.figures,
                             "refused": refused, "sabotage": [] if refused else sabotage(result, trajectory.to_dict(), mode)})
                print(f"{arm_name:6s} {name:32s} {strategy:5s} {'refused, ' if refused else ''}"
                      f"{'ok' if answer.success else 'FAILS'} "
                      f"{answer.speed['real_time_factor']:.0f}x {'; '.join(answer.reasons)}", flush=True)
    return rows


def summarize(rows, sweeps: int, mode: str = "hand") -> None:
    refused = [r for r in rows if r["refused"]]
    rows = [r for r in rows if not r["refused"]]
    print(f"\nsucceed in physics ({mode} mode), of the feasible plans:")
    for arm in sorted({r["arm"] for r in rows}):
        for strategy in ("rigid", "slip", "free"):
            mine = [r for r in rows if r["arm"] == arm and r["strategy"] == strategy]
            if mine:
                ok = sum(r["success"] for r in mine)
                print(f"  {arm:6s} {strategy:5s} {ok}/{len(mine)} ({100 * ok / len(mine):.0f} %)")
    ok = sum(r["success"] for r in rows)
    print(f"  all          {ok}/{len(rows)} ({100 * ok / max(len(rows), 1):.0f} %)")
    for factor in (0.2, 5.0):
        tried = [s for r in rows for s in r.get("sabotage", []) if s["factor"] == factor]
        passing = [s for r in rows if r["success"] for s in r.get("sabotage", []) if s["factor"] == factor]
        print(f"sabotage grip x{factor:g}: {sum(s['failed'] for s in tried)}/{len(tried)} fail; of the plans "
              f"that succeed as written, {sum(s['failed'] for s in passing)}/{len(passing)}")
        for r in rows:
            for s in r.get("sabotage", []):
                if s["factor"] == factor and not s["failed"]:
                    below = s.get("below_half_pull")
                    print(f"  NOT caught: {r['arm']} {r['task']} {r['strategy']}" + (
                        f" (the pull up to {s['pull_from_travel_deg']:.1f} deg from the finger travel); below half "
                        f"the pull, x{below['factor']:.3f}: {'fails' if below['failed'] else 'still holds'}"
                        if below else ""))
    print(f"slip plans refused by the pull's cone (or a turning hand): {len(refused)}; fail in physics: "
          f"{sum(not r['success'] for r in refused)}/{len(refused)}")
    for r in refused:
        if r["success"]:
            print(f"  succeed in physics all the same: {r['arm']} {r['task']}")
    for key, label in (("real_time_factor", "wall clock"), ("real_time_factor_cpu", "per CPU second")):
        factors = [r["speed"][key] for r in rows if r["speed"]]
        if factors:
            print(f"speed ({label}): {statistics.median(factors):.0f}x real time (median; "
                  f"{min(factors):.0f}-{max(factors):.0f}x), one thread, {len(factors)} rollouts; "
                  f"load average {os.getloadavg()[0]:.1f}")
    for strategy in ("rigid", "slip"):
        doors = [r for r in rows if r["strategy"] == strategy and r["task"].startswith("door")
                 and r["speed"]][:sweeps]
        for r in doors:
            started = time.perf_counter()
            sweep = sweep_grip(r["result"], r["trajectory"])
            print(f"\n{r['arm']} {r['task']} ({time.perf_counter() - started:.0f} s)\n{sweep_summary(sweep)}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arms", nargs="+", default=["panda", "ur5"])
    parser.add_argument("--sweep", type=int, default=4, help="door plans per strategy to sweep the grip of")
    parser.add_argument("--tasks", type=int, default=None, help="only the first N tasks")
    parser.add_argument("--mode", choices=("hand", "arm"), default="hand")
    args = parser.parse_args()
    print(f"load average at start: {os.getloadavg()[0]:.1f}; {args.mode} mode")
    summarize(run(args.arms, args.tasks, args.mode), args.sweep, args.mode)


if __name__ == "__main__":
    main()
