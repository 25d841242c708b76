"""The slip doors' hand against the leaf: the largest clearance any grasp the friction cone allows keeps.

    .venv/bin/python benchmarks/slip_door_clearance.py [--arms panda ur5] [--standoff 0.05]
        [--tilt-step 15] [--every 10]

For each of the planning benchmark's 12 doors (benchmarks/planning.py) and each arm, the slip
plan's hand (the geometries the last joint carries: the Franka Hand and its fingers, the UR5's
stand-in gripper cylinder and wrist) is placed by the tool pose alone along the door's path,
turned by the slip plan's own turn (the friction cone's schedule, or none where a still hand
holds: execute.strategies.strategy_for), with the door leaf and frame where they are at each
sample (execute.environment, default sizes, or ``--standoff`` for the handle's distance off the
leaf). The grasps are the whole family flat pads allow on a turning handle whose pull must stay
within atan(mu) of the finger travel: the handle along +-x, either pad (finger travel +-y), the
finger travel turned about the handle within what the cone leaves (the offsets whose largest angle
to the pull, as the turning hand sees it, is at most atan(mu)), and tilted about the closing axis
from -90 to 90 deg (``--tilt-step``; +-90: the approach along the handle axis); the approach is
then from the hinge's side of the handle or from beyond the leaf's free edge. Each grasp's
clearance is its least signed coal distance (execute.hand_clearance, convex hulls, negative: the
depth it reaches into the obstacle) over every ``--every``-th sample; the table gives the largest
over the family (mm), overall and per approach, with the grasp that reaches it. A plan needs more
than the environment's 10 mm clearance.

"Standoff needed" is the handle standoff beyond which the best grasp would clear, first order:
the standoff plus the missing clearance (the leaf moved back along its normal); rerun with
``--standoff`` to confirm it.
"""

from __future__ import annotations

import argparse
import math
import os

import numpy as np
import pinocchio as pin
from planning import RATE, tasks  # benchmarks/, next to this script

from execute.environment import EnvironmentSettings, environment_for
from execute.environment_check import EnvironmentCheck
from execute.grip import task_mu
from execute.hand_clearance import HandClearance, cone_grasp
from execute.hand_contact import HandContact
from execute.pull_cone import line_angles, slip_sweep
from execute.settings import PlanSettings
from execute.strategies import strategy_for
from execute.task import base_task, task_from_result
from robots.arms import load_arm
from slipkit.core.rotations import rotations_about_axis, unit


def cone_offsets(pulls: np.ndarray, handle_axis: np.ndarray, finger: np.ndarray, limit: float,
                 count: int = 5) -> np.ndarray:
    """(count,) rad: turns of the centred finger travel ``finger`` about ``handle_axis`` that keep the
    pulls' lines (as the hand sees them) within ``limit`` of it, evenly over the interval that does
    (its ends included); the middle alone when the interval is a point."""
    grid = np.radians(np.linspace(-45.0, 45.0, 1801))
    turned = rotations_about_axis(handle_axis, grid) @ finger
    worst = line_angles(np.repeat(pulls[None], len(grid), 0).reshape(-1, 3),
                        np.repeat(turned, len(pulls), 0)).reshape(len(grid), len(pulls)).max(axis=1)
    inside = grid[worst <= limit + 1e-9]
    return np.linspace(inside.min(), inside.max(), count) if len(inside) else np.zeros(1)


