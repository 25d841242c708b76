"""Check: the arm clear of the environment's obstacles (:mod:`execute.environment_check`)."""

from __future__ import annotations

from execute.checks.self_collision import joint_samples
from execute.problem import Candidate
from execute.trajectory import Failure


class EnvironmentClearanceCheck:
    """Contacts (closer than the environment's clearance) wherever some joint moved
    ``resolution_rad`` or a moving obstacle 1 cm since the last check; passes when
    the plan has no environment.

    ``checks``: how many configurations the last call checked.
    """

    def __init__(self, resolution_rad: float):
        self.resolution_rad = resolution_rad
        self.checks = 0

    def failures(self, candidate: Candidate) -> list[Failure]:
        contact = candidate.problem.contact
        if contact is None:
            self.checks = 0
            return []
        # with no obstacle moving, the self-collision check's samples
        known = joint_samples(candidate, self.resolution_rad) if not contact.moving else None
        k, pair, self.checks = contact.first_along(candidate.fine.Q, self.resolution_rad, indices=known)
        if k is None:
            return []
        return [Failure(k, float(candidate.t[k]), candidate.problem.task.describe_sample(k),
                        f"{pair[0]} would touch the {pair[1]} (closer than "
                        f"{contact.environment.settings.clearance_m * 1e3:.0f} mm)")]
