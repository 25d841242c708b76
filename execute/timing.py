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
library's own joint constraints express it. ``q(s)`` is toppra's cubic spline
through the samples. The parametrization is piecewise constant in ``s''``
(``ParametrizeConstAccel``): ``s'^2`` is linear in ``s`` between grid points,
so each sample's time and ``s'`` follow in closed form. The grid is every
``grid_stride``-th sample; should a sample between grid points exceed a
limit, the timing is redone on the grid of every sample.

Because ``s' = 1 / c`` everywhere (uniform scaling by the smallest ``c`` that
fits) is one of the timings TOPP-RA chooses from, the result is never longer
than uniform scaling, up to the rest-to-rest ends and the grid (both reported:
``duration_s`` and ``uniform_scaling_duration_s``). The limits are applied
with a ``margin`` below the arm's (default 3 %, then 9 %), for the
controller's interpolation between samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from execute.exceptions import ExecuteError

#: Acceleration bound of the extra "s" coordinate: no bound in practice.
_UNBOUNDED = 1e9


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
    """q'(s), q''(s) at the samples (s = demonstrated time), from toppra's cubic spline."""
    import toppra

    spline = toppra.SplineInterpolator(t_demo, Q)
    return spline(t_demo, 1), spline(t_demo, 2)


def uniform_scale(dq: np.ndarray, ddq: np.ndarray, velocity_limit, acceleration_limit) -> float:
    """The smallest c >= 1 with |dq|/c <= v and |ddq|/c^2 <= a at every sample."""
    speed = np.max(np.abs(dq) / velocity_limit, initial=0.0)
    acceleration = np.max(np.abs(ddq) / acceleration_limit, initial=0.0)
    return float(max(1.0, speed, np.sqrt(acceleration)))


def _toppra_speed(t_demo, Q, grid, velocity_limit, acceleration_limit):
    """s'^2 at the grid points, or None when TOPP-RA fails."""
    import toppra
    from toppra import algorithm, constraint

    toppra.setup_logging("WARNING")
    augmented = toppra.SplineInterpolator(t_demo, np.column_stack([Q, t_demo]))
    constraints = [
        constraint.JointVelocityConstraint(np.r_[velocity_limit, 1.0]),
        constraint.JointAccelerationConstraint(np.r_[acceleration_limit, _UNBOUNDED]),
    ]
    instance = algorithm.TOPPRA(constraints, augmented, gridpoints=grid,
                                parametrizer="ParametrizeConstAccel", solver_wrapper="seidel")
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)
    if sd is None or not np.all(np.isfinite(sd)):
        return None
    return np.minimum(np.square(sd), 1.0)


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


def _within(values, limit) -> bool:
    return bool(np.all(np.abs(values) <= limit * (1 + 1e-9)))


def retime(t_demo: np.ndarray, Q: np.ndarray, velocity_limit: np.ndarray,
           acceleration_limit: np.ndarray, margin: float = 0.03, grid_stride: int = 5) -> Timing:
    """Time-optimal timing of the samples ``Q`` (N, n), demonstrated at ``t_demo`` (N,).

    Limits (n,) in rad/s and rad/s^2, applied ``margin`` below. Rest to rest.
    Should TOPP-RA fail (numerically; a velocity- and acceleration-limited
    path always has a timing), uniform scaling is used (``method`` "uniform").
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
    coarse = np.unique(np.r_[np.arange(0, n, grid_stride), n - 1])
    # Coarse grid; then a wider margin on it; last, every sample a grid point.
    for grid, below in ((coarse, margin), (coarse, 3 * margin), (np.arange(n), margin)):
        x_grid = _toppra_speed(t_demo, Q, t_demo[grid], velocity_limit * (1 - below),
                               acceleration_limit * (1 - below))
        if x_grid is None:
            continue
        x, u = _at_samples(t_demo, t_demo[grid], x_grid)
        qd, qdd_before, qdd_after = _joint_motion(dq, ddq, x, u)
        if _within(qd, velocity_limit) and _within(qdd_before, acceleration_limit) \
                and _within(qdd_after, acceleration_limit):
            t = _times(t_demo, x)
            return Timing(t, qd, (qdd_before + qdd_after) / 2, np.sqrt(x), float(t[-1]), float(t_demo[-1]),
                          uniform_duration, "toppra")
    # Uniform scaling: s' = 1 / scale, s'' = 0 (the ends as demonstrated).
    x = np.full(n, 1.0 / scale**2)
    qd, qdd, _ = _joint_motion(dq, ddq, x, np.zeros(n - 1))
    return Timing(t_demo * scale, qd, qdd, np.sqrt(x), uniform_duration, float(t_demo[-1]),
                  uniform_duration, "uniform")
