"""Time-optimal timing of a joint path under velocity and acceleration limits (TOPP-RA).

The planner gives joint positions ``Q[k]`` at the demonstrated times
``t_demo[k]``. That timing may ask more joint speed or acceleration than the
arm has. This module retimes the same samples: it keeps the demonstrated
timing wherever it is feasible and slows down only where it must.

Method. The path is parametrized by the demonstrated time, ``s = t_demo``, so
``s' = ds/dt = 1`` *is* the demonstrated timing. TOPP-RA (package ``toppra``,
Pham and Pham 2018) finds the fastest ``s'(s)`` with

    |q'(s) s'|                  <= v_max          (joint velocity)
    |q''(s) s'^2 + q'(s) s''|   <= a_max          (joint acceleration)
    s'                          <= 1              (never faster than demonstrated)

starting and ending at rest. The last row is an extra path coordinate equal to
``s`` itself, given velocity limit 1 and no acceleration limit, so that the
library's own joint constraints express it. ``q'(s)`` and ``q''(s)`` are
central differences of the samples. The parametrization is piecewise constant in ``s''``
(``ParametrizeConstAccel``): ``s'^2`` is linear in ``s`` between grid points,
so each sample's time and ``s'`` follow in closed form. The grid is every
``grid_stride``-th sample. The result is checked at every sample, both
ways: the acceleration on either side of the sample, and the central second
difference of the samples at their new times (what a controller that
differentiates the samples sees; where the path's pace changes fast the two
differ by a few percent). Should either exceed a limit, the timing is redone
with every sample near the excess a grid point (a coarse grid can miss a
sharp bend of the joint path between its points), and then with the limits
tightened by the excess.

The robot starts and ends at rest: at an end where the demonstration is at
rest already (every joint slower than :data:`REST_SPEED` at the demonstrated
pace), at the demonstrated pace, ``s' = 1``; elsewhere ``s' = 0``.

At rest in acceleration too (the ramp). Stopping at ``s' = 0`` alone lets the
last sample interval brake at the full acceleration limit: a joint path that
still moves at 0.05 rad/s one sample before the end stops within that sample,
with up to 3 rad/s^2 at the last point. So each end is a ramp of about
:data:`RAMP_TIME_S`: a start (or stop) from rest with constant jerk ``J`` has,
at joint travel ``p`` along its path from the end, speed at most
``v(p) = (J^(1/3) / 2) (6 p)^(2/3)`` (``a = J t``, ``v = J t^2 / 2``,
``p = J t^3 / 6``), then, once at the acceleration limit,
``sqrt(v1^2 + 2 a (p - p1))``; and zero acceleration at the end itself. Each
joint's ``|q' s'|`` is held under ``v(p)`` within ``RAMP_TIME_S`` of demonstrated time of
each end (a velocity limit of the extra "s" coordinate that varies along the path,
the bound toppra's ``JointVelocityConstraintVarying`` gives, vectorised: ``_RampedVelocity``),
so that TOPP-RA slows down for it in time;
every sample there is a grid point), with ``J`` the jerk
that reaches the joint's speed near that end (its largest ``|q'|`` within
``RAMP_TIME_S`` of demonstrated time, ``v``) in ``RAMP_TIME_S``
(``J = 4 v / T^2``, a triangle of acceleration), at most the acceleration
limit in :data:`RAMP_TIME_S` / 4, and only within the ramp's own travel (``p <= v T``;
there ``v(p)`` is 2.6 ``v``): a joint at rest at an end that moves elsewhere is not
held. The speed thus falls over tens of samples,
not in the last one, and the first and last samples are written with zero
velocity and acceleration. A demonstration that starts gently (a minimum-jerk
one) is below the bound and keeps its timing.

Because ``s' = 1 / c`` everywhere (uniform scaling by the smallest ``c`` that
fits) is one of the timings TOPP-RA chooses from, the result is never longer
than uniform scaling, up to the rest-to-rest ends and the grid (both reported:
``duration_s`` and ``uniform_scaling_duration_s``). The limits are applied
with a ``margin`` below the arm's (default 3 %), for the controller's
interpolation between samples.
"""

