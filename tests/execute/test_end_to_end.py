"""Simulated demonstration -> recognizer -> planner -> joint trajectory, checked by forward kinematics.

The trajectories are checked from their JSON form alone (contract section 4)
against the recognized constraint (contract section 3), with a model built
afresh from the URDF: nothing the planner computed about its own plan is used.
"""

import dataclasses
import math

import numpy as np
import pytest
from conftest import PULL_BAR_STANDOFF_M
from scipy.spatial.transform import Rotation

from execute.environment import EnvironmentSettings
from execute.planner import PlanSettings, plan
from execute.slip_schedule import half_width
from recognize import recognize, recording_from_columns
from recognize.readers.tongs import DEFAULT_TONGS
from recognize.simulation.scenario import toaster_door_slip
from recognize.simulation.simulate import simulate
from robots.arms import load_arm

POSITION_TOL = 2e-3
ORIENTATION_TOL = math.radians(1.0)
# The planner resamples the 50 ms demonstration samples at 100 Hz and smooths
# them (0.15 s); against the raw samples, linearly interpolated, allow this much more.
RESAMPLING_SLACK = 0.5e-3


def _recognized(scenario, seed):
    return recognize(recording_from_columns(simulate(scenario, seed=seed).columns,
                                            DEFAULT_TONGS)).result.to_dict()


@pytest.fixture(scope="module")
def door():
    """The toaster door (slip), recognized, and its plans on the Panda: rigid with the default
    environment, slip with the handle on a 15 cm pull bar (``"slip"``) and at the default 5 cm
    standoff (``"slip at 5 cm"``)."""
    result = _recognized(toaster_door_slip(), seed=1)
    assert result["base"] == "axial" and result["interaction"] == "slip"
    panda = load_arm("panda")
    pull_bar = PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=PULL_BAR_STANDOFF_M))
    return result, {"rigid": plan(result, panda, "rigid").to_dict(),
                    "slip": plan(result, panda, "slip", pull_bar).to_dict(),
                    "slip at 5 cm": plan(result, panda, "slip").to_dict()}


@pytest.fixture(scope="module")
def drawer():
    scenario = dataclasses.replace(toaster_door_slip(), base="prismatic", interaction="rigid")
    result = _recognized(scenario, seed=2)
    assert result["base"] == "prismatic"
    return result, plan(result, load_arm("panda"), "rigid").to_dict()


def _limits_and_speeds_hold(traj, model, index):
    q, t = np.asarray(traj["q"]), np.asarray(traj["t"])
    assert np.all(q >= model.lowerPositionLimit[index] - 1e-9)
    assert np.all(q <= model.upperPositionLimit[index] + 1e-9)
    speed = np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None]
    assert np.all(speed <= model.velocityLimit[index] * (1 + 1e-6))


def _door_angles(P, params):
    """Angle of each tool position about the recognized hinge, from zero_direction (rad, unwrapped)."""
    axis, center = np.asarray(params["axis"]), np.asarray(params["center"])
    e0 = np.asarray(params["zero_direction"])
    e1 = np.cross(axis, e0)
    radial = P - center
    return np.unwrap(np.arctan2(radial @ e1, radial @ e0)), radial, axis


@pytest.mark.parametrize("strategy", ["slip", "rigid"])
def test_door_tool_point_follows_the_recognized_arc(independent_tool_poses, door, strategy):
    result, plans = door
    traj = plans[strategy]
    assert traj["feasible"], traj.get("infeasible")
    P, R, model, index = independent_tool_poses(traj)
    params = result["parameters"]
    angle, radial, axis = _door_angles(P, params)
    # On the recognized circle: in its plane, at its radius.
    in_plane = radial - np.outer(radial @ axis, axis)
    off_circle = np.hypot(radial @ axis, np.linalg.norm(in_plane, axis=1) - params["radius"])
    assert off_circle.max() < POSITION_TOL
    # Where the demonstration was at that (demonstrated) time.
    demo = result["demonstration"]
    # Sample k is the demonstration at k / rate (the timing moves samples, not the path).
    t_demo = np.linspace(0.0, demo["t"][-1] - demo["t"][0], len(traj["t"]))
    expected = np.interp(t_demo, np.asarray(demo["t"]) - demo["t"][0], demo["coordinate"])
    along = params["radius"] * np.abs(angle - expected)
    assert along.max() < POSITION_TOL + RESAMPLING_SLACK
    _limits_and_speeds_hold(traj, model, index)


