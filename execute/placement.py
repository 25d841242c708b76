"""Where the arm stands: a search for a base placement from which the task is reachable.

The base stands upright (its z along the world's z, which slipkit takes as
up) and faces the task (its x towards the path's centroid, horizontally).
Candidates put the arm's shoulder at a horizontal distance ``rho`` from the
path's centroid, in direction ``phi`` and at height offset ``h``:

    rho in {0.35, 0.5, 0.65} reach,  phi in 12 directions,  h in {-0.3, 0, 0.3} reach

(108 candidates). Two stages:

1. Reach, for all: every path point between 0.2 and 0.85 reach from the
   shoulder and at least 0.25 m from the base's origin (the arm does not stand
   on the path); ranked by how close the mean distance is to 0.55 reach (the
   middle of the workspace, where arms have their best manipulability) and by
   the spread of distances.
2. Joint-limit margin and manipulability, for the best few (4): the
   planner's own start search (candidate grasps tracked along the whole path
   at coarse knots, :func:`execute.start_search.choose_start`) for each strategy asked
   for; a placement where all of them succeed beats one where some fail, then
   the larger sum of (joint-limit margin / pi + 5 x manipulability) wins.

Obstacles other than the arm itself are not modelled.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from execute.start_search import choose_start
from execute.strategies import BY_NAME
from execute.task import base_task

RHO_FRACTIONS = (0.35, 0.5, 0.65)
HEIGHT_FRACTIONS = (-0.3, 0.0, 0.3)
DIRECTIONS = 12
EVALUATED = 4


def _base_for_shoulder(arm, shoulder_world: np.ndarray, yaw: float):
    R = pin.utils.rotate("z", yaw)
    return pin.SE3(R, shoulder_world - R @ arm.shoulder_position)


def candidate_placements(task, arm):
    """All (world_T_base, reach score) that pass stage 1, best first."""
    path = task.tool_position[:: max(len(task.tool_position) // 40, 1)]
    centroid = path.mean(axis=0)
    reach = arm.reach_m
    scored = []
    for rho in RHO_FRACTIONS:
        for height in HEIGHT_FRACTIONS:
            for i in range(DIRECTIONS):
                phi = 2 * math.pi * i / DIRECTIONS
                shoulder = centroid + np.array([rho * reach * math.cos(phi),
                                                rho * reach * math.sin(phi), height * reach])
                yaw = math.atan2(centroid[1] - shoulder[1], centroid[0] - shoulder[0])
                world_T_base = _base_for_shoulder(arm, shoulder, yaw)
                distance = np.linalg.norm(path - shoulder, axis=1) / reach
                clearance = np.linalg.norm(path - world_T_base.translation, axis=1).min()
                if distance.max() > 0.85 or distance.min() < 0.2 or clearance < 0.25:
                    continue
                score = -abs(distance.mean() - 0.55) - (distance.max() - distance.min())
                scored.append((score, world_T_base))
    scored.sort(key=lambda item: -item[0])
    return scored


def search_placement(task, workspace, strategies, options):
    """(world_T_base, report): the best placement found for ``strategies`` (names)
    with the arm of ``workspace`` (an :class:`execute.workspace.Workspace`)."""
    arm = workspace.arm
    candidates = candidate_placements(task, arm)
    report = {"source": "search", "candidates": len(candidates)}
    if not candidates:
        # Nothing passes the reach test: face the centroid from 0.5 reach at
        # its height, and let the planner say what fails.
        centroid = task.tool_position.mean(axis=0)
        shoulder = centroid - np.array([0.5 * arm.reach_m, 0.0, 0.0])
        report["evaluated"] = 0
        return _base_for_shoulder(arm, shoulder, 0.0), report
    rules = [BY_NAME[name] for name in strategies]
    best, best_key = None, None
    for _, world_T_base in candidates[:EVALUATED]:
        btask = base_task(task, world_T_base)
        starts = [choose_start(workspace, task, btask, rule, options) for rule in rules]
        succeeded = sum(1 for s in starts if s is not None and s.coarse_ok)
        quality = sum(s.quality for s in starts if s is not None and s.coarse_ok)
        key = (succeeded, quality)
        if best_key is None or key > best_key:
            best, best_key = world_T_base, key
    report.update({"evaluated": min(EVALUATED, len(candidates)),
                   "strategies_ok": best_key[0], "quality": best_key[1]})
    return best, report
