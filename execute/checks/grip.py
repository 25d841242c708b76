"""Check: a grip force that holds the handle (and, for slip, lets it turn), within the gripper's rating."""

from __future__ import annotations

import numpy as np

from execute.problem import Candidate
from execute.trajectory import Failure


class GripCheck:
    """The grip-force profile (:mod:`execute.grip`) against its window and the rating."""

    def failures(self, candidate: Candidate) -> list[Failure]:
        grip, t, task = candidate.grip, candidate.t, candidate.problem.task
        failures = []
        if not grip.window_ok:
            k = int(np.argmax(grip.force_N >= grip.turn_limit_N))
            off = (f"; the plan is up to {grip.departure_max_m * 1e3:.2f} mm off the mechanism's path along "
                   "the finger travel, which the grip must also hold" if grip.departure_max_m > 0 else "")
            failures.append(Failure(k, float(t[k]), task.describe_sample(k),
                                    "no grip force both holds the handle and lets it turn "
                                    f"(load too high for the handle torque{off})"))
        if not grip.within_rating:
            k = int(np.argmax(grip.force_N > grip.max_force_N))
            failures.append(Failure(k, float(t[k]), task.describe_sample(k),
                                    f"needs {grip.force_N.max():.3g} N of grip force, more than the "
                                    f"gripper's {grip.max_force_N:g} N continuous rating "
                                    f"(mu {grip.mu:g}, {grip.mu_source})"))
        return failures
