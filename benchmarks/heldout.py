"""Held-out demonstrations, end to end: recognized, planned in their native strategy, checked on their own.

    .venv/bin/python benchmarks/heldout.py [--seeds 16024 16025] [--arms panda ur5] [--no-real] [--only STEM]
                                           [--kitchen-up X Y Z]

Nothing here was tuned on these demonstrations. Per seed (16024 and 16025 by default: no other
benchmark or test draws from them), 24 simulated demonstrations, 8 per base, with the interactions a
user demonstrates on each (doors: 3 rigid, 4 slip, 1 free; drawers: 5 rigid, 1 slip, 2 free; surfaces:
2 rigid, 1 slip, 5 free), all ``random_scenario(realistic=True)`` (approach and release of 3-8 cm,
1-3 mm of slow wobble), three of the rigid ones (a door, two drawers) seen instead as a camera sees a
marker on the front (pose only, 30 Hz, orientation lag 0-0.1 s and scale 0.88-1.12, as
``benchmarks/recognition.py``'s camera set). Then the 36 real recordings of ``tests/data/real/``.

Each goes the user's way: the CSV is written (``slipkit simulate``'s files), recognized as ``slipkit
recognize --json`` does (``recognize.corpus.batch.RecognitionJob``, the JSON line written and read back
as ``slipkit plan`` reads it), planned with ``slipkit plan``'s defaults on each arm in its native
strategy: the demonstrated interaction for a simulated one; the recognized one for a real one (rigid
where the recording has no orientation: a robot's gripper held the handle), and the trajectory written
and read back. A written trajectory is then checked by ``benchmarks/path_check.py``'s ``check`` on a
model built afresh: every sample's tool point within 2 mm of the TRUE constraint (the simulator's
geometry; the recognized one for a real recording, which has no other), the rigid grasp turning with
the true handle (1 deg), the slip axis along the true one (1 deg), no self-collision, clear of the
environment the true constraint implies (at the true door angle or drawer travel of each sample), and
position, velocity and acceleration limits by differences of the written samples.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
from path_check import FreshModel, Goal, check  # benchmarks/, next to this script
from scipy.spatial.transform import Rotation

from execute.environment import environment_for
from execute.planner import plan
from execute.planner_cache import PlannerCache
from execute.settings import PlanSettings
from execute.task import Task, base_task
from execute.trajectory import Trajectory
from recognize.corpus.batch import RecognitionJob
from recognize.simulation.scenario import Noise, random_scenario, start_rotation
from recognize.simulation.simulate import simulate, write_demonstration
from robots.arms import load_arm
from slipkit.cli.result_input import read_result
from slipkit.core.files import json_ready
from slipkit.core.result import Result

SEEDS = (16024, 16025)
REAL = Path(__file__).resolve().parents[1] / "tests" / "data" / "real"
#: base -> interaction -> (demonstrations, of which camera-tracked markers)
MIX = {"axial": {"rigid": (3, 1), "slip": (4, 0), "free": (1, 0)},
       "prismatic": {"rigid": (5, 2), "slip": (1, 0), "free": (2, 0)},
       "planar": {"rigid": (2, 0), "slip": (1, 0), "free": (5, 0)}}


def camera(scenario, rng):
    """A marker on the front seen by a camera: pose only, 30 Hz, orientation lag and scale, no approach."""
    return dataclasses.replace(scenario, columns="pose_only", rate_hz=30.0, grasp_point_m=(0.0, 0.0, 0.0),
                               approach_m=0.0, release_m=0.0, orientation_lag_s=rng.uniform(0.0, 0.1),
                               orientation_scale=rng.uniform(0.88, 1.12),
                               noise=Noise(position_m=rng.uniform(0.3e-3, 1e-3), orientation_deg=rng.uniform(0.3, 1.0)))


def simulated(seed, folder: Path):
    """(stem, csv path, truth) of the 24 demonstrations of ``seed``, written into ``folder``."""
    rng = np.random.default_rng(seed)
    for base, mix in MIX.items():
        for interaction, (count, cameras) in mix.items():
            for k in range(count):
                scenario = random_scenario(base, interaction, rng, realistic=True)
                if k < cameras:
                    scenario = camera(scenario, rng)
                demo = simulate(scenario, seed=int(rng.integers(2**31)))
                stem = f"{seed}-{base}-{interaction}-{k}{'-camera' if k < cameras else ''}"
                write_demonstration(demo, folder / f"{stem}.csv")
                yield stem, folder / f"{stem}.csv", demo.truth


def real():
    """(stem, csv path, label) of the real recordings."""
    labels = json.loads((REAL / "truth.json").read_text())
    for path in sorted(REAL.glob("*.csv")):
        yield path.stem, path, labels[path.stem]


def recognized(csv: Path, folder: Path, up=None):
    """The result as ``slipkit plan`` reads it after ``slipkit recognize --json [--up X Y Z] >
    STEM.result.json``, or the error line."""
    answer = RecognitionJob(up=up)(str(csv))
    line = json.dumps(json_ready(answer), allow_nan=False)
    if "error" in answer:
        return None, answer["error"]
    path = folder / f"{csv.stem}.result.json"
    path.write_text(line + "\n")
    return read_result(str(path)), None


# -- the independent check against the true constraint ----------------------

def _projected(base, parameters, points):
    """(coordinates, closest points) of ``points`` (N, 3) on the constraint ``parameters`` describe."""
    if base == "axial":
        axis, centre = np.asarray(parameters["axis"], float), np.asarray(parameters["center"], float)
        e0 = np.asarray(parameters["zero_direction"], float)
        e1 = np.cross(axis, e0)
        offset = points - centre
        angle = np.unwrap(np.arctan2(offset @ e1, offset @ e0))
        return angle, centre + parameters["radius"] * (np.outer(np.cos(angle), e0) + np.outer(np.sin(angle), e1))
    origin = np.asarray(parameters["origin"], float)
    if base == "prismatic":
        direction = np.asarray(parameters["direction"], float)
        travel = (points - origin) @ direction
        return travel, origin + np.outer(travel, direction)
    axes = np.asarray(parameters["plane_axes"], float)
    uv = (points - origin) @ axes.T
    return uv, origin + uv @ axes


def _world_tool(fresh, trajectory):
    """(N, 3) world tool points and (N, 3, 3) rotations of the written trajectory on the fresh model."""
    points, rotations = [], []
    for q in trajectory.q:
        pin.framesForwardKinematics(fresh.model, fresh.data, fresh.configuration(q))
        world_T_tool = trajectory.world_T_base * fresh.data.oMf[fresh.tool] * trajectory.frame_T_tool
        points.append(world_T_tool.translation.copy())
        rotations.append(world_T_tool.rotation.copy())
    return np.array(points), np.array(rotations)


def truth_check(arm, fresh, trajectory, truth: Result, start_quaternion):
    """``path_check.check`` of the written ``trajectory`` against the constraint ``truth`` and the
    environment it implies; (None or what it misses, the largest distance from it in mm)."""
    fresh.frame_T_tool = trajectory.frame_T_tool
    points, rotations = _world_tool(fresh, trajectory)
    parameters = {key: (value.tolist() if isinstance(value, np.ndarray) else value)
                  for key, value in truth.parameters.items()}
    coordinate, on_constraint = _projected(truth.base, parameters, points)
    off_mm = float(np.linalg.norm(points - on_constraint, axis=1).max() * 1e3)
    axis = np.asarray(parameters["axis"], float) if truth.base == "axial" else None
    turn = (Rotation.from_rotvec(np.outer(coordinate - coordinate[0], axis)).as_matrix() if axis is not None
            else np.broadcast_to(np.eye(3), (len(points), 3, 3)))
    task = Task(source="truth", base=truth.base, interaction=truth.interaction, t=trajectory.t,
                coordinate=coordinate, tool_position=on_constraint, world_R_handle=turn, hinge_axis=axis,
                handle_axis=axis, constraint=truth.constraint, mu_k=None)
    with_start = Result.from_dict({**truth.to_dict(), "demonstration": {
        "t": [0.0, 1.0], "coordinate": [[0.0, 0.0]] * 2 if truth.base == "planar" else [0.0, 0.0],
        "start_quaternion": list(start_quaternion)}}) if start_quaternion is not None else truth
    environment = environment_for(task, with_start)
    world_T_base = trajectory.world_T_base
    btask = base_task(task, world_T_base)
    base_R_tool0 = world_T_base.rotation.T @ rotations[0]
    R_targets = btask.R_handle @ base_R_tool0 if trajectory.strategy == "rigid" else None
    slip = None
    if trajectory.strategy == "slip":
        true_axis = truth.slip_axis if truth.slip_axis is not None else axis
        slip = (world_T_base.rotation.T @ true_axis, trajectory.tool_slip_axis)
    miss = check(arm, fresh, trajectory.q, trajectory.t, Goal(btask, trajectory.strategy, R_targets, slip),
                 environment, world_T_base)
    return miss, off_mm, _turn_error_deg(rotations, world_T_base.rotation @ R_targets
                                         if R_targets is not None else None,
                                         None if slip is None else (true_axis, trajectory.tool_slip_axis))


def _turn_error_deg(world_R_tool, world_R_target, slip):
    """The largest orientation error (deg) the check judged: the rigid grasp's, or the slip axis's; None for free."""
    if world_R_target is not None:
        return float(np.degrees(Rotation.from_matrix(np.swapaxes(world_R_target, 1, 2) @ world_R_tool)
                                .magnitude().max()))
    if slip is not None:
        axis = np.asarray(slip[0], float) / np.linalg.norm(slip[0])
        cosine = np.abs((world_R_tool @ np.asarray(slip[1], float)) @ axis)
        return float(np.degrees(np.arccos(np.clip(cosine, -1, 1)).max()))
    return None


def axis_errors_deg(result: Result, truth: Result) -> str:
    """How far the recognized constraint's axis (and slip axis) lie from the true ones, deg, as text."""
    def angle(a, b):
        a, b = np.asarray(a, float), np.asarray(b, float)
        return math.degrees(math.acos(min(1.0, abs(a @ b) / np.linalg.norm(a) / np.linalg.norm(b))))

    key = {"axial": "axis", "prismatic": "direction", "planar": "normal"}[truth.base]
    if result.base != truth.base:
        return "base wrong"
    text = f"axis {angle(result.parameters[key], truth.parameters[key]):.2f}"
    true_slip = truth.slip_axis if truth.slip_axis is not None else truth.parameters.get("axis")
    if result.slip_axis is not None and true_slip is not None:
        text += f" slip {angle(result.slip_axis, true_slip):.2f}"
    text += " deg"
    if truth.base == "axial":
        centre = np.linalg.norm(np.subtract(result.parameters["center"], truth.parameters["center"]))
        text += f" centre {centre * 1e3:.1f} mm"
    return text


