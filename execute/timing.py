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
sharp bend of the joint path between its points), starting from what the
previous solve found (:meth:`execute.topp_ra.SeidelTOPPRA.path_speeds`), and
then with the limits tightened by the excess.

The robot starts and ends at rest: at an end where the demonstration is at
rest already (every joint slower than :data:`~execute.rest_ramp.REST_SPEED` at
the demonstrated pace), at the demonstrated pace, ``s' = 1``; elsewhere
``s' = 0``, in acceleration too: each end is a jerk-limited ramp of about
:data:`~execute.rest_ramp.RAMP_TIME_S` (:mod:`execute.rest_ramp`; every sample
there a grid point), so the speed falls over tens of samples, not in the last
one, and the first and last samples are written with zero velocity and
acceleration. TOPP-RA itself, on the samples: :mod:`execute.topp_ra`.

Because ``s' = 1 / c`` everywhere (uniform scaling by the smallest ``c`` that
fits) is one of the timings TOPP-RA chooses from, the result is never longer
than uniform scaling, up to the rest-to-rest ends and the grid (both reported:
``duration_s`` and ``uniform_scaling_duration_s``). The limits are applied
with a ``margin`` below the arm's (default 3 %), for the controller's
interpolation between samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from execute.exceptions import ExecuteError
from execute.rest_ramp import RAMP_TIME_S, REST_SPEED, at_rest_ends, ramp_bound
from execute.topp_ra import augmented_path, squared_path_speed

#: TOPP-RA runs before falling back to uniform scaling (docstring of retime).
TIMING_ATTEMPTS = 6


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


def uniform_scale(dq: np.ndarray, ddq: np.ndarray, velocity_limit, acceleration_limit) -> float:
    """The smallest c >= 1 with |dq|/c <= v and |ddq|/c^2 <= a at every sample."""
    speed = np.max(np.abs(dq) / velocity_limit, initial=0.0)
    acceleration = np.max(np.abs(ddq) / acceleration_limit, initial=0.0)
    return float(max(1.0, speed, np.sqrt(acceleration)))


def _at_samples(t_demo, grid, x_grid):
    """s'^2 at every sample (linear in s between grid points) and s'' per sample interval."""
    x = np.maximum(np.interp(t_demo, grid, x_grid), 0.0)
    return x, np.diff(x) / (2 * np.diff(t_demo))  # exact: x is linear in s, slope 2 s''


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
    path = augmented_path(t_demo, Q, dq, ddq)
    below, ramp_below, ramp, found = margin, None, None, None
    for _ in range(TIMING_ATTEMPTS):
        if ramp_below != below:  # the ramp's bound changes with the limits only
            ramp_below, ramp, found = below, ramp_bound(t_demo, Q, dq, acceleration_limit * (1 - below)), None
        x_grid, found = squared_path_speed(path, t_demo[grid],
                                           (velocity_limit * (1 - below), acceleration_limit * (1 - below)),
                                           tuple(ends), ramp=ramp if (ramp < 1.0).any() else None,  # where it binds
                                           previous=found)  # a refined grid starts from what was found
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
            return Timing(t, qd, at_rest_ends((qdd_before + qdd_after) / 2, x), np.sqrt(x),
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