from __future__ import annotations

import functools
import logging
from dataclasses import dataclass

import numpy as np
from toppra import algorithm, constraint  # at import, not in the first plan: about 0.35 s
from toppra.algorithm.algorithm import ParameterizationAlgorithm
from toppra.solverwrapper.cy_seidel_solverwrapper import seidelWrapper

from execute.exceptions import ExecuteError

#: Acceleration bound of the extra "s" coordinate: no bound in practice.
_UNBOUNDED = 1e9
#: TOPP-RA runs before falling back to uniform scaling (docstring of retime).
TIMING_ATTEMPTS = 6
#: Joint speed (rad/s) below which the demonstration counts as at rest at an end.
REST_SPEED = 1e-3
#: Time (s) of the ramp from rest at either end (module docstring).
RAMP_TIME_S = 0.2


@dataclass(frozen=True)
class Timing:
    """A retimed joint path: the same samples at new times, with velocities and accelerations."""

    t: np.ndarray            # (N,) s, from 0
    qd: np.ndarray           # (N, n) rad/s
    qdd: np.ndarray          # (N, n) rad/s^2, the mean of the two sides (both within the limits)
    path_speed: np.ndarray   # (N,) ds/dt: 1 where the demonstrated timing is kept
    duration_s: float
    demonstrated_duration_s: float
    uniform_scaling_duration_s: float   # the one-factor stretch that meets the same limits
    method: str              # "toppra" or "uniform" (toppra failed, see docstring of retime)

    @property
    def kept_fraction(self) -> float:
        """Fraction of the demonstrated time spent at the demonstrated pace (s' >= 0.999)."""
        dt_demo = np.diff(self.t)  # weights: the new time spent on each interval
        kept = (self.path_speed[1:] >= 0.999) & (self.path_speed[:-1] >= 0.999)
        return float(dt_demo[kept].sum() / max(dt_demo.sum(), 1e-12))


def _derivatives(t_demo: np.ndarray, Q: np.ndarray):
    """q'(s), q''(s) at the samples (s = demonstrated time), by central differences.

    Differences, not a spline: they are what the retimed samples' own
    differences (the check) see, so the two agree to first order in the
    step, also where the planner's joint path bends sharply between knots.
    """
    dq = np.gradient(Q, t_demo, axis=0, edge_order=2) if len(t_demo) > 2 else \
        np.repeat(np.diff(Q, axis=0) / np.diff(t_demo)[:, None], 2, axis=0)
    ddq = np.zeros_like(Q)
    if len(t_demo) > 2:
        ddq[1:-1] = finite_difference_acceleration(t_demo, Q)
        ddq[0], ddq[-1] = ddq[1], ddq[-2]
    return dq, ddq


class _SampledPath:
    """The joint path at its samples with given derivatives, for toppra's constraints.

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
        return np.column_stack([np.interp(positions, self.s, column) for column in values.T])

def uniform_scale(dq: np.ndarray, ddq: np.ndarray, velocity_limit, acceleration_limit) -> float:
    """The smallest c >= 1 with |dq|/c <= v and |ddq|/c^2 <= a at every sample."""
    speed = np.max(np.abs(dq) / velocity_limit, initial=0.0)
    acceleration = np.max(np.abs(ddq) / acceleration_limit, initial=0.0)
    return float(max(1.0, speed, np.sqrt(acceleration)))


@functools.lru_cache(maxsize=64)
def _constraints(velocity_limit: tuple, acceleration_limit: tuple):
    """toppra's joint constraints on the augmented path, kept: building one formats its limits
    into a description string, which costs more than a TOPP-RA pass on a coarse grid."""
    return [constraint.JointVelocityConstraint(np.r_[velocity_limit, 1.0]),
            constraint.JointAccelerationConstraint(np.r_[acceleration_limit, _UNBOUNDED])]


# toppra's warnings only (its own setup_logging adds a new console handler at every call).
logging.getLogger("toppra").setLevel(logging.WARNING)


class _SeidelTOPPRA(algorithm.TOPPRA):
    """toppra's TOPPRA with the seidel solver wrapper and the constant-acceleration
    parametrizer, built directly: TOPPRA's own constructor looks its optional solvers up
    on disk (two ``importlib.util.find_spec``, about 1 ms) every time, which costs as
    much as a TOPP-RA pass on a door's grid."""

    def __init__(self, constraints, path, gridpoints):
        ParameterizationAlgorithm.__init__(self, constraints, path, gridpoints=gridpoints,
                                           parametrizer="ParametrizeConstAccel")
        self.solver_wrapper = seidelWrapper(self.constraints, self.path, self.gridpoints, solve_lp1d=True)


