"""One plan's givens, and the plan from one start while it is being judged."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from execute.environment_check import EnvironmentCheck
from execute.grip import GripProfile
from execute.ik_qp import Tracked
from execute.planner_cache import PlannerCache
from execute.settings import PlanSettings
from execute.start_search import Start
from execute.strategies import Strategy
from execute.task import BaseTask, Task
from execute.time_scaling import TimeScaling


@dataclass
class FinePass:
    """The joint path at every sample and what the QP steps at its knots computed."""
    knots: np.ndarray          # sample indices of the QP steps
    tracked: Tracked           # at the knots
    Q: np.ndarray              # (N, n) every sample
    P: np.ndarray              # (N, 3) tool positions, base frame (batched FK)
    R: np.ndarray              # (N, 3, 3) tool rotations, base frame
    position_error: np.ndarray  # (N,) m
    orientation_error: np.ndarray     # (N,) rad
    qp_steps: int

    @property
    def limited(self) -> np.ndarray:
        """(N,) the step bound was active in the QP step into this sample's knot interval."""
        n = len(self.Q)
        return self.tracked.limited[np.minimum(np.searchsorted(self.knots, np.arange(n)),
                                               len(self.knots) - 1)]


@dataclass(frozen=True)
class PlanProblem:
    """The task in the world and in the base frame, where the base stands
    (``world_T_base``, pin.SE3), the strategy, the arm's cache, the settings and
    the environment's check at this placement (``contact``; None: no environment)."""
    task: Task
    btask: BaseTask
    world_T_base: object
    strategy: Strategy
    cache: PlannerCache
    settings: PlanSettings
    contact: EnvironmentCheck | None = None

    @property
    def arm(self):
        return self.cache.arm

    @property
    def ik(self):
        return self.cache.diff_ik(self.settings.position_tol, self.settings.orientation_tol_deg)


@dataclass(frozen=True)
class Candidate:
    """The plan from one start, as the checks (:mod:`execute.checks`) judge it:
    the strategy's ``targets`` from that start, the fine pass, its timing and grip."""
    problem: PlanProblem
    start: Start
    targets: object
    fine: FinePass
    timing: TimeScaling
    grip: GripProfile
    # What the checks and the metrics derive from the plan, by name, kept from the first
    # derivation: several of them ask for the same (the pull cone, the turn in the hand);
    # not an argument, so that a candidate made by dataclasses.replace derives afresh.
    derived: dict = field(default_factory=dict, init=False, compare=False, repr=False)

    def once(self, name, derive):
        """``derive(self)``, computed on the first call for ``name`` (hashable) and kept (callers must
        not change what it returns)."""
        if name not in self.derived:
            self.derived[name] = derive(self)
        return self.derived[name]

    @property
    def t(self) -> np.ndarray:
        return self.timing.t
