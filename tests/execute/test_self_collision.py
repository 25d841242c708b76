"""Self-collision checks (execute.self_collision) against Pinocchio testing every pair."""

import numpy as np
import pinocchio as pin
import pytest

from execute.self_collision import SelfCollision
from robots.arms import load_arm


@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_self_collision_check_agrees_with_testing_every_pair(name):
    arm = load_arm(name)
    checker = SelfCollision(arm)
    model, geometry = arm.model, arm.collision_model
    data, geometry_data = model.createData(), geometry.createData()
    rng = np.random.default_rng(11)
    hits = 0
    for q in rng.uniform(arm.lower_limits, arm.upper_limits, (1500, arm.nq)):
        every_pair = pin.computeCollisions(model, data, geometry, geometry_data, q, False)
        assert checker.in_collision(q) == every_pair
        hits += every_pair
    assert hits > 20  # the sample holds colliding configurations too


def test_first_along_finds_the_first_colliding_sample():
    arm = load_arm("panda")
    checker = SelfCollision(arm)
    rng = np.random.default_rng(3)
    Q = rng.uniform(arm.lower_limits, arm.upper_limits, (400, arm.nq))
    colliding = [k for k, q in enumerate(Q) if checker.in_collision(q)]
    assert colliding, "the random sample holds a colliding configuration"
    # resolution 0: every sample is checked, so the first colliding one is found.
    k, pair, checks = checker.first_along(Q, 0.0)
    assert k == colliding[0] and checks == len(Q) and "?" not in pair
