"""WristStill: no rotation asked for, and turning costs the still weight of what the rigid rows charge."""

import math

import numpy as np

from execute.qp.rigid_rotation import RigidRotation
from execute.qp.wrist_still import WristStill


def test_no_rotation_is_asked_for():
    assert np.array_equal(WristStill(math.radians(1.0), 0.05).error(np.eye(3), None), np.zeros(3))


def test_turning_costs_the_still_weight_of_the_rigid_rows():
    tol = math.radians(1.5)
    ratio = WristStill(tol, 0.05).weights / RigidRotation(tol).weights
    assert np.allclose(ratio, 0.05, rtol=1e-12)
