"""Check: the path within the slowest timing allowed (``settings.max_time_scale`` x the demonstration).

Speed alone (the demonstrated timing's joint speeds against the velocity
limits) names the joint that needs the most; otherwise, when the
time-optimal timing still takes too long, the acceleration limit of the
joint that binds where the path is slowest.
"""

from __future__ import annotations

import numpy as np

from execute.problem import Candidate
from execute.trajectory import Failure

#: Rounding between the time-scale cap and the timing's own solver.
RELATIVE_SLACK = 1e-9


class TimingCheck:
    """The time scale the path needs against ``settings.max_time_scale``."""

    def failures(self, candidate: Candidate) -> list[Failure]:
        problem, timing, t = candidate.problem, candidate.timing, candidate.t
        task, arm, cap = problem.task, problem.arm, problem.settings.max_time_scale
        if timing.required_scale > cap * (1 + RELATIVE_SLACK):
            k, i = np.unravel_index(int(np.argmax(timing.speed_needed)), timing.speed_needed.shape)
            return [Failure(int(k) + 1, float(t[k + 1]), task.describe_sample(int(k) + 1),
                            f"joint {arm.joint_names[i]} velocity limit "
                            f"({arm.velocity_limits[i]:.2f} rad/s): the path needs "
                            f"{timing.required_scale:.1f}x the demonstrated time, more than the "
                            f"{cap:g}x allowed")]
        if timing.time_scale > cap * (1 + RELATIVE_SLACK):
            k = int(np.argmin(timing.retimed.path_speed[1:-1])) + 1 if task.samples > 2 else 0
            i = int(np.argmax(np.abs(timing.qdd[k]) / arm.acceleration_limits))
            return [Failure(k, float(t[k]), task.describe_sample(k),
                            f"joint {arm.joint_names[i]} acceleration limit "
                            f"({arm.acceleration_limits[i]:.2f} rad/s^2): the path needs "
                            f"{timing.time_scale:.1f}x the demonstrated time, more than the "
                            f"{cap:g}x allowed")]
        return []
