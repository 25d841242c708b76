"""execute.no_start: the plan when no start holds the handle says why, and the limits its arm has."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin

from execute.planner import PlanSettings, plan
from execute.trajectory import Trajectory
from robots.arms import load_arm


def test_a_plan_with_no_start_writes_the_arms_limits_as_a_planned_one_does(door_result):
    """Its base 5 m from the door: out of reach, the arm held at its reference, infeasible; its
    ``limits`` are the arm's (positions and velocities from the URDF, accelerations, jerks and the
    grip range from robots.limits) and equal a feasible plan's of the same arm and settings."""
    panda = load_arm("panda")
    result = door_result(duration=1.0)
    far = plan(result, panda, "rigid", PlanSettings(world_T_base=pin.SE3(np.eye(3), np.array([5.0, 0, 0]))))
    assert not far.feasible and far.infeasible_reason.startswith("out of reach")
    written = json.loads(json.dumps(far.to_dict()))
    limits = written["limits"]
    np.testing.assert_allclose(limits["position_lower"], panda.lower_limits)
    np.testing.assert_allclose(limits["position_upper"], panda.upper_limits)
    np.testing.assert_allclose(limits["velocity"], panda.velocity_limits)
    np.testing.assert_allclose(limits["acceleration"], panda.acceleration_limits)
    assert limits["grip_force_N"]["continuous"] == panda.limits.grip_continuous_N == 70.0
    assert "qd" not in written and "qdd" not in written        # nothing was timed
    assert limits == json.loads(json.dumps(plan(result, panda, "rigid").to_dict()))["limits"]
    assert Trajectory.from_dict(written).limits == limits     # read back as written (contract §4 kept)