def test_the_door_leaf_5_cm_behind_the_handle_meets_the_bounded_slip_hand(door):
    """The toaster door opens 80 deg, beyond 2 atan(mu): no still hand keeps the pull within atan(mu)
    of the finger travel (physics loses the grasp), so the slip hand turns by the cone's schedule and
    the handle turns 2 alpha in the fingers; with the handle 5 cm off the leaf every grasp the cone
    allows puts the Panda's hand against the leaf, and the plan says so before tracking anything."""
    _, plans = door
    traj = plans["slip at 5 cm"]
    assert not traj["feasible"]
    why = traj["infeasible"][0]["why"]
    assert why.startswith("every grasp that keeps the pull on the turning handle within the friction cone puts panda_")
    assert "against the door leaf" in why


def test_door_slip_rule_holds(independent_tool_poses, door):
    result, plans = door
    _, R, _, _ = independent_tool_poses(plans["slip"])
    slip_world = np.asarray(result["parameters"]["slip_axis"])
    a = R @ np.asarray(plans["slip"]["tool_slip_axis"])
    assert np.arccos(np.clip(np.abs(a @ slip_world), 0, 1)).max() < ORIENTATION_TOL


def test_door_rigid_rule_holds(independent_tool_poses, door):
    result, plans = door
    P, R, _, _ = independent_tool_poses(plans["rigid"])
    angle, _, axis = _door_angles(P, result["parameters"])
    # The hand turns with the door: R(k) = Rot(axis, angle_k - angle_0) R(0).
    turned = Rotation.from_rotvec(np.outer(angle - angle[0], axis)).as_matrix() @ R[0]
    error = Rotation.from_matrix(np.transpose(turned, (0, 2, 1)) @ R).magnitude()
    assert error.max() < ORIENTATION_TOL


def test_door_slip_turns_the_hand_2_alpha_less_than_rigid(independent_tool_poses, door):
    """The rigid hand turns the door's swing; the bounded slip hand the swing less 2 alpha (the turn
    the handle makes in the fingers, alpha = CONE_FRACTION atan(mu)), by FK of the written joints."""
    result, plans = door
    axis = np.asarray(result["parameters"]["slip_axis"])
    turns = {}
    for strategy in ("rigid", "slip"):
        _, R, _, _ = independent_tool_poses(plans[strategy])
        rotvec = Rotation.from_matrix(R @ R[0].T).as_rotvec()
        turns[strategy] = np.abs(rotvec @ axis).max()
    swing = abs(result["demonstration"]["coordinate"][-1] - result["demonstration"]["coordinate"][0])
    alpha = half_width(plans["slip"]["metrics"]["grip_force_N"]["mu"])
    assert plans["slip"]["feasible"] and plans["slip"]["metrics"]["slip"]["bounded_by_cone"]
    assert turns["rigid"] == pytest.approx(swing, abs=math.radians(1.5))
    assert turns["slip"] == pytest.approx(swing - 2 * alpha, abs=math.radians(3.0))


def test_drawer_rigid_follows_the_recognized_line_and_keeps_the_hand_still(independent_tool_poses, drawer):
    result, traj = drawer
    assert traj["feasible"], traj.get("infeasible")
    P, R, model, index = independent_tool_poses(traj)
    direction = np.asarray(result["parameters"]["direction"])
    offset = P - np.asarray(result["parameters"]["origin"])
    off_line = np.linalg.norm(offset - np.outer(offset @ direction, direction), axis=1)
    assert off_line.max() < POSITION_TOL
    demo = result["demonstration"]
    # Sample k is the demonstration at k / rate (the timing moves samples, not the path).
    t_demo = np.linspace(0.0, demo["t"][-1] - demo["t"][0], len(traj["t"]))
    expected = np.interp(t_demo, np.asarray(demo["t"]) - demo["t"][0], demo["coordinate"])
    assert np.abs(offset @ direction - expected).max() < POSITION_TOL + RESAMPLING_SLACK
    assert Rotation.from_matrix(np.transpose(R[:1], (0, 2, 1)) @ R).magnitude().max() < ORIENTATION_TOL
    _limits_and_speeds_hold(traj, model, index)
