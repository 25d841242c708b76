"""Arm limits beyond the URDF: per-joint arrays, the documented figures on the loaded arms, defaults."""

import numpy as np
import pytest

from robots.arms import load_arm
from robots.exceptions import RobotsError
from robots.limits import DEFAULT_ACCELERATION, DEFAULT_GRIP_MAX_N, ArmLimits, default_limits, limits_for


def test_one_value_applies_to_every_joint_and_a_wrong_count_is_refused():
    limits = default_limits(acceleration=4.0)
    assert np.array_equal(limits.acceleration_array(6), np.full(6, 4.0))
    assert limits.jerk_array(6) is None
    wrong = ArmLimits(acceleration=(1.0, 2.0), jerk=None, grip_min_N=0.0, grip_continuous_N=1.0,
                      grip_peak_N=1.0, source="test")
    with pytest.raises(RobotsError, match="acceleration limits: need 3 positive values"):
        wrong.acceleration_array(3)
    with pytest.raises(RobotsError, match="need 1 positive values"):
        ArmLimits((0.0,), None, 0.0, 1.0, 1.0, "test").acceleration_array(1)


@pytest.mark.parametrize("name", ["panda", "ur5", "xarm7"])
def test_the_loaded_arms_carry_their_documented_limits(name):
    arm, documented = load_arm(name), limits_for(name)
    assert np.array_equal(arm.acceleration_limits, documented.acceleration_array(arm.nq))
    assert len(documented.acceleration) == arm.nq or len(documented.acceleration) == 1
    assert documented.grip_continuous_N <= documented.grip_peak_N
    assert arm.limits is documented


def test_the_panda_figures_are_the_datasheets():
    panda = limits_for("panda")
    assert panda.acceleration == (15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0)
    assert panda.jerk == (7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0)
    assert (panda.grip_continuous_N, panda.grip_peak_N) == (70.0, 140.0)


def test_an_unknown_arm_gets_the_conservative_defaults_and_says_so():
    limits = limits_for("some_arm")
    assert limits.acceleration == (DEFAULT_ACCELERATION,) and limits.jerk is None
    assert limits.grip_continuous_N == DEFAULT_GRIP_MAX_N and "defaults" in limits.source
    assert DEFAULT_ACCELERATION < min(min(limits_for(n).acceleration) for n in ("panda", "ur5", "xarm7"))
    as_dict = limits.as_dict()
    assert as_dict["grip_force_N"] == {"min": 0.0, "continuous": 70.0, "peak": 70.0}
