"""execute.pull_cone in physics: the slip plan the planner calls feasible holds its grasp and turns
the handle; the one it refuses by the cone loses its grasp in the rollout.

Two doors on the Panda, the same but for their opening, with the handle standing 15 cm off the
leaf (a pull bar: the finger travel along the pull puts the 20 cm wide hand across the door's
motion, which a 5 cm standoff does not leave room for): 50 deg, within 2 atan(mu) = 60 deg, and
90 deg, whose centred grasp still has the pull 45 deg off the finger travel at both ends."""

from __future__ import annotations

import math

import pytest
from conftest import make_door_result

from execute.environment import EnvironmentSettings
from execute.physics import rollout
from execute.planner import PlanSettings, plan

SETTINGS = PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=0.15))


@pytest.fixture(scope="module")
def doors(panda):
    """{degrees: (result, slip plan dict, rollout)} for a 50 and a 90 deg door."""
    out = {}
    for degrees in (50, 90):
        result = make_door_result(radius=0.4, degrees=degrees, center=(0.55, 0.0, 0.45))
        trajectory = plan(result, panda, "slip", SETTINGS).to_dict()
        out[degrees] = result, trajectory, rollout(result, trajectory, measure_creep=False)
    return out


def test_a_slip_plan_called_feasible_keeps_its_grasp_and_turns_the_handle(doors):
    result, trajectory, answer = doors[50]
    assert trajectory["feasible"], trajectory["infeasible"]
    assert answer.success, answer.reasons
    figures = answer.figures
    assert not figures["grasp_lost"]
    turn = figures["turn_in_hand_deg"]
    assert abs(turn["achieved_end"]) > 45.0                 # the handle turned in the fingers ...
    assert turn["error_max"] < 5.0                           # ... as planned
    assert figures["coordinate"]["error_max"] < 3.0          # and the door followed the hand


def test_a_slip_plan_refused_by_the_cone_loses_its_grasp_in_the_rollout(doors):
    result, trajectory, answer = doors[90]
    assert not trajectory["feasible"]
    mu = trajectory["metrics"]["grip_force_N"]["mu"]
    first = trajectory["infeasible"][0]["why"]
    assert first.startswith("the pull on the turning handle lies ") and "the pull sweeps 90 deg" in first
    assert f"beyond atan(mu) = {math.degrees(math.atan(mu)):.1f} deg" in first
    assert not answer.success and answer.figures["grasp_lost"]
    assert any("grasp was lost" in reason for reason in answer.reasons)