class _RampedVelocity(constraint.LinearConstraint):
    """toppra's joint velocity constraint ``velocity`` (kept, :func:`_constraints`) with a further
    bound ``s'^2 <= ramp`` at each grid point (``ramp`` (N,) at the samples ``s``): a velocity
    limit of the augmented "s" coordinate (whose derivative is 1) that varies along the path,
    the same bound as toppra's ``JointVelocityConstraintVarying`` gives, without a Python call
    per grid point."""

    def __init__(self, velocity, s: np.ndarray, ramp: np.ndarray):
        super().__init__()
        self.velocity, self.s, self.ramp = velocity, s, ramp
        self.dof, self._format_string = velocity.dof, velocity._format_string + "    and the ramp\n"

    def compute_constraint_params(self, path, gridpoints):
        *params, xbound = self.velocity.compute_constraint_params(path, gridpoints)
        xbound[:, 1] = np.minimum(xbound[:, 1], np.interp(gridpoints, self.s, self.ramp))
        return (*params, xbound)


def _toppra_speed(t_demo, Q, dq, ddq, grid, limits, ends=(0.0, 0.0), ramp=None):
    """s'^2 at the grid points, or None when TOPP-RA fails (or the ``ends`` speeds
    (start, end) are not reachable). ``limits``: (velocity, acceleration), (n,) each.

    ``ramp`` (N,): the largest s'^2 at each sample (:func:`ramp_bound`, :class:`_RampedVelocity`).
    """
    velocity_limit, acceleration_limit = limits
    n = len(t_demo)
    augmented = _SampledPath(t_demo, np.column_stack([Q, t_demo]),
                             np.column_stack([dq, np.ones(n)]), np.column_stack([ddq, np.zeros(n)]))
    constraints = _constraints(tuple(velocity_limit), tuple(acceleration_limit))
    if ramp is not None:
        constraints = [_RampedVelocity(constraints[0], t_demo, np.clip(ramp, 1e-12, 1.0)), constraints[1]]
    instance = _SeidelTOPPRA(constraints, augmented, grid)
    _, sd, _ = instance.compute_parameterization(*ends)
    if sd is None or not np.all(np.isfinite(sd)):
        return None
    return np.minimum(np.square(sd), 1.0)


def _at_samples(t_demo, grid, x_grid):
    """s'^2 at every sample (linear in s between grid points) and s'' per sample interval."""
    x = np.maximum(np.interp(t_demo, grid, x_grid), 0.0)
    return x, np.diff(x) / (2 * np.diff(t_demo))  # exact: x is linear in s, slope 2 s''


def ramp_speed(travel: np.ndarray, acceleration: np.ndarray, jerk: np.ndarray) -> np.ndarray:
    """The fastest speed at ``travel`` from rest with jerk at most ``jerk`` and
    acceleration at most ``acceleration`` (per joint, broadcast): constant jerk
    until the acceleration limit (``t1 = a / J``), constant acceleration after."""
    v1, p1 = acceleration**2 / (2 * jerk), acceleration**3 / (6 * jerk**2)
    jerk_phase = np.cbrt(jerk) / 2 * np.cbrt(6 * travel) ** 2
    return np.where(travel <= p1, jerk_phase,
                    np.sqrt(v1**2 + 2 * acceleration * np.maximum(travel - p1, 0.0)))


