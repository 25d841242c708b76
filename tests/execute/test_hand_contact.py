"""execute.hand_contact: the hand placed by the tool pose alone touches exactly when full kinematics
says so; swept along a slip schedule it finds the first sample that touches, and the answer is kept
per task and grasp in the world, whatever the base."""

from types import SimpleNamespace

import numpy as np
import pinocchio as pin
from conftest import make_door_result

from execute.environment import EnvironmentSettings, environment_for
from execute.environment_check import EnvironmentCheck
from execute.hand_contact import HandContact, HandSweeps
from execute.planner_cache import PlannerCache
from execute.start_search import grasp_family
from execute.task import base_task, task_from_result
from slipkit.core.rotations import rotations_about_axis

BASE = pin.SE3(np.eye(3), np.zeros(3))


def test_the_hand_placed_by_the_tool_pose_touches_exactly_when_full_kinematics_says_so(panda):
    """HandContact (the last joint's geometries placed from the tool pose alone) against the
    environment check's own collision pass after full forward kinematics, at IK solutions of
    the grasp family at a drawer handle: the same verdict for every hand pair, both verdicts seen."""
    from conftest import make_drawer_result

    from execute.start_search import handle_axis_candidates

    result = make_drawer_result()
    task = task_from_result(result, 100.0)
    contact = EnvironmentCheck(panda, environment_for(task, result), BASE)
    hand, btask = HandContact(contact), base_task(task, BASE)
    ik = PlannerCache(panda).diff_ik(2e-3, 1.0)
    p0 = btask.positions[0]
    verdicts = []
    for R0, _ in grasp_family(handle_axis_candidates(task, btask), p0 / np.linalg.norm(p0), ik.tool_slip_axis)[:48]:
        q, converged = ik.solve_pose(panda.q_reference, p0, R0)
        if not converged:
            continue
        touches = hand.touches(*ik.tool_pose(q))
        pin.updateGeometryPlacements(panda.model, contact.data, contact.geometry_model, contact.geometry_data, q)
        pin.computeCollisions(contact.geometry_model, contact.geometry_data, False)
        full = any(contact.geometry_data.collisionResults[k].isCollision() for k in hand.pairs)
        assert touches == full
        verdicts.append(touches)
    assert any(verdicts) and not all(verdicts)


def test_a_hand_swept_along_a_turn_touches_first_where_its_pose_at_that_sample_does(panda):
    """A 90 deg door at the default 5 cm standoff, the hand turned about the handle axis: the first
    sample the sweep names touches at that sample (HandContact.touching), the checked ones before it
    do not; from a turned base the kept answer is the same grasp's."""
    result = make_door_result(radius=0.4, degrees=90.0, center=(0.55, 0.0, 0.45))
    task = task_from_result(result, 100.0)
    environment = environment_for(task, result, EnvironmentSettings())
    contact = EnvironmentCheck(panda, environment, BASE)
    hand, btask = HandContact(contact), base_task(task, BASE)
    axis = btask.handle_axis / np.linalg.norm(btask.handle_axis)
    turn = rotations_about_axis(axis, np.linspace(0.0, -0.6, len(btask.positions)))
    p0 = btask.positions[0]
    found = []
    for R0, _ in grasp_family([axis], p0 / np.linalg.norm(p0), np.array([1.0, 0.0, 0.0]))[:24]:
        if hand.touches(p0, R0):
            continue
        touch = hand.touching_along(btask, turn, R0)
        if touch is None:
            continue
        k, pair = touch
        assert hand.touching(btask.positions[k], turn[k] @ R0, k) == pair
        assert all(hand.touching(btask.positions[j], turn[j] @ R0, j) is None for j in range(0, k, 10))
        found.append(k)
    assert found and max(found) > 0
    sweeps, world_axis = HandSweeps(), task.handle_axis / np.linalg.norm(task.handle_axis)
    strategy = SimpleNamespace(schedule=object(),   # a strategy whose hand turns as above, in any base
                               turn=lambda b: rotations_about_axis(b.base_R_world @ world_axis,
                                                                   np.linspace(0.0, -0.6, len(b.positions))))
    R0 = grasp_family([axis], p0 / np.linalg.norm(p0), np.array([1.0, 0.0, 0.0]))[0][0]
    first = sweeps.touching(task, btask, hand, strategy, R0)
    assert first == hand.touching_along(btask, turn, R0)
    turned_base = pin.SE3(rotations_about_axis(np.array([0.0, 0.0, 1.0]), np.array([0.4]))[0], np.zeros(3))
    other = base_task(task, turned_base)
    elsewhere = HandContact(EnvironmentCheck(panda, environment, turned_base))
    assert elsewhere.touching_along(other, strategy.turn(other), other.base_R_world @ R0) == first  # the same
    sweeps.answers = {key: "kept" for key in sweeps.answers}
    assert sweeps.touching(task, other, elsewhere, strategy, other.base_R_world @ R0) == "kept"   # not redone
    bar = environment_for(task, result, EnvironmentSettings(handle_standoff_m=0.15))
    on_bar = HandContact(EnvironmentCheck(panda, bar, BASE))
    assert sweeps.touching(task, btask, on_bar, strategy, R0) == on_bar.touching_along(btask, turn, R0)  # redone
