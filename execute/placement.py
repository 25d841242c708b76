"""Where the arm stands: a search for a base placement from which the task is reachable.

The base stands upright (its z along the world's up: the task's ``up``, the
result's ``up`` or ``slipkit plan --up``, else the world's z) and faces the
task (its x towards the path's centroid, horizontally). Candidates put the
arm's shoulder at a horizontal distance ``rho`` from the path's centroid, in
direction ``phi`` (from the world's x made horizontal, else its y) and at
height offset ``h`` along up:

    rho in {0.35, 0.5, 0.65} reach,  phi in 12 directions,  h in {-0.3, 0, 0.3, 0.6} reach

(144 candidates; h = 0.6 puts the base above a low surface or flap, whose
person's side is up). Two stages:

1. Reach, for all: every path point between 0.2 and 0.85 reach from the
   shoulder and at least 0.25 m from the base's origin (the arm does not stand
   on the path); ranked by how close the mean distance is to 0.55 reach (the
   middle of the workspace, where arms have their best manipulability) and by
   the spread of distances.
2. Joint-limit margin and manipulability, in batches of the best few (4):
   the planner's own start search (candidate grasps tracked along the whole
   path at coarse knots, clear of the arm itself and of the environment,
   :func:`execute.start_search.choose_start`) for each strategy asked for; a
   placement where all of them succeed beats one where some fail, then the
   larger sum of (joint-limit margin / pi + 5 x manipulability) wins. While no
   placement evaluated and not yet used succeeds for every strategy, the next
   batch is evaluated, until no candidates remain.

With an environment (:mod:`execute.environment`), stage 1 keeps only
placements whose shoulder is on the person's side of the object (at least
:data:`PERSON_SIDE_M` in front of the path's point deepest into it), and the
arm's own links, its base included, must be clear of the obstacles (stage
2's start check).

:func:`placements` yields the evaluated placements best first, so that the
planner can go on to the next should the plan from one fail;
:func:`search_placement` is its first.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from execute.environment_check import EnvironmentCheck
from execute.start_search import choose_start, hand_blocked
from execute.strategies import strategy_for
from execute.task import base_task

RHO_FRACTIONS = (0.35, 0.5, 0.65)
HEIGHT_FRACTIONS = (-0.3, 0.0, 0.3, 0.6)
DIRECTIONS = 12
EVALUATED = 4
PERSON_SIDE_M = 0.1


def horizontal_axes(up: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors spanning the horizontal plane of ``up`` (world): the world's x
    made horizontal (its y when x is nearly vertical), and ``up`` x that."""
    reference = np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    h0 = reference - (reference @ up) * up
    h0 /= np.linalg.norm(h0)
    return h0, np.cross(up, h0)


def upright_rotation(up: np.ndarray, yaw: float) -> np.ndarray:
    """world_R_base of a base standing on a floor normal to ``up``, turned ``yaw``
    (rad) about it from :func:`horizontal_axes`' first axis (for z up: Rz(yaw))."""
    h0, h1 = horizontal_axes(up)
    facing = math.cos(yaw) * h0 + math.sin(yaw) * h1
    return np.column_stack([facing, np.cross(up, facing), up])


def _base_for_shoulder(arm, shoulder_world: np.ndarray, up: np.ndarray, yaw: float):
    R = upright_rotation(up, yaw)
    return pin.SE3(R, shoulder_world - R @ arm.shoulder_position)