def door_clearance(arm, name: str, result: dict, settings: PlanSettings, tilt_step: float, every: int) -> dict:
    """The best clearance of the family (module docstring) on one door, with its grasp and where."""
    task = task_from_result(result, RATE)
    environment = environment_for(task, result, settings.environment_settings)
    btask = base_task(task, pin.SE3.Identity())
    clearance = HandClearance(HandContact(EnvironmentCheck(arm, environment, pin.SE3.Identity())))
    strategy = strategy_for("slip", task, settings)
    mu = task_mu(task, settings.grip)
    swept = slip_sweep(task, settings.grip, mu)
    axis = unit(task.handle_axis)
    turn = strategy.turn(btask) if strategy.hand_turns else np.broadcast_to(np.eye(3), btask.R_handle.shape)
    samples = np.unique(np.r_[np.arange(0, task.samples, every), task.samples - 1])
    offsets = cone_offsets(swept.pulls, axis, swept.finger, math.atan(mu))
    hinge_to_handle = task.tool_position[0] - np.asarray(task.constraint.center, float)
    hinge_to_handle = unit(hinge_to_handle - (hinge_to_handle @ axis) * axis)
    best = {}
    for tilt in np.radians(np.arange(-90.0, 90.0 + 1e-9, tilt_step)):
        for handle_sign in (1.0, -1.0):
            for finger_sign in (1.0, -1.0):
                for offset in offsets:
                    R0 = cone_grasp(axis, swept.finger, handle_sign, finger_sign, offset, tilt)
                    d, k, hand_part, obstacle = clearance.along(btask.positions, turn, R0, samples)
                    # the hand lies behind the tool point, against the approach (tool z)
                    side = ("along the handle axis" if abs(math.degrees(tilt)) >= 75 else
                            "past the free edge" if R0[:, 2] @ hinge_to_handle < 0 else "hinge side")
                    if d > best.get(side, {"d": -np.inf})["d"]:
                        best[side] = {"d": d, "k": k, "hand": hand_part, "obstacle": obstacle,
                                      "tilt_deg": math.degrees(tilt), "offset_deg": math.degrees(offset)}
    overall = max(best.values(), key=lambda b: b["d"])
    return {"arm": arm.name, "door": name, "hand": "schedule" if strategy.hand_turns else "still",
            "offsets_deg": (math.degrees(offsets.min()), math.degrees(offsets.max())),
            "best": overall, "sides": best, "samples": task.samples}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arms", nargs="+", default=["panda", "ur5"])
    parser.add_argument("--standoff", type=float, default=EnvironmentSettings().handle_standoff_m)
    parser.add_argument("--tilt-step", type=float, default=15.0, help="deg between tilts")
    parser.add_argument("--every", type=int, default=10, help="check every N-th sample (and the last)")
    args = parser.parse_args()
    environment_settings = EnvironmentSettings(handle_standoff_m=args.standoff)
    settings = PlanSettings(environment_settings=environment_settings)
    need_mm = 1e3 * environment_settings.clearance_m
    print(f"handle standoff {args.standoff:.3f} m, clearance needed > {need_mm:.0f} mm, "
          f"tilt step {args.tilt_step:g} deg, every {args.every}th sample; "
          f"load average {os.getloadavg()[0]:.2f}")
    print(f"{'arm':6s} {'door':26s} {'hand':8s} {'offsets deg':>13s} {'hinge side':>10s} "
          f"{'past edge':>10s} {'along axis':>10s} {'best mm':>8s}  best grasp, where, pair; standoff needed")
    for arm_name in args.arms:
        arm = load_arm(arm_name)
        for name, result in tasks():
            if not name.startswith("door"):
                continue
            row = door_clearance(arm, name, result, settings, args.tilt_step, args.every)
            best, sides = row["best"], row["sides"]
            cells = [f"{1e3 * sides[s]['d']:10.1f}" if s in sides else f"{'-':>10s}"
                     for s in ("hinge side", "past the free edge", "along the handle axis")]
            percent = 100.0 * best["k"] / max(row["samples"] - 1, 1)
            missing = need_mm - 1e3 * best["d"]
            needed = ("at the clearance: no margin" if abs(missing) < 0.1 else "clear" if missing < 0
                      else f"over {args.standoff + missing / 1e3:.3f} m")
            print(f"{arm_name:6s} {name[5:]:26s} {row['hand']:8s} {row['offsets_deg'][0]:6.1f}/{row['offsets_deg'][1]:5.1f} "
                  + " ".join(cells) + f" {1e3 * best['d']:8.1f}  tilt {best['tilt_deg']:+.0f} offset "
                  f"{best['offset_deg']:+.1f} deg, {percent:.0f}% of the path, {best['hand']} / {best['obstacle']}; "
                  f"{needed}", flush=True)
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
