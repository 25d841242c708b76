"""The three strategies: their targets and rule errors against closed forms."""

import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

from execute.planner import strategy_named
from execute.strategies import BY_NAME, FREE, RIGID, SLIP
from slipkit.core.errors import SlipkitError
from slipkit.core.vocabulary import STRATEGIES

RNG = np.random.default_rng(5)
R0 = Rotation.random(random_state=1).as_matrix()
TOOL_SLIP_AXIS = np.array([1.0, 0.0, 0.0])


def test_every_strategy_of_the_vocabulary_has_an_object():
    assert tuple(BY_NAME) == STRATEGIES
    assert [strategy_named(name).name for name in STRATEGIES] == list(STRATEGIES)
    with pytest.raises(SlipkitError, match="unknown strategy 'grab'"):
        strategy_named("grab")


def test_rigid_targets_turn_with_the_handle_and_errors_are_the_angle_to_them():
    handle = Rotation.from_rotvec(np.outer(np.linspace(0, 1.2, 20), [0, 0, 1])).as_matrix()
    targets = RIGID.targets(handle, R0, TOOL_SLIP_AXIS)
    np.testing.assert_allclose(targets[7], handle[7] @ R0, atol=1e-12)
    off = Rotation.from_rotvec(RNG.normal(scale=0.1, size=(20, 3)))
    errors = RIGID.orientation_errors(targets @ off.as_matrix(), targets, TOOL_SLIP_AXIS)
    np.testing.assert_allclose(errors, off.magnitude(), atol=1e-7)
    assert np.array_equal(RIGID.at(targets, [2, 5]), targets[[2, 5]])


def test_slip_target_is_the_start_slip_axis_and_turning_about_it_costs_nothing():
    target = SLIP.targets(None, R0, TOOL_SLIP_AXIS)
    np.testing.assert_allclose(target, R0[:, 0], atol=1e-12)
    about = Rotation.from_rotvec(np.outer(np.linspace(-3, 3, 15), target)).as_matrix() @ R0
    assert SLIP.orientation_errors(about, target, TOOL_SLIP_AXIS).max() < 1e-7
    tilted = Rotation.from_rotvec(0.3 * R0[:, 1]).as_matrix() @ R0   # tilt about the tool's y
    assert SLIP.orientation_errors(tilted[None], target, TOOL_SLIP_AXIS)[0] == pytest.approx(0.3, abs=1e-9)
    # Sign carries no meaning: the axis flipped end over end is still parallel.
    flipped = Rotation.from_rotvec(math.pi * R0[:, 2]).as_matrix() @ R0
    assert SLIP.orientation_errors(flipped[None], target, TOOL_SLIP_AXIS)[0] < 1e-7
    world_R_base = Rotation.random(random_state=2).as_matrix()
    np.testing.assert_allclose(SLIP.world_slip_axis(world_R_base, target, TOOL_SLIP_AXIS), world_R_base @ target)


def test_free_has_no_rule():
    rotations = Rotation.random(10, random_state=3).as_matrix()
    assert FREE.targets(None, R0, TOOL_SLIP_AXIS) is None
    assert np.all(FREE.orientation_errors(rotations, None, TOOL_SLIP_AXIS) == 0.0)
    assert FREE.world_slip_axis(np.eye(3), None, TOOL_SLIP_AXIS) is None and RIGID.world_slip_axis(np.eye(3), None, TOOL_SLIP_AXIS) is None


def test_slip_where_nothing_turns_the_handle_holds_the_hand_still_in_full():
    """A drawer's handle never turns: slip is HELD_SLIP, whose targets are the start's rotation at
    every sample (a turn about the slip axis now costs as much as any other, unlike SLIP's), named
    slip; a door's still hand (45 deg) stays SLIP and a wide door (90 deg) a BoundedSlip."""
    from conftest import make_door_result, make_drawer_result

    from execute.settings import PlanSettings
    from execute.strategies import HELD_SLIP, BoundedSlip, strategy_for
    from execute.task import base_task, task_from_result

    settings = PlanSettings()
    drawer = task_from_result(make_drawer_result(), 100.0)
    held = strategy_for("slip", drawer, settings)
    assert held is HELD_SLIP and held.name == "slip" and held.schedule is None
    btask = base_task(drawer, pin.SE3.Identity())
    targets = held.targets(held.turn(btask), R0, TOOL_SLIP_AXIS)
    assert targets.shape == (drawer.samples, 3, 3) and np.allclose(targets, R0, atol=1e-12)
    about = Rotation.from_rotvec(0.2 * R0[:, 0]).as_matrix() @ R0   # turned about the slip axis
    assert held.orientation_errors(about[None], targets[:1], TOOL_SLIP_AXIS)[0] == pytest.approx(0.2, abs=1e-9)
    np.testing.assert_allclose(held.world_slip_axis(np.eye(3), targets, TOOL_SLIP_AXIS), R0[:, 0], atol=1e-12)
    assert strategy_for("slip", task_from_result(make_door_result(degrees=45.0), 100.0), settings) is SLIP
    assert isinstance(strategy_for("slip", task_from_result(make_door_result(degrees=90.0), 100.0), settings),
                      BoundedSlip)
