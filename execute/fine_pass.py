"""The fine pass: the joint path at every sample, from one start.

One QP (:mod:`execute.ik_qp`) per knot, knots spaced by task progress
(:mod:`execute.knots`), PCHIP between them; where samples miss the
tolerances, the knots are refined there, and a QP per sample is the last
resort. Positions and rotations are in the arm's base frame.
"""

from __future__ import annotations

import math

import numpy as np

from execute.ik_qp import Avoidance, Tracked
from execute.knots import interpolate, knot_indices, refine
from execute.problem import FinePass, PlanProblem
from execute.start_search import task_progress


def fine_pass(problem: PlanProblem, q_start, targets, full_rate: bool = True, avoidance=None) -> FinePass:
    """Track the path at progress-spaced knots, refine where samples miss, last a QP per sample.

    ``problem`` gives the IK (``problem.ik``, at its settings' tolerances), the
    kinematics, the strategy, the base-frame task and the settings; ``targets``
    are the strategy's targets from the start ``q_start``.
    Knots are refined where samples miss the settings' tracking targets
    (``tracking_position_m``, ``tracking_orientation_deg``, a quarter of the
    tolerances: the rest of the budget is recognition's); the QP per sample,
    the last resort, only where samples still miss the tolerances
    (``position_tol``, ``orientation_tol_deg``), which the plan is judged by.
    A refinement re-tracks only from the knot before the first interval it
    splits. ``full_rate`` False: no QP-per-sample pass at the end (for
    fallback starts, after the best start's plan had one). ``avoidance``: the
    collision rows every step keeps (:mod:`execute.qp.collision_avoidance_limit`).
    """
    ik, kinematics = problem.ik, problem.cache.kinematics
    strategy, btask, settings = problem.strategy, problem.btask, problem.settings
    n = len(btask.positions)
    t = np.r_[0.0, np.cumsum(btask.dt)]
    x = task_progress(btask, strategy, settings)
    position_tol, orientation_tol = settings.position_tol, math.radians(settings.orientation_tol_deg)
    # (a target looser than the tolerance would let the tolerance refine no more)
    target_m = min(settings.tracking_position_m, position_tol)
    target_rad = min(math.radians(settings.tracking_orientation_deg), orientation_tol)

    def follow(q, knots, q_post):
        return ik.track(q, strategy, btask.positions[knots], strategy.at(targets, knots), np.diff(t[knots]),
                        settings.max_time_scale, q_post=q_post,
                        avoidance=Avoidance(avoidance, knots) if avoidance is not None else None)

    def evaluate(knots, tracked, steps):
        Q = interpolate(x, knots, tracked.Q)
        P, R = kinematics.tool_poses(Q)
        position_error = np.linalg.norm(P - btask.positions, axis=1)
        orientation_error = strategy.orientation_errors(R, targets, ik.tool_slip_axis)
        return FinePass(knots, tracked, Q, P, R, position_error, orientation_error, steps)

    knots = knot_indices(x)
    result = evaluate(knots, follow(q_start, knots, q_start), len(knots) - 1)
    for attempt in range(settings.refinements + 1):
        bad = np.flatnonzero((result.position_error > target_m) | (result.orientation_error > target_rad))
        if not len(bad) or len(result.knots) == n:
            return result
        finer = refine(result.knots, x, bad) if attempt < settings.refinements else np.arange(n)
        if len(finer) == len(result.knots):
            finer = np.arange(n)
        within = (result.position_error.max() <= position_tol and result.orientation_error.max() <= orientation_tol)
        if len(finer) == n and (within or not full_rate):
            return result
        # Knots before the first new one are unchanged, and so is the path up to them.
        first_new = int(np.argmax(~np.isin(finer, result.knots)))
        keep = first_new - 1
        suffix = follow(result.tracked.Q[keep], finer[keep:], q_start)
        old = result.tracked
        tracked = Tracked(*(np.concatenate((getattr(old, name)[:keep + 1], getattr(suffix, name)[1:]))
                            for name in ("Q", "limited", "jacobians", "poses")))
        result = evaluate(finer, tracked, result.qp_steps + len(finer) - 1 - keep)
    return result