def ramp_bound(t_demo: np.ndarray, Q: np.ndarray, dq: np.ndarray,
               acceleration: np.ndarray) -> np.ndarray:
    """(N,) the largest s'^2 at each sample that keeps every joint under the
    ramp's speed at its travel from either end (module docstring)."""
    steps = np.abs(np.diff(Q, axis=0))  # travel along the path, not displacement: a joint
    from_start = np.vstack([np.zeros(Q.shape[1]), np.cumsum(steps, axis=0)])  # may turn back
    bound = np.full(len(t_demo), np.inf)
    moving = np.abs(dq) > REST_SPEED
    for travel, near in ((from_start, t_demo <= RAMP_TIME_S),
                         (from_start[-1] - from_start, t_demo >= t_demo[-1] - RAMP_TIME_S)):
        end_speed = np.abs(dq[near]).max(axis=0)
        jerk = np.clip(4 * end_speed / RAMP_TIME_S**2, 1e-9, 4 * acceleration / RAMP_TIME_S)
        speed = ramp_speed(travel, acceleration, jerk)
        # Only within the ramp's own travel (where v(p) is below 2.6 x the end's speed):
        # a joint at rest at the end that moves elsewhere is not held by it.
        ramp = moving & (travel <= end_speed * RAMP_TIME_S) & (end_speed > REST_SPEED) & near[:, None]
        ratio = np.where(ramp, speed / np.where(ramp, np.abs(dq), 1.0), np.inf)
        bound = np.minimum(bound, np.square(ratio.min(axis=1)))
    return bound


def _times(t_demo, x) -> np.ndarray:
    """Sample times for s'^2 = x: constant s'' between samples gives dt = 2 ds / (s'_a + s'_b)."""
    sd = np.sqrt(x)
    return np.r_[0.0, np.cumsum(2 * np.diff(t_demo) / np.maximum(sd[:-1] + sd[1:], 1e-12))]


def _joint_motion(dq, ddq, x, u):
    """Joint velocity at each sample, q' s', and acceleration q'' s'^2 + q' s'' on both sides.

    Returns (qd, qdd before the sample, qdd after it): s'' is constant on each
    interval and steps at the samples (the first sample has no "before", the
    last no "after": each takes its one side).
    """
    sd = np.sqrt(x)
    u = u if len(u) else np.zeros(1)
    before, after = np.r_[u[:1], u], np.r_[u, u[-1:]]
    return (dq * sd[:, None], ddq * x[:, None] + dq * before[:, None],
            ddq * x[:, None] + dq * after[:, None])


def _sample_excess(qd, qdd_before, qdd_after, fd_acceleration, velocity_limit,
                   acceleration_limit) -> np.ndarray:
    """(N,) the largest |value| / limit at each sample, over joints and measures."""
    excess = np.maximum.reduce([np.abs(qd) / velocity_limit, np.abs(qdd_before) / acceleration_limit,
                                np.abs(qdd_after) / acceleration_limit]).max(axis=1)
    excess[1:-1] = np.maximum(excess[1:-1], (np.abs(fd_acceleration) / acceleration_limit).max(axis=1))
    return excess