def task_path_off_truth_mm(trajectory, truth: Result) -> float:
    """How far the path the plan was asked to follow (the recognized constraint) strays from the true one, mm."""
    parameters = {key: (value.tolist() if isinstance(value, np.ndarray) else value)
                  for key, value in truth.parameters.items()}
    path = np.asarray(trajectory.tool_position_world, float)
    return float(np.linalg.norm(path - _projected(truth.base, parameters, path)[1], axis=1).max() * 1e3)


def true_result(truth: dict) -> Result:
    return Result.from_dict({"base": truth["base"], "interaction": truth["interaction"],
                             "parameters": truth["parameters"]}, "truth")


# -- the run -----------------------------------------------------------------

def native_strategy(result, truth_interaction):
    """(strategy, why): the demonstrated interaction (simulated), else the recognized one, rigid without one."""
    if truth_interaction is not None:
        return truth_interaction, "demonstrated"
    if result.interaction is not None:
        return result.interaction, "recognized"
    return "rigid", "no orientation: rigid"


def run_one(stem, csv, truth, arms, folder, up=None):
    """One row per arm for one demonstration."""
    result, error = recognized(csv, folder, up)
    simulated_truth = "parameters" in truth
    label = f"{truth['base']}/{truth['interaction']}"
    if result is None:
        return [{"stem": stem, "arm": name, "truth": label, "recognized": None, "ok": False,
                 "why": f"recognition failed: {error}"} for name in arms]
    strategy, chosen = native_strategy(result, truth["interaction"] if simulated_truth else None)
    against = true_result(truth) if simulated_truth else result
    start = (Rotation.from_matrix(start_rotation(_scenario(truth))).as_quat() if simulated_truth
             else (result.demonstration.start_quaternion if result.demonstration is not None else None))
    recognized_start = result.demonstration.start_quaternion if result.demonstration is not None else None
    rows = []
    for name, (arm, cache, fresh) in arms.items():
        began = time.perf_counter()
        trajectory = plan(result, arm, strategy, PlanSettings(), source=str(csv), cache=cache)
        seconds = time.perf_counter() - began
        path = folder / f"{stem}.{name}.{strategy}.json"
        trajectory.write(path)
        written = Trajectory.from_dict(json.loads(path.read_text()), str(path))
        miss, off_mm, turn_deg = (truth_check(arm, fresh, written, against, start) if written.feasible
                                  else (f"infeasible: {written.infeasible_reason}", None, None))
        # The same check against the constraint the planner was given: what the plan promises, apart
        # from how far recognition put that constraint from the truth.
        promised = miss if not simulated_truth or not written.feasible else truth_check(
            arm, fresh, written, result, recognized_start)[0]
        rows.append({"stem": stem, "arm": name, "truth": label, "recognized": f"{result.base}/{result.interaction}",
                     "errors": (axis_errors_deg(result, against)
                                + f" task {task_path_off_truth_mm(written, against):.1f} mm") if simulated_truth
                               else hinge_text(written, result),
                     "strategy": f"{strategy} ({chosen})", "feasible": written.feasible, "ok": miss is None,
                     "ok_recognized": promised is None,
                     "off_mm": off_mm, "turn_deg": turn_deg,
                     "planned_mm": written.metrics.get("position_error_max_mm"),
                     "planned_deg": written.metrics.get("orientation_rule_error_max_deg"),
                     "plan_s": seconds, "why": miss})
    return rows


