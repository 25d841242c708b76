"""SelfCollisionCheck: a path through a self-collision fails at it, naming the pair; a clear path passes."""

import numpy as np
from candidates import door_candidate, with_path

from execute.checks.self_collision import SelfCollisionCheck


def test_a_clear_path_passes_and_counts_its_checks(panda):
    candidate = door_candidate(panda)
    check = SelfCollisionCheck(0.05)
    assert check.failures(candidate) == []
    assert 2 <= check.checks <= len(candidate.fine.Q)


def test_a_path_into_a_self_collision_fails_there(panda):
    candidate = door_candidate(panda)
    collider = candidate.problem.cache.self_collision
    rng = np.random.default_rng(3)
    colliding = next(q for q in rng.uniform(panda.lower_limits, panda.upper_limits, (2000, panda.nq))
                     if collider.in_collision(q))
    Q = candidate.fine.Q.copy()
    Q[300:] = colliding
    [failure] = SelfCollisionCheck(0.05).failures(with_path(candidate, Q))
    assert failure.sample == 300
    first, second = collider.colliding_pair(colliding)
    assert failure.why == f"self-collision between {first} and {second}"
