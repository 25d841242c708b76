"""TOPP-RA (package ``toppra``, Pham and Pham 2018) on a joint path given by its samples.

The path coordinate is the demonstrated time ``s`` (s). The joint path is
augmented by one more coordinate equal to ``s`` itself, given velocity limit 1
and no acceleration limit, so that ``s' <= 1`` (never faster than demonstrated)
is one of toppra's own joint velocity constraints. The solve is toppra's
reachability analysis with its seidel LP solver and the constant-acceleration
parametrizer (``s'^2`` linear in ``s`` between grid points): controllable sets
backwards from the end, then the greedy forward pass.
"""

from __future__ import annotations

import functools
import logging
import math
from dataclasses import dataclass

import numpy as np
from toppra import algorithm, constraint  # at import, not in the first plan: about 0.35 s
from toppra.algorithm.algorithm import ParameterizationAlgorithm
from toppra.constants import MAX_TRIES, SMALL, TINY
from toppra.solverwrapper.cy_seidel_solverwrapper import seidelWrapper

#: Acceleration bound of the augmented "s" coordinate: no bound in practice.
_UNBOUNDED = 1e9
#: toppra's objective for a controllable set's upper end (max x, u as a 1e-9 tie-break), and lower end.
_X_UPPER, _X_LOWER = np.array([1e-9, -1.0]), np.array([-1e-9, 1.0])

# toppra's warnings only (its own setup_logging adds a new console handler at every call).
logging.getLogger("toppra").setLevel(logging.WARNING)


class SampledPath:
    """The joint path at its samples ``s`` (N,) with given derivatives (N, n) each, for
    toppra's constraints.

    toppra evaluates a path only at the grid points, which are samples here;
    between samples the values are interpolated linearly.
    """

    def __init__(self, s, Q, dQ, ddQ):
        self.s, self.values = s, (Q, dQ, ddQ)

    @property
    def dof(self) -> int:
        return self.values[0].shape[1]

    @property
    def path_interval(self) -> np.ndarray:
        return np.array([self.s[0], self.s[-1]])

    @property
    def waypoints(self):
        return self.s, self.values[0]

    def __call__(self, positions, order: int = 0):
        values = self.values[order]
        positions = np.atleast_1d(positions)
        index = np.minimum(np.searchsorted(self.s, positions), len(self.s) - 1)
        if np.array_equal(self.s[index], positions):  # grid points are samples: no interpolation
            return values[index]
        return np.column_stack([np.interp(positions, self.s, column) for column in values.T])


