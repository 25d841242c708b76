"""A joint path's timing: how much slower than demonstrated it must go, and the time-optimal timing.

Speeds in rad/s, times in s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from execute.timing import Timing, retime


@dataclass(frozen=True)
class TimeScaling:
    """The timing of a joint path: how much faster than the arm can the
    demonstrated timing asks for (``required_scale``, speed alone), and the
    time-optimal timing used (``retimed``, :mod:`execute.timing`; None for a
    one-sample path)."""
    speed_needed: np.ndarray   # (N-1, n) joint speed / velocity limit at the demonstrated timing
    required_scale: float
    time_scale: float          # duration / demonstrated duration (>= 1 up to the solver's tolerance)
    t: np.ndarray              # (N,) s
    retimed: Timing | None

    @property
    def qd(self) -> np.ndarray:
        return self.retimed.qd if self.retimed is not None else np.zeros((len(self.t), 0))

    @property
    def qdd(self) -> np.ndarray:
        return self.retimed.qdd if self.retimed is not None else np.zeros((len(self.t), 0))


def time_scaling(t_demo: np.ndarray, Q: np.ndarray, arm, margin: float) -> TimeScaling:
    """The time-optimal timing of ``Q`` (N, n) sampled at ``t_demo`` (N,) s under
    ``arm``'s velocity and acceleration limits, ``margin`` below them."""
    speed_needed = np.abs(np.diff(Q, axis=0)) / (np.diff(t_demo)[:, None] * arm.velocity_limits)
    required_scale = float(speed_needed.max()) if len(t_demo) > 1 else 0.0
    if len(t_demo) < 2:
        return TimeScaling(speed_needed, required_scale, 1.0, t_demo.copy(), None)
    retimed = retime(t_demo, Q, arm.velocity_limits, arm.acceleration_limits, margin)
    return TimeScaling(speed_needed, required_scale, retimed.duration_s / retimed.demonstrated_duration_s,
                       retimed.t, retimed)


def jerk(t: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """(N-1, n) joint jerk between samples, rad/s^3 (differences of the accelerations)."""
    return np.diff(qdd, axis=0) / np.maximum(np.diff(t), 1e-12)[:, None]
