"""Check: the arm clear of itself along the joint path (:mod:`execute.self_collision`)."""

from __future__ import annotations

from execute.checked_samples import checked_samples
from execute.problem import Candidate
from execute.trajectory import Failure


def joint_samples(candidate: Candidate, resolution_rad: float) -> list[int]:
    """The samples of ``candidate``'s joint path where some joint moved ``resolution_rad`` since
    the last (:func:`execute.checked_samples.checked_samples`), derived once per candidate: the
    environment's check looks at the same samples where no obstacle moves."""
    return candidate.once(("joint_samples", resolution_rad),
                          lambda candidate: checked_samples(candidate.fine.Q, resolution_rad))


class SelfCollisionCheck:
    """Self-collision checked wherever some joint moved ``resolution_rad`` since the last check.

    ``checks``: how many configurations the last call checked.
    """

    def __init__(self, resolution_rad: float):
        self.resolution_rad = resolution_rad
        self.checks = 0

    def failures(self, candidate: Candidate) -> list[Failure]:
        checker = candidate.problem.cache.self_collision
        k, pair, self.checks = checker.first_along(candidate.fine.Q, self.resolution_rad,
                                                   joint_samples(candidate, self.resolution_rad))
        if k is None:
            return []
        return [Failure(k, float(candidate.t[k]), candidate.problem.task.describe_sample(k),
                        f"self-collision between {pair[0]} and {pair[1]}")]