def augmented_path(s: np.ndarray, Q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> SampledPath:
    """The joint path (N, n) with the "s" coordinate appended: value s, q' = 1, q'' = 0."""
    n = len(s)
    return SampledPath(s, np.column_stack([Q, s]), np.column_stack([dq, np.ones(n)]),
                       np.column_stack([ddq, np.zeros(n)]))


@functools.lru_cache(maxsize=64)
def joint_constraints(velocity_limit: tuple, acceleration_limit: tuple):
    """toppra's joint constraints on the augmented path (rad/s, rad/s^2 per joint), kept:
    building one formats its limits into a description string, which costs more than a
    TOPP-RA pass on a coarse grid."""
    return [constraint.JointVelocityConstraint(np.r_[velocity_limit, 1.0]),
            constraint.JointAccelerationConstraint(np.r_[acceleration_limit, _UNBOUNDED])]


class RampedVelocity(constraint.LinearConstraint):
    """toppra's joint velocity constraint ``velocity`` (kept, :func:`joint_constraints`) with a
    further bound ``s'^2 <= ramp`` at each grid point (``ramp`` (N,) at the samples ``s``): a
    velocity limit of the augmented "s" coordinate (whose derivative is 1) that varies along
    the path, the same bound as toppra's ``JointVelocityConstraintVarying`` gives, without a
    Python call per grid point."""

    def __init__(self, velocity, s: np.ndarray, ramp: np.ndarray):
        super().__init__()
        self.velocity, self.s, self.ramp = velocity, s, ramp
        self.dof, self._format_string = velocity.dof, velocity._format_string + "    and the ramp\n"

    def compute_constraint_params(self, path, gridpoints):
        *params, xbound = self.velocity.compute_constraint_params(path, gridpoints)
        xbound[:, 1] = np.minimum(xbound[:, 1], np.interp(gridpoints, self.s, self.ramp))
        return (*params, xbound)


@dataclass(frozen=True)
class Reachability:
    """What one TOPP-RA solve found on its grid, for a solve on a finer grid to start from."""

    gridpoints: np.ndarray   # (M+1,) s
    lower: list              # (M+1,) the controllable sets' lower and upper s'^2
    upper: list
    xs: list                 # (M+1,) the forward pass's s'^2


class SeidelTOPPRA(algorithm.TOPPRA):
    """toppra's TOPPRA with the seidel solver wrapper and the constant-acceleration
    parametrizer, built directly: TOPPRA's own constructor looks its optional solvers up
    on disk (two ``importlib.util.find_spec``, about 1 ms) every time, which costs as
    much as a TOPP-RA pass on a door's grid."""

    def __init__(self, constraints, path, gridpoints):
        ParameterizationAlgorithm.__init__(self, constraints, path, gridpoints=gridpoints,
                                           parametrizer="ParametrizeConstAccel")
        self.solver_wrapper = seidelWrapper(self.constraints, self.path, self.gridpoints, solve_lp1d=True)
        self.reachability: Reachability | None = None

    def path_speeds(self, sd_start: float, sd_end: float,
                    previous: Reachability | None = None) -> np.ndarray | None:
        """s' (N+1,) at the grid points from ``sd_start`` to ``sd_end``, or None where toppra's
        ``compute_parameterization`` fails; :attr:`reachability` keeps what was found.

        The same seidel LPs as toppra 0.6.10's ``compute_parameterization`` (pinned), with
        the same arguments in the same order, the same clamps and retries: the same speeds
        to the bit (tests/execute/test_topp_ra.py). Without toppra's per-stage Python around
        each LP (arrays built, checks and logging per stage), which cost as much as the LPs.

        ``previous``: a solve of the same constraints and end speeds on a grid that this one
        refines (its points are a subset of these). A stage whose grid points, interval
        and next set are the previous solve's has the previous solve's set (backwards) and
        speed (forwards), so only the stages between are solved again: where the grid was
        refined and as far as the change carries. Before the first LP of each pass's
        solved stretch, the stage before it is solved once more, so that the solver's
        warm start (the active constraints of its last solution) is what a whole pass
        leaves there: the same speeds as a whole solve on this grid, to the last bit but
        where an LP's optimum is degenerate (the active constraints kept may then differ,
        and the next vertex be computed from the other pair: 1e-16 relative).
        """
        shared = _shared_ends(self.gridpoints, previous.gridpoints) if previous is not None else None
        sets = self._controllable_sets(sd_end**2, previous, shared)
        if sets is None:
            return None
        x_start = sd_start**2
        if x_start + SMALL < sets[0][0] or sets[1][0] + SMALL < x_start:
            return None
        xs = self._forward_pass(x_start, sets, previous, shared)
        if xs is None:
            return None
        self.reachability = Reachability(self.gridpoints, *sets, xs)
        return np.sqrt(xs)

    def _controllable_sets(self, x_end: float, previous, shared):
        """([lower], [upper]) of the controllable s'^2 at each grid point, backwards from
        ``x_end``; None where an LP fails (toppra: "the path is not controllable")."""
        solve = self.solver_wrapper.solve_stagewise_optim
        stages = self._N
        lower, upper = [0.0] * (stages + 1), [0.0] * (stages + 1)
        lower[stages] = upper[stages] = x_end
        first, same_start = stages - 1, 0
        if previous is not None:
            same_start, same_end = shared
            offset = len(previous.lower) - (stages + 1)
            for i in range(stages + 1 - same_end, stages + 1):  # the previous solve's last stages
                lower[i], upper[i] = previous.lower[i + offset], previous.upper[i + offset]
            first = min(stages - same_end, stages - 1)
            if first + 1 <= stages - 1:  # the warm start a whole pass leaves at the stage after
                solve(first + 1, None, _X_UPPER, math.nan, math.nan, lower[first + 2], upper[first + 2])
                solve(first + 1, None, _X_LOWER, math.nan, math.nan, lower[first + 2], upper[first + 2])
        for i in range(first, -1, -1):
            x_max = solve(i, None, _X_UPPER, math.nan, math.nan, lower[i + 1], upper[i + 1])[1]
            x_min = solve(i, None, _X_LOWER, math.nan, math.nan, lower[i + 1], upper[i + 1])[1]
            if math.isnan(x_min) or math.isnan(x_max):
                return None
            lower[i], upper[i] = 0.0 if x_min < 0 else x_min, x_max
            if i < same_start and lower[i] == previous.lower[i] and upper[i] == previous.upper[i]:
                lower[:i], upper[:i] = previous.lower[:i], previous.upper[:i]  # the same from here on
                if i > 0:  # the warm start the whole pass leaves for the forward pass
                    solve(0, None, _X_UPPER, math.nan, math.nan, lower[1], upper[1])
                break
        return lower, upper

    def _forward_pass(self, x_start: float, sets, previous, shared) -> list[float] | None:
        """s'^2 at each grid point: from ``x_start``, at each stage the largest next s'^2 that
        stays controllable (toppra's greedy pass, its retries and clamps)."""
        solve = self.solver_wrapper.solve_stagewise_optim
        lower, upper = sets
        stages = self._N
        deltas = self.solver_wrapper.get_deltas()
        objectives = np.column_stack([-2 * deltas, -np.ones(stages)])  # max x + 2 delta u
        deltas = deltas.tolist()
        xs, tries, i = [x_start] + [0.0] * stages, 0, 0
        same_start, same_end = shared if shared is not None else (0, 0)
        rejoin, offset = stages + 1 - same_end, len(previous.xs) - (stages + 1) if previous is not None else 0
        while i + 1 < same_start and lower[i + 1] == previous.lower[i + 1] and upper[i + 1] == previous.upper[i + 1]:
            xs[i:i + 2] = previous.xs[i:i + 2]  # the previous solve's first stages (with its retries)
            i += 1
        if 0 < i < stages:  # the warm start the whole pass leaves at this stage
            solve(i - 1, None, objectives[i - 1], xs[i - 1], xs[i - 1], lower[i], upper[i])
        while i < stages:
            if i >= rejoin and xs[i] == previous.xs[i + offset]:
                xs[i:] = previous.xs[i + offset:]  # back on the previous solve's last stages
                break
            u = solve(i, None, objectives[i], xs[i], xs[i], lower[i + 1], upper[i + 1])[0]
            if math.isnan(u):  # the next set just out of reach by rounding: toppra's retry
                if tries >= MAX_TRIES:
                    return None
                xs[i] = max(xs[i] - TINY, 0.999 * xs[i])
                tries += 1
                continue
            tries = 0
            x_next = xs[i] + 2 * deltas[i] * u
            x_next = max(x_next - TINY, 0.9999 * x_next)
            xs[i + 1] = min(upper[i + 1], max(lower[i + 1], x_next))
            i += 1
        return xs


def _shared_ends(grid: np.ndarray, previous_grid: np.ndarray) -> tuple[int, int]:
    """How many of ``grid``'s first and last points are ``previous_grid``'s first and last."""
    m = min(len(grid), len(previous_grid))
    same_start = grid[:m] == previous_grid[:m]
    same_end = grid[::-1][:m] == previous_grid[::-1][:m]
    return (m if same_start.all() else int(np.argmin(same_start)),
            m if same_end.all() else int(np.argmin(same_end)))


def squared_path_speed(path: SampledPath, grid: np.ndarray, limits, ends=(0.0, 0.0),
                       ramp: np.ndarray | None = None, previous: Reachability | None = None):
    """(s'^2 at the ``grid`` points (s), at most 1, what the solve found), or (None, None) when
    TOPP-RA fails (or the ``ends`` speeds (start, end) are not reachable). ``limits``:
    (velocity, acceleration), (n,) each, rad/s and rad/s^2.

    ``ramp`` (N,): the largest s'^2 at each sample (:class:`RampedVelocity`). ``previous``:
    what a solve with the same limits, ramp and ends found on a grid this one refines
    (:meth:`SeidelTOPPRA.path_speeds`).
    """
    velocity_limit, acceleration_limit = limits
    constraints = joint_constraints(tuple(velocity_limit), tuple(acceleration_limit))
    if ramp is not None:
        constraints = [RampedVelocity(constraints[0], path.s, np.clip(ramp, 1e-12, 1.0)), constraints[1]]
    solver = SeidelTOPPRA(constraints, path, grid)
    sd = solver.path_speeds(*ends, previous=previous)
    if sd is None or not np.all(np.isfinite(sd)):
        return None, None
    return np.minimum(np.square(sd), 1.0), solver.reachability
