"""Check: a slip plan's hand keeps still about the slip axis, so that the handle turns in the fingers."""

from __future__ import annotations

import numpy as np

from execute.problem import Candidate
from execute.pull_cone import turn_about
from execute.trajectory import Failure

#: How far (deg) a slip plan's hand may turn about the slip axis (the rollout's tolerance,
#: execute.physics.settings). Further, the hand turns the handle with it at a slip plan's
#: grip, which passes less than the handle's torque (execute.grip): it is no slip plan.
HAND_STILL_TOLERANCE_DEG = 5.0


class SlipHandStillCheck:
    """Slip plans only: the tool's turn about the slip axis (base frame, from the start)
    within :data:`HAND_STILL_TOLERANCE_DEG` at every sample."""

    def failures(self, candidate: Candidate) -> list[Failure]:
        if candidate.problem.strategy.name != "slip":
            return []
        R = candidate.fine.R
        axis = R[0] @ np.asarray(candidate.start.tool_slip_axis, float)
        turn = np.degrees(np.abs(turn_about(R, axis / np.linalg.norm(axis))))
        beyond = np.flatnonzero(turn > HAND_STILL_TOLERANCE_DEG)
        if len(beyond) == 0:
            return []
        k = int(beyond[0])
        return [Failure(k, float(candidate.t[k]), candidate.problem.task.describe_sample(k),
                        f"the hand turns {turn.max():.1f} deg about the slip axis (steering clear or "
                        f"following the handle); a slip plan keeps it within {HAND_STILL_TOLERANCE_DEG:g} deg, "
                        f"so that the handle turns in the fingers")]
