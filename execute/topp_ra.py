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


class SeidelTOPPRA(algorithm.TOPPRA):
    """toppra's TOPPRA with the seidel solver wrapper and the constant-acceleration
    parametrizer, built directly: TOPPRA's own constructor looks its optional solvers up
    on disk (two ``importlib.util.find_spec``, about 1 ms) every time, which costs as
    much as a TOPP-RA pass on a door's grid."""

    def __init__(self, constraints, path, gridpoints):
        ParameterizationAlgorithm.__init__(self, constraints, path, gridpoints=gridpoints,
                                           parametrizer="ParametrizeConstAccel")
        self.solver_wrapper = seidelWrapper(self.constraints, self.path, self.gridpoints, solve_lp1d=True)

    def path_speeds(self, sd_start: float, sd_end: float) -> np.ndarray | None:
        """s' (N+1,) at the grid points from ``sd_start`` to ``sd_end``, or None where toppra's
        ``compute_parameterization`` fails.

        The same seidel LPs as toppra 0.6.10's ``compute_parameterization`` (pinned), with
        the same arguments in the same order (the solver warm-starts from its last
        solution), the same clamps and retries: the same speeds to the bit
        (tests/execute/test_topp_ra.py). Without toppra's per-stage Python around each LP
        (arrays built, checks and logging per stage), which cost as much as the LPs.
        """
        solve = self.solver_wrapper.solve_stagewise_optim
        stages, x_end = self._N, sd_end**2
        lower, upper = [0.0] * (stages + 1), [0.0] * (stages + 1)
        lower[stages] = upper[stages] = x_end
        for i in range(stages - 1, -1, -1):  # controllable sets, backwards
            x_max = solve(i, None, _X_UPPER, math.nan, math.nan, lower[i + 1], upper[i + 1])[1]
            x_min = solve(i, None, _X_LOWER, math.nan, math.nan, lower[i + 1], upper[i + 1])[1]
            if math.isnan(x_min) or math.isnan(x_max):
                return None
            lower[i], upper[i] = 0.0 if x_min < 0 else x_min, x_max
        x_start = sd_start**2
        if x_start + SMALL < lower[0] or upper[0] + SMALL < x_start:
            return None
        deltas = self.solver_wrapper.get_deltas()
        objectives = np.column_stack([-2 * deltas, -np.ones(stages)])  # max x + 2 delta u
        deltas = deltas.tolist()
        xs, tries, i = [x_start] + [0.0] * stages, 0, 0
        while i < stages:  # the greedy forward pass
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
        return np.sqrt(xs)


def squared_path_speed(path: SampledPath, grid: np.ndarray, limits, ends=(0.0, 0.0),
                       ramp: np.ndarray | None = None) -> np.ndarray | None:
    """s'^2 at the ``grid`` points (s), at most 1, or None when TOPP-RA fails (or the
    ``ends`` speeds (start, end) are not reachable). ``limits``: (velocity, acceleration),
    (n,) each, rad/s and rad/s^2.

    ``ramp`` (N,): the largest s'^2 at each sample (:class:`RampedVelocity`).
    """
    velocity_limit, acceleration_limit = limits
    constraints = joint_constraints(tuple(velocity_limit), tuple(acceleration_limit))
    if ramp is not None:
        constraints = [RampedVelocity(constraints[0], path.s, np.clip(ramp, 1e-12, 1.0)), constraints[1]]
    sd = SeidelTOPPRA(constraints, path, grid).path_speeds(*ends)
    if sd is None or not np.all(np.isfinite(sd)):
        return None
    return np.minimum(np.square(sd), 1.0)
