"""Check: the timed trajectory within the joint limits, as a controller sees it.

Positions against the URDF's limits; speeds and accelerations by finite
differences of the samples (what a controller differentiating them sees),
and jerk where the arm documents a limit (:mod:`robots.limits`).
"""

from __future__ import annotations

import numpy as np

from execute.problem import Candidate
from execute.time_scaling import jerk
from execute.timing import finite_difference_acceleration
from execute.trajectory import Failure

#: Rounding allowed past a velocity or acceleration limit (relative).
RELATIVE_SLACK = 1e-6
#: Rounding allowed past a position limit (rad); the QP keeps 1e-4 inside.
POSITION_SLACK_RAD = 1e-9


class JointLimitCheck:
    """Joint positions, velocities, accelerations and jerk of the timed trajectory."""

    def failures(self, candidate: Candidate) -> list[Failure]:
        problem, Q, t = candidate.problem, candidate.fine.Q, candidate.t
        task, arm = problem.task, problem.arm
        failures = []
        outside = np.maximum(arm.lower_limits - Q, Q - arm.upper_limits)
        if outside.size and outside.max() > POSITION_SLACK_RAD:
            k, i = np.unravel_index(int(np.argmax(outside)), outside.shape)
            failures.append(Failure(int(k), float(t[k]), task.describe_sample(int(k)),
                                    f"joint {arm.joint_names[i]} outside its position limits "
                                    f"[{arm.lower_limits[i]:.3f}, {arm.upper_limits[i]:.3f}] rad "
                                    f"({Q[k, i]:.3f} rad)"))
        timing = candidate.timing
        if timing.retimed is None:
            return failures
        for what, values, limit, unit in (
                ("velocity", np.diff(Q, axis=0) / np.diff(t)[:, None], arm.velocity_limits, "rad/s"),
                ("acceleration", finite_difference_acceleration(t, Q), arm.acceleration_limits,
                 "rad/s^2")):
            ratio = np.abs(values) / limit
            if ratio.size and ratio.max() > 1 + RELATIVE_SLACK:
                k, i = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
                failures.append(Failure(int(k) + 1, float(t[k + 1]), task.describe_sample(int(k) + 1),
                                        f"joint {arm.joint_names[i]} {what} limit ({limit[i]:.2f} {unit}) "
                                        f"exceeded by the {timing.retimed.method} timing "
                                        f"({abs(values[k, i]):.2f} {unit})"))
        joint_jerk, jerk_limits = jerk(t, timing.qdd), arm.jerk_limits
        if jerk_limits is not None and len(joint_jerk) and np.any(np.abs(joint_jerk) > jerk_limits):
            k, i = np.unravel_index(int(np.argmax(np.abs(joint_jerk) / jerk_limits)), joint_jerk.shape)
            failures.append(Failure(int(k), float(t[k]), task.describe_sample(int(k)),
                                    f"joint {arm.joint_names[i]} jerk limit ({jerk_limits[i]:g} rad/s^3): "
                                    f"the timing needs {abs(joint_jerk[k, i]):.0f} rad/s^3"))
        return failures