def _at_rest_ends(qdd: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The accelerations with zero at an end reached at rest (s' = 0): the ramp's
    jerk-limited stop has none there; the constant-s'' interval beside it is the
    mean over that interval, which its neighbour sample carries."""
    qdd = qdd.copy()
    for k in (0, -1):
        if x[k] == 0.0:
            qdd[k] = 0.0
    return qdd


def finite_difference_acceleration(t: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """(N-2, n) central second differences of ``Q`` over uneven times ``t``, rad/s^2."""
    h = np.diff(t)
    velocity = np.diff(Q, axis=0) / h[:, None]
    return 2 * np.diff(velocity, axis=0) / (h[1:] + h[:-1])[:, None]


def retime(t_demo: np.ndarray, Q: np.ndarray, velocity_limit: np.ndarray,
           acceleration_limit: np.ndarray, margin: float = 0.03, grid_stride: int = 5) -> Timing:
    """Time-optimal timing of the samples ``Q`` (N, n), demonstrated at ``t_demo`` (N,).

    Limits (n,) in rad/s and rad/s^2, applied ``margin`` below. Rest to rest
    (module docstring).
    Should TOPP-RA fail :data:`TIMING_ATTEMPTS` times (numerically; a
    velocity- and acceleration-limited path always has a timing), uniform
    scaling is used (``method`` "uniform").
    """
    t_demo = np.asarray(t_demo, float) - float(t_demo[0])
    Q = np.asarray(Q, float)
    if len(t_demo) < 2:
        raise ExecuteError("a trajectory to time needs two samples at least")
    velocity_limit = np.asarray(velocity_limit, float)
    acceleration_limit = np.asarray(acceleration_limit, float)
    dq, ddq = _derivatives(t_demo, Q)
    scale = uniform_scale(dq, ddq, velocity_limit * (1 - margin), acceleration_limit * (1 - margin))
    uniform_duration = scale * float(t_demo[-1])

    n = len(t_demo)
    # The robot starts and ends at rest: where the demonstration itself does
    # (joints slower than REST_SPEED), at the demonstrated pace; else s' = 0.
    ends = [1.0 if np.max(np.abs(dq[k])) <= REST_SPEED else 0.0 for k in (0, -1)]
    # Every sample near the ends a grid point: a start or stop from rest then
    # takes a sample interval or two, not a coarse grid interval.
    ends_width = min(max(2 * grid_stride, int(np.searchsorted(t_demo, RAMP_TIME_S)) + 1), n)
    grid = np.unique(np.r_[np.arange(0, n, grid_stride), np.arange(ends_width),
                           np.arange(n - ends_width, n)])
    below = margin
    for _ in range(TIMING_ATTEMPTS):
        ramp = ramp_bound(t_demo, Q, dq, acceleration_limit * (1 - below))
        x_grid = _toppra_speed(t_demo, Q, dq, ddq, t_demo[grid],
                               (velocity_limit * (1 - below), acceleration_limit * (1 - below)), tuple(ends),
                               ramp=ramp if (ramp < 1.0).any() else None)  # only where it binds
        if x_grid is None and any(ends):
            ends = [0.0, 0.0]
            continue
        if x_grid is None:
            break
        x, u = _at_samples(t_demo, t_demo[grid], x_grid)
        qd, qdd_before, qdd_after = _joint_motion(dq, ddq, x, u)
        t = _times(t_demo, x)
        excess = _sample_excess(qd, qdd_before, qdd_after, finite_difference_acceleration(t, Q),
                                velocity_limit, acceleration_limit)
        if excess.max() <= 1 + 1e-9:
            return Timing(t, qd, _at_rest_ends((qdd_before + qdd_after) / 2, x), np.sqrt(x),
                          float(t[-1]), float(t_demo[-1]), uniform_duration, "toppra")
        # Where a limit is exceeded, every sample within a stride becomes a grid
        # point (the coarse grid missed a sharp bend of the joint path there);
        # where they all are already, what is left is the samples' differences
        # against the derivatives: tighten the limits by it.
        bad = np.flatnonzero(excess > 1 + 1e-9)
        near = np.clip((bad[:, None] + np.arange(-grid_stride, grid_stride + 1)).ravel(), 0, n - 1)
        finer = np.union1d(grid, near)
        if len(finer) == len(grid):
            below = 1 - (1 - below) / (excess.max() * 1.005)
        grid = finer
    # Uniform scaling: s' = 1 / scale, s'' = 0 (the ends as demonstrated).
    x = np.full(n, 1.0 / scale**2)
    qd, qdd, _ = _joint_motion(dq, ddq, x, np.zeros(n - 1))
    return Timing(t_demo * scale, qd, qdd, np.sqrt(x), uniform_duration, float(t_demo[-1]),
                  uniform_duration, "uniform")
