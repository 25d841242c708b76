"""Planning benchmark: slipkit's planner against a pin-pink step-by-step baseline.

    .venv/bin/python benchmarks/planning.py [--arms panda ur5] [--repeat 3] [--no-environment]

30 tasks (doors of radius 0.2-0.5 m opening 45-110 deg, cranks turned a full
circle, drawers of 0.15-0.4 m, planar wipes; axes vertical, horizontal and
oblique), each 5 s at 100 Hz (501 samples), every applicable strategy, for
each arm, each with the environment its constraint implies (door leaf and
frame, crank and machine, drawer front, body and cabinet, surface:
execute.environment, default sizes). Both planners get the same task and the
same base placement (the placement search is timed on its own; should
slipkit's plan from the best placement fail, it plans from the next ones, as
``slipkit plan`` does, and that time counts as planning time); both joint
paths are timed by the same time-optimal timing (execute.timing, the arm's
velocity and acceleration limits) and judged by the same independent check:
forward kinematics at every sample (2 mm, 1 deg for the strategy's orientation
rule), joint limits, joint speeds and accelerations by finite differences of
the written samples, self-collision, and coal distances from every collision
geometry to every obstacle at every sample (> 0), on a model built afresh by
``example_robot_data.load`` (fingers at the planner's opening), with coal
calls of its own (not the planner's GeometryModel or margins).
The time-optimal duration is compared with uniform scaling's under the same
limits.

Baseline (pin-pink 4.4): FrameTask on the tool frame + PostureTask (cost
1e-3, towards the arm's reference posture), daqp, pink's configuration and
velocity limits, one ``solve_ik`` + integrate per sample at the demonstrated
pace, after converging (up to 300 steps) onto the first pose from the
reference posture. Its target orientation: the first candidate grasp (the same
list the planner ranks, taken greedily); rigid turns it with the handle, slip
holds it (which meets the slip rule), free sets orientation cost 0.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

import numpy as np
import pinocchio as pin
from path_check import FreshModel, Goal, check  # benchmarks/, next to this script

from execute.compare import applicable_strategies
from execute.environment import environment_for
from execute.placement import placements
from execute.planner import placement_attempts, plan_task
from execute.planner_cache import PlannerCache
from execute.settings import PlanSettings
from execute.start_search import grasp_orientations, handle_axis_candidates
from execute.task import base_task, task_from_result
from execute.timing import retime
from robots.arms import load_arm
from slipkit.core.profiles import minimum_jerk
from slipkit.core.rotations import perpendicular, unit

DURATION, RATE = 5.0, 100.0
AXES = {"vertical": (0, 0, 1), "horizontal": (0, 1, 0), "oblique": (1, 1, 1)}


def _profile(n):
    return minimum_jerk(np.linspace(0, 1, n))


def axial(radius, degrees, axis, interaction="slip"):
    axis = unit(axis)
    n = int(DURATION * RATE) + 1
    params = {"axis": axis.tolist(), "center": [0.0, 0.0, 0.5], "radius": radius,
              "zero_direction": perpendicular(axis).tolist(), "slip_axis": axis.tolist()}
    return {"base": "axial", "interaction": interaction, "parameters": params,
            "demonstration": {"t": np.linspace(0, DURATION, n).tolist(),
                              "coordinate": (math.radians(degrees) * _profile(n)).tolist()}}


def drawer(travel, direction):
    n = int(DURATION * RATE) + 1
    return {"base": "prismatic", "interaction": "rigid",
            "parameters": {"direction": unit(direction).tolist(), "origin": [0.0, 0.0, 0.5]},
            "demonstration": {"t": np.linspace(0, DURATION, n).tolist(),
                              "coordinate": (travel * _profile(n)).tolist()}}


def wipe(normal, width=0.3, strokes=3):
    normal = unit(normal)
    u = perpendicular(normal)
    v = np.cross(normal, u)
    n = int(DURATION * RATE) + 1
    s = np.linspace(0, 1, n)
    coordinate = np.column_stack([width * (0.5 - 0.5 * np.cos(2 * math.pi * strokes * s)),
                                  0.2 * width * _profile(n)])
    return {"base": "planar", "interaction": "free",
            "parameters": {"normal": normal.tolist(), "origin": [0.0, 0.0, 0.5],
                           "plane_axes": [u.tolist(), v.tolist()]},
            "demonstration": {"t": np.linspace(0, DURATION, n).tolist(),
                              "coordinate": coordinate.tolist()}}


def tasks():
    out = []
    for (radius, degrees), axis in zip(
            [(0.2, 45), (0.3, 80), (0.4, 110), (0.5, 90), (0.25, 110), (0.35, 60),
             (0.45, 45), (0.5, 110), (0.2, 90), (0.3, 110), (0.4, 70), (0.5, 60)],
            ["vertical", "horizontal", "oblique"] * 4):
        out.append((f"door r={radius} {degrees}deg {axis}", axial(radius, degrees, AXES[axis])))
    for radius, axis in [(0.1, "vertical"), (0.15, "horizontal"), (0.12, "oblique")]:
        out.append((f"crank r={radius} 360deg {axis}", axial(radius, 360, AXES[axis])))
    for travel in (0.15, 0.25, 0.4):
        for name, direction in [("horizontal", (1, 0, 0)), ("sideways", (0, 1, 0)),
                                ("oblique", (1, 0, -1))]:
            out.append((f"drawer {travel} m {name}", drawer(travel, direction)))
    for name, normal in [("table", (0, 0, 1)), ("wall", (1, 0, 0)), ("slope", (1, 0, 1)),
                         ("table wide", (0, 0, 1)), ("wall side", (0, 1, 0)),
                         ("slope side", (0, 1, 1))]:
        out.append((f"wipe {name}", wipe(normal, width=0.4 if "wide" in name else 0.3)))
    return out


def pink_baseline(arm, task, btask, strategy):
    """(Q, seconds, R_targets, slip_axis) of the pink step-by-step baseline."""
    import pink
    from pink.tasks import FrameTask, PostureTask

    from robots.arms import TOOL_FRAME_NAME

    axes = handle_axis_candidates(task, btask)
    hint = unit(btask.positions[0] - arm.shoulder_position)
    R0 = grasp_orientations(axes, hint)[0]
    R_targets = btask.R_handle @ R0 if strategy == "rigid" else np.broadcast_to(R0, btask.R_handle.shape)
    started = time.perf_counter()
    configuration = pink.Configuration(arm.model, arm.model.createData(), arm.q_reference.copy())
    frame_task = FrameTask(TOOL_FRAME_NAME, position_cost=1.0,
                           orientation_cost=0.0 if strategy == "free" else 1.0)
    posture_task = PostureTask(cost=1e-3)
    posture_task.set_target(arm.q_reference)
    tasks_ = [frame_task, posture_task]
    frame_task.set_target(pin.SE3(R_targets[0], btask.positions[0]))
    dt = btask.dt[0]
    for _ in range(300):
        velocity = pink.solve_ik(configuration, tasks_, dt, solver="daqp", safety_break=False)
        configuration.integrate_inplace(velocity, dt)
        error = frame_task.compute_error(configuration)
        if np.linalg.norm(error[:3]) < 1e-4 and (strategy == "free" or np.linalg.norm(error[3:]) < 1e-3):
            break
    Q = [configuration.q.copy()]
    for k in range(1, len(btask.positions)):
        frame_task.set_target(pin.SE3(R_targets[k], btask.positions[k]))
        velocity = pink.solve_ik(configuration, tasks_, btask.dt[k - 1], solver="daqp",
                                 safety_break=False)
        configuration.integrate_inplace(velocity, btask.dt[k - 1])
        Q.append(configuration.q.copy())
    return np.array(Q), time.perf_counter() - started, R_targets, (R0 @ arm.tool_slip_axis, arm.tool_slip_axis)


def run(arm_names, repeat, with_environment=True):
    settings = PlanSettings(environment=with_environment)
    rows = []
    for arm_name in arm_names:
        arm = load_arm(arm_name)
        cache = PlannerCache(arm)  # reused by every plan of this arm, as a user would
        fresh = FreshModel(arm)
        for name, result in tasks():
            task = task_from_result(result, RATE)
            environment = environment_for(task, result) if with_environment else None
            strategies = applicable_strategies(task.interaction)
            started = time.perf_counter()
            ranked = placements(task, cache, list(strategies), settings, environment)
            tried = [next(ranked)]
            placement_s = time.perf_counter() - started
            for strategy in strategies:
                retries_s, index = 0.0, 0
                while True:  # the next placements while the plan fails, as slipkit plan does
                    world_T_base = tried[index][0]
                    began = time.perf_counter()
                    trajectory = plan_task(task, cache, strategy, world_T_base, settings,
                                           environment=environment)
                    elapsed = time.perf_counter() - began
                    attempts = placement_attempts(task, strategy, settings, arm, environment)
                    if trajectory.feasible or index + 1 >= attempts:
                        break
                    retries_s += elapsed
                    if index + 1 == len(tried):
                        began = time.perf_counter()
                        following = next(ranked, None)
                        placement_s += time.perf_counter() - began
                        if following is None:
                            break
                        tried.append(following)
                    index += 1
                ours_s = []
                for _ in range(repeat):
                    began = time.perf_counter()
                    trajectory = plan_task(task, cache, strategy, world_T_base, settings,
                                           environment=environment)
                    ours_s.append(time.perf_counter() - began)
                btask = base_task(task, world_T_base)
                R_t = btask.R_handle @ _base_R_tool(trajectory, world_T_base, arm) \
                    if strategy == "rigid" else None
                slip = (world_T_base.rotation.T @ trajectory.world_slip_axis, trajectory.tool_slip_axis) \
                    if strategy == "slip" and trajectory.world_slip_axis is not None else None
                ours_miss = check(arm, fresh, trajectory.q, trajectory.t, Goal(btask, strategy, R_t, slip),
                                  environment, world_T_base) if trajectory.feasible else "infeasible"
                timing = trajectory.metrics.get("timing", {})
                Qb, base_s, Rb, slip_b = pink_baseline(arm, task, btask, strategy)
                timed = retime(task.t, Qb, arm.velocity_limits, arm.acceleration_limits)
                base_miss = check(arm, fresh, Qb, timed.t, Goal(btask, strategy, Rb, slip_b), environment, world_T_base)
                rows.append({"arm": arm_name, "task": name, "strategy": strategy,
                             "ours_ok": ours_miss is None, "ours_claims": trajectory.feasible,
                             "ours_s": retries_s + statistics.median(ours_s),
                             "baseline_ok": base_miss is None,
                             "start_s": trajectory.metrics["timing_s"]["start_search"],
                             "baseline_s": base_s, "placement_s": placement_s,
                             "placements_planned": index + 1,
                             "duration_s": timing.get("duration_s"),
                             "uniform_s": timing.get("uniform_scaling_duration_s"),
                             "why": trajectory.infeasible_reason or ours_miss})
                print(f"{arm_name:6s} {name:32s} {strategy:5s} ours {'ok ' if ours_miss is None else 'NO '}"
                      f"{rows[-1]['ours_s'] * 1e3:6.1f} ms  pink {'ok ' if base_miss is None else 'NO '}"
                      f"{base_s * 1e3:6.1f} ms  placement {placement_s * 1e3:5.0f} ms"
                      f"  T {timing.get('duration_s', 0):5.2f} s (uniform {timing.get('uniform_scaling_duration_s', 0):5.2f})"
                      + ("" if ours_miss is None else f"  ({rows[-1]['why']})"), flush=True)
    return rows


def _base_R_tool(trajectory, world_T_base, arm):
    """The planned tool orientation at sample 0, base frame (the rigid plan's grasp)."""
    data = arm.model.createData()
    pin.framesForwardKinematics(arm.model, data, trajectory.q[0])
    return data.oMf[arm.tool_frame_id].rotation


def summarize(rows):
    print()
    print(f"{'arm':6s} {'plans':>5s} {'ours ok':>8s} {'pink ok':>8s} {'ours ms (median, IQR)':>24s} "
          f"{'of which start search':>22s} {'pink ms (median, IQR)':>24s} {'placement ms':>13s}")
    for arm in dict.fromkeys(r["arm"] for r in rows):
        mine = [r for r in rows if r["arm"] == arm]
        def stats(key):
            values = np.array([r[key] for r in mine]) * 1e3
            q1, q2, q3 = np.percentile(values, [25, 50, 75])
            return f"{q2:6.1f} ({q1:5.1f}-{q3:5.1f})"
        placements = np.median([r["placement_s"] for r in mine]) * 1e3
        print(f"{arm:6s} {len(mine):5d} {sum(r['ours_ok'] for r in mine):8d} "
              f"{sum(r['baseline_ok'] for r in mine):8d} {stats('ours_s'):>24s} "
              f"{stats('start_s'):>22s} {stats('baseline_s'):>24s} {placements:13.0f}")
    claims = sum(r["ours_claims"] and not r["ours_ok"] for r in rows)
    print(f"plans claimed feasible that the independent check rejects: {claims}")
    timed = [r for r in rows if r["duration_s"] is not None]
    excess = np.array([r["duration_s"] - r["uniform_s"] for r in timed])
    ratios = np.array([r["duration_s"] / r["uniform_s"] for r in timed])
    print(f"time-optimal duration longer than uniform scaling's by more than 1 ms: "
          f"{int((excess > 1e-3).sum())} of {len(timed)} (at most {excess.max() * 1e3:.0f} ms); "
          f"duration / uniform scaling's: median {np.median(ratios):.3f}, min {ratios.min():.3f}, "
          f"max {ratios.max():.3f}")
    print(f"plans needing a later placement: {sum(r['placements_planned'] > 1 for r in rows)}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arms", nargs="+", default=["panda", "ur5"])
    parser.add_argument("--repeat", type=int, default=3, help="timing repeats of our planner")
    parser.add_argument("--no-environment", action="store_true",
                        help="plan and check without the environment (as before it was modelled)")
    args = parser.parse_args()
    print(f"{len(tasks())} tasks, {DURATION:g} s at {RATE:g} Hz; os.cpu_count() = {os.cpu_count()}; "
          f"load average at start {os.getloadavg()[0]:.2f}")
    summarize(run(args.arms, args.repeat, not args.no_environment))
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
