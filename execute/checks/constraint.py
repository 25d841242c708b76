"""Check: the tool on the path and the strategy's orientation, within the tolerances.

The first sample that misses is the failure; :mod:`execute.diagnose` says
why, with the counterfactual it needs (the path tracked again with no step
bound) computed here.
"""

from __future__ import annotations

import math

import numpy as np

from execute.diagnose import Miss, explain
from execute.knots import interpolate
from execute.problem import Candidate
from execute.start_search import task_progress
from execute.trajectory import Failure


class ConstraintCheck:
    """Position error within ``settings.position_tol`` (m), orientation error within
    ``settings.orientation_tol_deg`` at every sample (base frame, batched FK)."""

    def failures(self, candidate: Candidate) -> list[Failure]:
        problem, fine = candidate.problem, candidate.fine
        settings = problem.settings
        bad = np.flatnonzero((fine.position_error > settings.position_tol)
                             | (fine.orientation_error > math.radians(settings.orientation_tol_deg)))
        if not len(bad):
            return []
        k = int(bad[0])
        j = int(np.searchsorted(fine.knots, k))  # the knot at or after k
        manipulability = fine.tracked.manipulability()
        miss = Miss(k=k, window=slice(int(fine.knots[max(j - 2, 0)]), k + 1), Q=fine.Q,
                    limited=fine.limited, target_position=problem.btask.positions[k],
                    position_error=float(fine.position_error[k]), position_tol=settings.position_tol,
                    orientation_error=float(fine.orientation_error[k]),
                    manipulability=float(manipulability[min(j, len(manipulability) - 1)]),
                    manipulability_start=float(manipulability[0]), dt=problem.btask.dt,
                    max_time_scale=settings.max_time_scale)
        why = explain(problem.arm, problem.strategy.name, miss,
                      lambda: meets_tolerances_without_step_limit(candidate, k))
        return [Failure(k, float(candidate.t[k]), problem.task.describe_sample(k), why,
                        float(fine.position_error[k] * 1e3), float(math.degrees(fine.orientation_error[k])))]


def meets_tolerances_without_step_limit(candidate: Candidate, k: int) -> bool:
    """Whether the path up to sample ``k``, tracked again at the same knots with no
    step bound, meets the tolerances (the diagnosis's counterfactual)."""
    problem = candidate.problem
    strategy, btask, settings, targets = problem.strategy, problem.btask, problem.settings, candidate.targets
    knots = candidate.fine.knots
    used = knots[:int(np.searchsorted(knots, k)) + 1]
    t = np.r_[0.0, np.cumsum(btask.dt)]
    tracked = problem.ik.track(candidate.start.q, strategy, btask.positions[used], strategy.at(targets, used),
                               np.diff(t[used]), max_time_scale=1e6)
    x = task_progress(btask, strategy, settings)[:used[-1] + 1]
    Q = interpolate(x, used, tracked.Q)[:k + 1]
    P, R = problem.cache.kinematics.tool_poses(Q)
    position_error = np.linalg.norm(P - btask.positions[:k + 1], axis=1)
    orientation_error = strategy.orientation_errors(R, strategy.at(targets, np.arange(k + 1)),
                                                    problem.ik.tool_slip_axis)
    return bool(position_error.max() <= settings.position_tol
                and orientation_error.max() <= math.radians(settings.orientation_tol_deg))
