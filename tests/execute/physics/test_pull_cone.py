"""execute.pull_cone and execute.slip_schedule in physics: the slip plans the planner calls feasible
hold their grasp and turn the handle as planned; the still-hand plan the cone refuses loses its grasp.

Doors on the Panda with the handle standing 15 cm off the leaf (a pull bar: the finger travel along
the pull puts the 20 cm wide hand across the door's motion, which a 5 cm standoff does not leave room
for): 45 deg, within 2 alpha = 48 deg (alpha = CONE_FRACTION atan(mu)), where the hand keeps still; 90 and 120 deg, beyond it, where
the hand turns by the cone's schedule (90 - 2 alpha and 120 - 2 alpha) and the handle turns 2 alpha in
the fingers, alpha = CONE_FRACTION atan(mu). The same 90 deg door planned with the hand kept still
(``bounded_slip=False``, the plan before the schedule) has the pull 45 deg off the finger travel at
both ends: refused by the cone, and physics loses the grasp. And a crank turned a full circle (the
crank demo's), whose bounded slip plan turns the hand 360 - 2 alpha."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import make_door_result
from scipy.spatial.transform import Rotation

from execute.environment import EnvironmentSettings
from execute.physics import rollout
from execute.physics.settings import RolloutSettings
from execute.physics.verdict import reasons
from execute.planner import PlanSettings, plan
from execute.slip_schedule import half_width

SETTINGS = PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=0.15))
STILL = PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=0.15), bounded_slip=False)


@pytest.fixture(scope="module")
def doors(panda):
    """{(degrees, bounded): (result, slip plan dict, rollout)}."""
    out = {}
    for degrees, settings in ((45, SETTINGS), (90, SETTINGS), (120, SETTINGS), (90, STILL)):
        result = make_door_result(radius=0.4, degrees=degrees, center=(0.55, 0.0, 0.45))
        trajectory = plan(result, panda, "slip", settings).to_dict()
        out[degrees, settings.bounded_slip] = result, trajectory, rollout(result, trajectory, measure_creep=False)
    return out


def test_a_slip_plan_called_feasible_keeps_its_grasp_and_turns_the_handle(doors):
    result, trajectory, answer = doors[45, True]
    assert trajectory["feasible"], trajectory["infeasible"]
    assert not trajectory["metrics"]["slip"]["bounded_by_cone"]          # a still hand holds it
    assert answer.success, answer.reasons
    figures = answer.figures
    assert not figures["grasp_lost"]
    turn = figures["turn_in_hand_deg"]
    assert abs(turn["achieved_end"]) > 40.0                 # the handle turned in the fingers ...
    assert turn["error_max"] < 5.0                           # ... as planned
    assert figures["coordinate"]["error_max"] < 3.0          # and the door followed the hand


@pytest.mark.parametrize("degrees", [90, 120])
def test_a_wide_doors_bounded_slip_plan_keeps_its_grasp_and_the_handle_turns_2_alpha_in_the_fingers(doors, degrees):
    result, trajectory, answer = doors[degrees, True]
    assert trajectory["feasible"], trajectory["infeasible"]
    alpha = math.degrees(half_width(trajectory["metrics"]["grip_force_N"]["mu"]))
    assert trajectory["metrics"]["slip"]["bounded_by_cone"]
    assert answer.success, answer.reasons
    figures = answer.figures
    assert not figures["grasp_lost"]
    turn = figures["turn_in_hand_deg"]
    assert abs(turn["achieved_end"]) == pytest.approx(2 * alpha, abs=4.0)   # measured in MuJoCo
    assert turn["error_max"] < 5.0
    assert figures["hand_turn_planned_deg"] == pytest.approx(degrees - 2 * alpha, abs=4.0)
    assert figures["coordinate"]["error_max"] < 3.0


def test_the_same_doors_still_hand_plan_is_refused_by_the_cone_and_loses_its_grasp(doors):
    result, trajectory, answer = doors[90, False]
    assert not trajectory["feasible"]
    mu = trajectory["metrics"]["grip_force_N"]["mu"]
    first = trajectory["infeasible"][0]["why"]
    assert first.startswith("the pull on the turning handle lies ") and "the pull sweeps 90 deg" in first
    assert f"beyond atan(mu) = {math.degrees(math.atan(mu)):.1f} deg" in first
    assert not answer.success and answer.figures["grasp_lost"]
    assert any("grasp was lost" in reason for reason in answer.reasons)


def test_a_bounded_plan_whose_handle_would_not_turn_in_the_hand_is_failed_as_rigid(doors):
    """The rollout trusts the plan's word that its hand turns by the cone (``metrics.slip``), but
    not a plan whose handle would then not slip: the 90 deg door's rigid plan relabelled slip."""
    _, _, answer = doors[90, True]
    figures = dict(answer.figures, turn_in_hand_deg=dict(answer.figures["turn_in_hand_deg"], planned_end=0.5))
    said = reasons("slip", "hinge", figures, RolloutSettings(), None, slip_bounded=True)
    assert any("a rigid plan at a slip plan's grip" in reason for reason in said)
    assert reasons("slip", "hinge", answer.figures, RolloutSettings(), None, slip_bounded=True) == []


@pytest.fixture(scope="module")
def crank(panda):
    """The crank demo's crank (demos/crank.py): recognized, its bounded slip plan, and the rollout."""
    import slipkit
    from recognize.simulation.scenario import Scenario

    tongs = Rotation.from_matrix(np.column_stack([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])).as_quat()
    scenario = Scenario("axial", "slip", duration_s=6.0, rate_hz=100.0, hinge_axis=(0.0, 1.0, 0.0),
                        center_m=(0.0, 0.5, 1.0), radius_m=0.12, swing_deg=360.0, zero_direction=(0.0, 0.0, 1.0),
                        slip_deg=360.0, tong_quaternion=tuple(tongs), grip_force_N=(3.0, 6.0))
    result = slipkit.recognize(slipkit.simulate(scenario, seed=0).to_recording()).result
    trajectory = slipkit.compare(result, panda, strategies=("rigid", "slip")).trajectories["slip"].to_dict()
    return result, trajectory, rollout(result, trajectory, measure_creep=False)


def test_the_cranks_bounded_slip_plan_keeps_its_grasp_turning_the_hand_360_less_2_alpha(crank):
    result, trajectory, answer = crank
    assert trajectory["feasible"], trajectory["infeasible"]
    alpha = math.degrees(half_width(trajectory["metrics"]["grip_force_N"]["mu"]))
    assert trajectory["metrics"]["slip"]["bounded_by_cone"]
    assert answer.success, answer.reasons
    assert abs(answer.figures["turn_in_hand_deg"]["achieved_end"]) == pytest.approx(2 * alpha, abs=4.0)
    assert answer.figures["coordinate"]["error_max"] < 3.0
