"""execute.no_start: the plan when no start holds the handle says why (a slip door whose every cone
grasp meets the leaf: where the grasp that stays clear longest first comes within the clearance, checked
against signed coal distances of the hand, execute.hand_clearance), and writes the limits its arm has."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest
from conftest import make_door_result

from execute.environment import EnvironmentSettings, environment_for
from execute.environment_check import EnvironmentCheck
from execute.hand_clearance import HandClearance
from execute.hand_contact import HandContact
from execute.planner import PlanSettings, plan
from execute.start_search import strategy_grasps
from execute.strategies import strategy_for
from execute.task import base_task, task_from_result
from execute.trajectory import Trajectory
from robots.arms import load_arm

PREFIX = ("every grasp that keeps the pull on the turning handle within the friction cone puts panda_hand_0 "
          "against the door leaf")


@pytest.mark.parametrize("degrees, how", [(45.0, "as the door leaf turns past the still hand"),
                                          (60.0, "as the slip schedule turns the hand")])
def test_a_slip_door_whose_cone_grasps_all_meet_the_leaf_is_refused_where_the_last_one_first_does(
        panda, degrees, how):
    """45 deg (a still hand: within 2 alpha = 48.2 deg) and 60 deg (the schedule's, beyond 2 alpha,
    though within 2 atan(mu) = 60.2 deg) on the Panda, the handle 5 cm off the leaf. The refusal
    names the leaf, not the cone. By signed distances from the plan's base (the family's turns
    about the handle are the base frame's): every grasp the planner tries has come within the
    10 mm clearance by the sample named, and one of them is clear at every tenth sample before it."""
    result = make_door_result(radius=0.4, degrees=degrees, center=(0.55, 0.0, 0.45))
    settings = PlanSettings()
    trajectory = plan(result, panda, "slip", settings)
    assert not trajectory.feasible
    failure = trajectory.failures[0]
    assert failure.why == f"{PREFIX} {how}: the one that stays clear longest meets it"
    k = failure.sample
    task = task_from_result(result, 100.0)
    assert k > 0 and failure.where == task.describe_sample(k)
    strategy = strategy_for("slip", task, settings)
    assert strategy.hand_turns is (degrees > 48.2)
    world_T_base = trajectory.world_T_base
    btask = base_task(task, world_T_base)
    environment = environment_for(task, result, EnvironmentSettings())
    clearance = HandClearance(HandContact(EnvironmentCheck(panda, environment, world_T_base)))
    turn = strategy.turn(btask) if strategy.hand_turns else np.broadcast_to(np.eye(3), btask.R_handle.shape)
    grasps = strategy_grasps(task, btask, strategy, settings, panda, np.array([1.0, 0.0, 0.0]),
                             panda.tool_slip_axis)
    before = np.arange(0, k, 10)
    clear_before = []
    for R0, _ in grasps:
        d, _, _, obstacle = clearance.along(btask.positions, turn, R0, np.r_[before, k])
        assert d < 0.01 and obstacle == "door leaf"
        clear_before.append(clearance.along(btask.positions, turn, R0, before)[0] >= 0.01)
    assert any(clear_before)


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
