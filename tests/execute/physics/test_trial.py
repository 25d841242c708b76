"""execute.physics.trial: the toaster demo's plans tried in physics, sabotaged plans, and repeatability."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from execute.physics import rollout
from execute.physics.settings import RolloutSettings
from slipkit.core.errors import SlipkitError


def test_the_rigid_plan_opens_the_door_with_the_handle_still_in_the_hand(toaster_rollouts):
    answer = toaster_rollouts["rigid"]
    figures = answer.figures
    assert answer.success, answer.reasons
    assert figures["coordinate"]["error_max"] < 3.0            # door angle against the plan, deg
    assert abs(figures["coordinate"]["achieved_end"][0]) > 70.0  # it really opened
    assert figures["turn_in_hand_deg"]["error_max"] < 2.0       # the handle stays with the hand
    assert not figures["grasp_lost"]
    # the pads press with the commanded force on average (their sum is twice the command)
    pads = figures["pad_force_N"]
    assert pads["left_mean"] + pads["right_mean"] == pytest.approx(2 * pads["commanded_mean"], rel=0.05)


def test_the_slip_plan_turns_the_handle_with_the_friction_couple_until_the_pull_lies_in_the_pads_plane(
        toaster, toaster_rollouts):
    """While the handle turns between the pads, their friction makes the couple
    2 mu N r (both pads sliding); that friction is then spent on the turn, so
    the pads cannot pass a pull along their own plane. The toaster's grasp has
    the finger travel 45 deg from the door's motion at the start: once the door
    has turned about 45 deg, the pull lies in the pads' plane and the handle is
    pulled out. The rollout must say so."""
    answer = toaster_rollouts["slip"]
    series, figures = answer.series, answer.figures
    settings = RolloutSettings()
    mu = toaster["slip"]["metrics"]["grip_force_N"]["mu"]
    turning = (np.abs(np.diff(series["turn_in_hand_deg"], prepend=0.0)) > 0.05) & (np.abs(series["coordinate"][:, 0]) < 30)
    couple = np.abs(series["couple_Nm"][turning])
    expected = 2 * mu * series["commanded_N"][turning] * 0.015
    assert np.median(couple / expected) == pytest.approx(1.0, abs=0.1)
    before = series["t"] < figures["grasp_lost_t"] - 0.5
    assert np.max(np.abs(series["coordinate"][before, 0] - series["planned_coordinate"][before, 0])) < 3.0
    assert np.max(np.abs(series["turn_in_hand_deg"][before] - series["planned_turn_in_hand_deg"][before])) < 5.0
    assert not answer.success and figures["grasp_lost"]
    angle_at_loss = abs(np.interp(figures["grasp_lost_t"], series["t"], series["coordinate"][:, 0]))
    assert 35.0 < angle_at_loss < 60.0
    assert any("grasp was lost" in reason for reason in answer.reasons)
    assert figures["offset_in_grasp_max_m"] > settings.lost_distance_m


@pytest.mark.parametrize("factor, why", [(5.0, "the handle locks"), (0.2, "the grasp was lost")])
def test_a_slip_plan_with_its_grip_force_scaled_fails(toaster, factor, why):
    sabotaged = copy.deepcopy(toaster["slip"])
    sabotaged["grip_force_N"] = [factor * f for f in sabotaged["grip_force_N"]]
    answer = rollout(toaster["result"], sabotaged, measure_creep=False)
    assert not answer.success
    assert any(reason.startswith(why) for reason in answer.reasons), answer.reasons
    if factor > 1:   # the couple is the friction couple at the higher grip: 2 mu N r
        mu = toaster["slip"]["metrics"]["grip_force_N"]["mu"]
        grip = np.mean(sabotaged["grip_force_N"])
        assert answer.figures["couple_Nm"]["p95"] == pytest.approx(2 * mu * grip * 0.015, rel=0.2)


def test_a_hand_that_turns_when_it_should_not_fails(toaster):
    """The rigid plan's joints (the hand turns with the door) written as a slip
    plan with the slip plan's grip, and the slip plan's joints (the hand keeps
    still) written as a rigid plan with the rigid grip: both fail."""
    turning_slip = copy.deepcopy(toaster["rigid"])
    turning_slip.update(strategy="slip", tool_slip_axis=toaster["slip"]["tool_slip_axis"],
                        grip_force_N=list(np.interp(turning_slip["t"], toaster["slip"]["t"],
                                                    toaster["slip"]["grip_force_N"])))
    still_rigid = copy.deepcopy(toaster["slip"])
    still_rigid.update(strategy="rigid", grip_force_N=list(np.interp(still_rigid["t"], toaster["rigid"]["t"],
                                                                     toaster["rigid"]["grip_force_N"])))
    first = rollout(toaster["result"], turning_slip, measure_creep=False)
    second = rollout(toaster["result"], still_rigid, measure_creep=False)
    assert not first.success and any("a slip plan keeps it still" in r for r in first.reasons)
    assert not second.success and any("rigid grasp" in r for r in second.reasons)
    # and in physics the handle really turned in the rigid grip
    assert abs(second.figures["turn_in_hand_deg"]["achieved_end"]) > 45.0


def test_same_inputs_same_rollout(toaster):
    first = rollout(toaster["result"], toaster["rigid"], measure_creep=False).to_dict()
    second = rollout(toaster["result"], toaster["rigid"], measure_creep=False).to_dict()
    first.pop("speed"), second.pop("speed")
    assert first == second


def test_every_rollout_reports_its_creep_and_contact_settings(toaster, toaster_rollouts):
    answer = toaster_rollouts["rigid"].to_dict(series=False)
    assert answer["contact_settings"]["cone"] == "elliptic" and answer["contact_settings"]["impratio"] >= 10
    assert answer["contact_settings"]["noslip_iterations"] > 0
    creep = answer["creep"]
    # a static hold at twice the turning limit creeps far less than the plan's tolerances over 5 s
    assert 0.0 <= creep["speed_mm_s"] * 5.0 < 1.0 and 0.0 <= creep["turn_deg_s"] * 5.0 < 1.0
    mu = answer["contact_settings"]["pad_mu"]
    assert mu == toaster["rigid"]["metrics"]["grip_force_N"]["mu"]     # the plan's own mu
    assert creep["grip_N"] == pytest.approx(2 * math.hypot(10.0, 0.3 / 0.015) / (2 * mu))


def test_bad_inputs_are_one_line_errors(toaster):
    with pytest.raises(SlipkitError, match="grip_force_N"):
        rollout(toaster["result"], {**toaster["rigid"], "grip_force_N": None})
    with pytest.raises(SlipkitError, match="mode"):
        rollout(toaster["result"], toaster["rigid"], mode="foot")
    with pytest.raises(SlipkitError, match="urdf"):
        rollout(toaster["result"], {**toaster["rigid"], "urdf": "nowhere/robot.urdf"})


def test_a_ur5_drawer_plan_the_planner_calls_clear_starts_clear_and_holds():
    """The UR5 has no gripper in its URDF: the planner checks a stand-in (robots.grippers) clear of the
    drawer front by its 1 cm clearance. The rollout builds that same gripper: the plan starts clear of
    the front and keeps its grasp (it was lost at t = 0 with the Franka Hand's 17 cm box on the UR5,
    the hand pressed 270 N into the front)."""
    import slipkit

    n = 501
    s = np.linspace(0, 1, n)
    result = {"base": "prismatic", "interaction": "rigid",
              "parameters": {"direction": (np.array([1.0, 0.0, -1.0]) / math.sqrt(2)).tolist(), "origin": [0.0, 0.0, 0.5]},
              "demonstration": {"t": np.linspace(0, 5, n).tolist(),
                                "coordinate": (0.15 * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)).tolist()}}
    comparison = slipkit.compare(result, slipkit.load_arm("ur5"), strategies=("rigid",))
    trajectory = comparison.trajectories["rigid"].to_dict()
    assert trajectory["feasible"], comparison.trajectories["rigid"].failures
    assert trajectory["gripper"]["stand_in"]
    answer = rollout(result, trajectory, measure_creep=False)
    assert answer.figures["environment_force_max_N"] < 1.0
    assert not answer.figures["grasp_lost"]
    assert answer.success, answer.reasons