def _scenario(truth):
    from recognize.simulation.scenario import scenario_from_dict

    return scenario_from_dict(truth["scenario"])


def hinge_text(trajectory, result) -> str:
    """For a real door: the angle (deg) between its recognized hinge and the planned base's z (a
    kitchen door's hinge is vertical, a dishwasher's horizontal: the base should stand by it)."""
    if result.base != "axial":
        return ""
    z, axis = trajectory.world_T_base.rotation[:, 2], np.asarray(result.parameters["axis"], float)
    return f"hinge {math.degrees(math.acos(min(1.0, abs(float(z @ axis))))):.0f} deg from base z"


def print_row(row):
    verdict = "ok  " if row["ok"] else ("FAIL" if row.get("feasible") else "NO  ")
    off = f"{row['off_mm']:4.1f} mm" if row.get("off_mm") is not None else "       "
    off += f" {row['turn_deg']:4.1f} deg" if row.get("turn_deg") is not None else "         "
    off += (f" (planned {row['planned_mm']:.2f} mm {row['planned_deg']:.2f} deg)"
            if row.get("planned_mm") is not None else "")
    print(f"{row['stem']:42s} {row['arm']:5s} truth {row['truth']:15s} got {str(row['recognized']):15s} "
          f"{str(row.get('strategy', '')):24s} {row.get('errors', ''):44s} {verdict} {off}" + (f"  {row['why']}" if row["why"] else ""),
          flush=True)