def candidate_placements(task, arm, environment=None):
    """All (world_T_base, reach score) that pass stage 1, best first."""
    path = task.tool_position[:: max(len(task.tool_position) // 40, 1)]
    centroid = path.mean(axis=0)
    reach = arm.reach_m
    up = task.up
    h0, h1 = horizontal_axes(up)
    scored = []
    for rho in RHO_FRACTIONS:
        for height in HEIGHT_FRACTIONS:
            for i in range(DIRECTIONS):
                phi = 2 * math.pi * i / DIRECTIONS
                shoulder = centroid + reach * (rho * (math.cos(phi) * h0 + math.sin(phi) * h1)
                                               + height * up)
                world_T_base = _base_for_shoulder(arm, shoulder, up, phi + math.pi)  # facing the centroid
                distance = np.linalg.norm(path - shoulder, axis=1) / reach
                clearance = np.linalg.norm(path - world_T_base.translation, axis=1).min()
                if distance.max() > 0.85 or distance.min() < 0.2 or clearance < 0.25:
                    continue
                if environment is not None and not _on_person_side(task, environment, shoulder):
                    continue
                score = -abs(distance.mean() - 0.55) - (distance.max() - distance.min())
                scored.append((score, world_T_base))
    scored.sort(key=lambda item: -item[0])
    return scored


def _on_person_side(task, environment, shoulder: np.ndarray) -> bool:
    """The shoulder in front of the path's point deepest into the object. (The base
    itself may stand lower, beside a table or a machine: the start check keeps
    its links clear of the obstacles.)"""
    side = environment.person_side
    deepest = float((task.tool_position @ side).min())
    return float(shoulder @ side) - deepest >= PERSON_SIDE_M


def placements(task, cache, strategies, settings, environment=None):
    """Yield (world_T_base, report) for the candidate placements, best first.

    ``strategies``: names; ``cache``: the arm's
    :class:`execute.planner_cache.PlannerCache`; ``environment``: an
    :class:`execute.environment.Environment` or None. Batches of
    :data:`EVALUATED` candidates are evaluated (stage 2) until one placement
    not yet yielded succeeds for every strategy, or none remain; then the best
    evaluated placement not yet yielded is yielded. Nothing passes stage 1:
    one fallback placement, facing the path from the person's side.
    """
    arm = cache.arm
    candidates = candidate_placements(task, arm, environment)
    report = {"source": "search", "candidates": len(candidates)}
    if not candidates:
        # Nothing passes the reach test: face the centroid from 0.5 reach at
        # its height, and let the planner say what fails.
        centroid = task.tool_position.mean(axis=0)
        h0, h1 = horizontal_axes(task.up)
        side = -h0 if environment is None else environment.person_side.copy()
        side = side - (side @ task.up) * task.up
        side = side / np.linalg.norm(side) if np.linalg.norm(side) > 1e-6 else -h0
        yield (_base_for_shoulder(arm, centroid + 0.5 * arm.reach_m * side, task.up,
                                  math.atan2(-side @ h1, -side @ h0)), {**report, "evaluated": 0})
        return
    # a strategy that no grasp starts from anywhere (execute.start_search.hand_blocked) is not searched for
    chosen = [strategy for strategy in (strategy_for(name, task, settings) for name in strategies)
              if not hand_blocked(task, arm, strategy, settings, environment)]
    if not chosen:
        for _, world_T_base in candidates:
            yield world_T_base, {**report, "evaluated": 0}
        return
    evaluated, pending = 0, []   # pending: evaluated, not yet yielded: ((ok count, quality), pose)
    while pending or evaluated < len(candidates):
        if evaluated < len(candidates) and not any(key[0] == len(chosen) for key, _ in pending):
            for _, world_T_base in candidates[evaluated:evaluated + EVALUATED]:
                btask = base_task(task, world_T_base)
                contact = (EnvironmentCheck(arm, environment, world_T_base)
                           if environment is not None else None)
                starts = [choose_start(cache, task, btask, strategy, settings, contact)
                          for strategy in chosen]
                good = [s for s in starts if s is not None and s.coarse_ok]
                pending.append(((len(good), sum(s.quality for s in good)), world_T_base))
                evaluated += 1
            continue
        pending.sort(key=lambda item: item[0], reverse=True)
        (succeeded, quality), world_T_base = pending.pop(0)
        yield world_T_base, {**report, "evaluated": evaluated, "strategies_ok": succeeded,
                             "quality": quality}


def search_placement(task, cache, strategies, settings, environment=None):
    """(world_T_base, report): the best placement found for ``strategies`` (names)
    with the arm of ``cache`` (an :class:`execute.planner_cache.PlannerCache`)."""
    return next(placements(task, cache, strategies, settings, environment))
