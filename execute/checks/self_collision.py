"""Check: the arm clear of itself along the joint path (:mod:`execute.self_collision`)."""

from __future__ import annotations

from execute.problem import Candidate
from execute.trajectory import Failure


class SelfCollisionCheck:
    """Self-collision checked wherever some joint moved ``resolution_rad`` since the last check.

    ``checks``: how many configurations the last call checked.
    """

    def __init__(self, resolution_rad: float):
        self.resolution_rad = resolution_rad
        self.checks = 0

    def failures(self, candidate: Candidate) -> list[Failure]:
        checker = candidate.problem.cache.self_collision
        k, pair, self.checks = checker.first_along(candidate.fine.Q, self.resolution_rad)
        if k is None:
            return []
        return [Failure(k, float(candidate.t[k]), candidate.problem.task.describe_sample(k),
                        f"self-collision between {pair[0]} and {pair[1]}")]