def summarize(rows, title):
    stems = list(dict.fromkeys(r["stem"] for r in rows))
    arms = list(dict.fromkeys(r["arm"] for r in rows))
    by_arm = {arm: sum(r["ok"] for r in rows if r["arm"] == arm) for arm in arms}
    claims = sum(1 for r in rows if r.get("feasible") and not r["ok"])
    promised = {arm: sum(r.get("ok_recognized", False) for r in rows if r["arm"] == arm) for arm in arms}
    every = sum(all(r["ok"] for r in rows if r["stem"] == s) for s in stems)
    either = sum(any(r["ok"] for r in rows if r["stem"] == s) for s in stems)
    print(f"{title}: {len(stems)} demonstrations; planned and passing the independent check: "
          + ", ".join(f"{arm} {n}" for arm, n in by_arm.items())
          + f"; on every arm {every}, on at least one {either}; feasible but rejected by the check: {claims}")
    print("  the same check against the recognized constraint (what each plan was asked for): "
          + ", ".join(f"{arm} {n}" for arm, n in promised.items()))
    return by_arm, len(stems)


def print_spread(passed_by_seed):
    """The spread over the simulated seeds, per arm: the least and the most that pass."""
    if len(passed_by_seed) < 2:
        return
    arms, count = passed_by_seed[0][0].keys(), passed_by_seed[0][1]
    print("spread over the seeds: " + ", ".join(
        f"{arm} {min(p[arm] for p, _ in passed_by_seed)}-{max(p[arm] for p, _ in passed_by_seed)} of {count}"
        for arm in arms))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="*", default=list(SEEDS), help="none: only the real recordings")
    parser.add_argument("--arms", nargs="+", default=["panda", "ur5"])
    parser.add_argument("--no-real", action="store_true", help="only the simulated demonstrations")
    parser.add_argument("--only", help="only the demonstrations whose stem contains this")
    parser.add_argument("--kitchen-up", type=float, nargs=3, metavar=("X", "Y", "Z"),
                        help="recognize the kitchen recordings (a camera's frame: their hinges lie along y) "
                        "with slipkit recognize --up X Y Z; default: as their CSV says, no up")
    args = parser.parse_args()
    print(f"os.cpu_count() = {os.cpu_count()}; load average at start {os.getloadavg()[0]:.2f}")
    arms = {}
    for name in args.arms:
        arm = load_arm(name)
        arms[name] = (arm, PlannerCache(arm), FreshModel(arm))
    with tempfile.TemporaryDirectory(prefix="slipkit-heldout-") as work:
        folder = Path(work)
        sets = [(f"simulated, seed {seed}", simulated(seed, folder)) for seed in args.seeds]
        if not args.no_real:
            sets.append(("real (tests/data/real)", real()))
        summaries = []
        for title, demonstrations in sets:
            rows = []
            for stem, csv, truth in demonstrations:
                if args.only and args.only not in stem:
                    continue
                up = args.kitchen_up if stem.startswith("kitchen") else None
                for row in run_one(stem, csv, truth, arms, folder, up):
                    print_row(row)
                    rows.append(row)
            summaries.append((rows, title))
    print()
    passed = [summarize(rows, title) for rows, title in summaries]
    print_spread([p for p, (_, title) in zip(passed, summaries) if title.startswith("simulated")])
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
