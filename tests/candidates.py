"""A real plan from one start, as the checks (execute.checks) see it: shared by their tests."""

from dataclasses import replace

import numpy as np
import pinocchio as pin
from conftest import make_door_result

from execute.environment import environment_for
from execute.environment_check import EnvironmentCheck
from execute.fine_pass import fine_pass
from execute.grip import grip_profile
from execute.planner_cache import PlannerCache
from execute.problem import Candidate, PlanProblem
from execute.settings import PlanSettings
from execute.start_search import choose_starts
from execute.strategies import BY_NAME, strategy_for
from execute.task import base_task, task_from_result
from execute.time_scaling import time_scaling

#: The arm's base at the world origin; a door it reaches comfortably.
BASE = pin.SE3(np.eye(3), np.zeros(3))
DOOR = dict(radius=0.3, degrees=90, center=(0.55, 0.0, 0.45))


def door_candidate(arm, strategy: str = "slip", settings: PlanSettings | None = None,
                   environment: bool = True, door: dict | None = None, bounded: bool = False) -> Candidate:
    """The door (slip by default; :data:`DOOR` unless ``door`` says otherwise) planned from
    its best start with the base at :data:`BASE`; ``bounded``: the strategy the planner uses
    (a slip hand that turns as the friction cone asks, where a still one cannot hold), else
    the still-hand slip plan."""
    settings = settings or PlanSettings(world_T_base=BASE)
    result = make_door_result(**(door or DOOR))
    task = task_from_result(result, settings.rate_hz)
    contact = (EnvironmentCheck(arm, environment_for(task, result, settings.environment_settings), BASE)
               if environment else None)
    chosen = strategy_for(strategy, task, settings) if bounded else BY_NAME[strategy]
    problem = PlanProblem(task, base_task(task, BASE), BASE, chosen, PlannerCache(arm), settings, contact)
    starts, _ = choose_starts(problem.cache, task, problem.btask, problem.strategy, settings, contact=contact)
    start = starts[0]
    targets = problem.strategy.targets(problem.strategy.turn(problem.btask), start.base_R_tool,
                                       problem.ik.tool_slip_axis)
    fine = fine_pass(problem, start.q, targets)
    timing = time_scaling(task.t, fine.Q, arm, settings.timing_margin)
    world_positions = fine.P @ BASE.rotation.T + BASE.translation
    grip_settings = replace(settings.grip, min_force_N=arm.limits.grip_min_N,
                            max_force_N=arm.limits.grip_continuous_N)
    grip = grip_profile(strategy, timing.t, world_positions, task.mu_k, grip_settings)
    return Candidate(problem, start, targets, fine, timing, grip)


def with_path(candidate: Candidate, Q: np.ndarray) -> Candidate:
    """``candidate`` with its joint path replaced by ``Q`` (the rest unchanged)."""
    return replace(candidate, fine=replace(candidate.fine, Q=Q))
