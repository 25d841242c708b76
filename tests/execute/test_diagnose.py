"""Why a plan fails: each cause constructed, and the explanation checked against the trajectory.

Every check reads the trajectory (joint rows, times) and a model built afresh
from the URDF, not the planner's own numbers.
"""

import dataclasses
import math
import re

import numpy as np
import pinocchio as pin
import pytest

from execute.diagnose import Miss, explain
from execute.planner import PlanSettings, plan
from robots.arms import load_arm

BASE = pin.SE3(np.eye(3), np.zeros(3))      # the arm's base at the world origin
DOOR = dict(radius=0.3, degrees=90, center=(0.55, 0.0, 0.45))


@pytest.fixture(scope="module")
def panda():
    return load_arm("panda")


@pytest.fixture(scope="module")
def urdf_model(panda):
    return pin.buildModelFromUrdf(panda.urdf_path)


def _variant(arm, **limits):
    """The arm with other limits (a model copy carries them too)."""
    model = pin.Model(arm.model)
    if "velocity_limits" in limits:
        model.velocityLimit = limits["velocity_limits"]
    return dataclasses.replace(arm, model=model, **limits)


def _first_failure(trajectory):
    assert not trajectory.feasible
    return trajectory.failures[0]


def _joint_index(urdf_model, name):
    return urdf_model.joints[urdf_model.getJointId(name)].idx_q


def test_joint_position_limit_names_the_joint_that_is_at_it(door_result, panda, urdf_model):
    # A rigid full-circle crank, the base at the origin: the hand must turn 360 deg with it.
    trajectory = plan(door_result(radius=0.15, degrees=360, interaction="rigid", center=(0.5, 0, 0.5)),
                      panda, "rigid", PlanSettings(world_T_base=BASE, environment=False))
    failure = _first_failure(trajectory)
    match = re.match(r"joint (\S+) at its (lower|upper) position limit \((-?\d+\.\d+) rad\)",
                     failure.why)
    assert match, failure.why
    name, side, value = match.group(1), match.group(2), float(match.group(3))
    idx = _joint_index(urdf_model, name)
    limit = (urdf_model.lowerPositionLimit if side == "lower" else urdf_model.upperPositionLimit)[idx]
    assert value == pytest.approx(limit, abs=1e-3)
    column = trajectory.q[: failure.sample + 1, panda.joint_names.index(name)]
    assert np.abs(column - limit).min() < 2e-3


def test_speed_that_no_time_scale_allows_names_the_velocity_limit(door_result, panda):
    settings = PlanSettings(world_T_base=BASE, bounded_slip=False)
    result = door_result(**DOOR)
    # The path itself is fine; the 90 deg door's still-hand slip plan is refused only by the cone,
    # which no speed changes (execute.pull_cone): the cause asked about is the first of the others.
    assert all(f.why.startswith("the pull on the turning handle") for f in plan(result, panda, "slip", settings).failures)
    slow = _variant(panda, velocity_limits=panda.velocity_limits * 0.004)
    trajectory = plan(result, slow, "slip", settings)
    failure = next(f for f in trajectory.failures if not f.why.startswith("the pull on the turning handle"))
    match = re.match(r"joint (\S+) velocity limit \((\d+\.\d+) rad/s\): too slow for the path "
                     r"even at 10x the demonstrated time", failure.why)
    assert match, failure.why
    i = slow.joint_names.index(match.group(1))
    # On the way to the miss the named joint ran at its (slowed) limit at 10x the
    # demonstrated time (the demonstration: uniform samples over its duration).
    demonstrated_dt = (trajectory.metrics["timing"]["demonstrated_duration_s"]
                       / (len(trajectory.t) - 1))
    speed = np.abs(np.diff(trajectory.q, axis=0)) / (10 * demonstrated_dt)
    assert speed[: failure.sample, i].max() == pytest.approx(slow.velocity_limits[i], rel=1e-3)
    assert failure.position_error_mm > 2.0 or failure.orientation_error_deg > 1.0


def test_time_scale_cap_reports_the_factor_the_path_needs(door_result, panda):
    slow = _variant(panda, velocity_limits=panda.velocity_limits * 0.02)
    # the still hand's path (its cone aside): the timing is what is asked about
    trajectory = plan(door_result(**DOOR), slow, "slip", PlanSettings(world_T_base=BASE, bounded_slip=False))
    failure = next(f for f in trajectory.failures if "the path needs" in f.why)
    match = re.search(r"joint (\S+) velocity limit .* needs (\d+\.\d)x the demonstrated time, "
                      r"more than the 10x allowed", failure.why)
    assert match, failure.why
    # The demonstration: uniform samples over its duration.
    demonstrated_dt = (trajectory.metrics["timing"]["demonstrated_duration_s"]
                       / (len(trajectory.t) - 1))
    needed = np.abs(np.diff(trajectory.q, axis=0)) / (demonstrated_dt * slow.velocity_limits)
    assert float(match.group(2)) == pytest.approx(needed.max(), abs=0.06)
    assert slow.joint_names[int(np.argmax(needed.max(axis=0)))] == match.group(1)


def test_out_of_reach_midway_gives_the_distance_from_the_shoulder(drawer_result, panda, urdf_model):
    # A drawer pulled 0.6 m straight away from the base: reachable at first, not at the end
    # (no environment: the base would stand inside the cabinet).
    trajectory = plan(drawer_result(travel=0.6, direction=(1, 0, 0), origin=(0.5, 0.0, 0.4)),
                      panda, "rigid", PlanSettings(world_T_base=BASE, environment=False))
    failure = _first_failure(trajectory)
    assert failure.sample > 0
    match = re.match(r"out of reach \((\d+\.\d+) m from the shoulder, reach (\d+\.\d+) m\)",
                     failure.why)
    assert match, failure.why
    data = urdf_model.createData()
    pin.forwardKinematics(urdf_model, data, pin.neutral(urdf_model))
    shoulder = data.oMi[urdf_model.getJointId("panda_joint2")].translation  # on joint 1's axis
    target = trajectory.tool_position_world[failure.sample]  # base frame = world here
    distance = np.linalg.norm(target - shoulder)
    assert float(match.group(1)) == pytest.approx(distance, abs=1e-3)
    # The reach it quotes is no less than what random configurations reach.
    tcp = urdf_model.addFrame(pin.Frame("tcp", 7, urdf_model.getFrameId("panda_hand"),
                                        urdf_model.frames[urdf_model.getFrameId("panda_hand")].placement
                                        * pin.SE3(np.eye(3), np.array([0, 0, 0.1034])),
                                        pin.FrameType.OP_FRAME))
    data = urdf_model.createData()
    rng = np.random.default_rng(5)
    farthest = 0.0
    for q in rng.uniform(urdf_model.lowerPositionLimit, urdf_model.upperPositionLimit, (300, 9)):
        pin.framesForwardKinematics(urdf_model, data, q)
        farthest = max(farthest, np.linalg.norm(data.oMf[tcp].translation - shoulder))
    assert float(match.group(2)) >= farthest - 1e-3
    assert distance > 0.97 * float(match.group(2))


def test_self_collision_names_a_pair_that_collides(drawer_result, panda):
    import example_robot_data

    # A drawer pulled low towards the base's own column.
    trajectory = plan(drawer_result(travel=0.5, direction=(-1, 0, 0), origin=(0.55, 0.0, 0.15)),
                      panda, "rigid", PlanSettings(world_T_base=BASE))
    failure = next(f for f in trajectory.failures if f.why.startswith("self-collision"))
    first, second = re.match(r"self-collision between (\S+) and (\S+)$", failure.why).groups()
    robot = example_robot_data.load("panda")  # a fresh model, all its geometry
    model, geometry = robot.model, robot.collision_model
    q = pin.neutral(model)
    q[[model.joints[model.getJointId(n)].idx_q for n in panda.joint_names]] = \
        trajectory.q[failure.sample]
    fingers = ("panda_finger_joint1", "panda_finger_joint2")
    q[[model.joints[model.getJointId(n)].idx_q for n in fingers]] = 0.02
    pair = pin.CollisionPair(geometry.getGeometryId(first), geometry.getGeometryId(second))
    if not geometry.existCollisionPair(pair):
        geometry.addCollisionPair(pair)
    data, geometry_data = model.createData(), geometry.createData()
    pin.updateGeometryPlacements(model, data, geometry, geometry_data, q)
    assert pin.computeCollision(geometry, geometry_data, geometry.findCollisionPair(pair))


def test_orientation_rule_alone_is_named_when_the_position_holds(door_result, panda):
    # The classification on its own: a joint path well inside its limits and
    # speeds, a position within tolerance and a slip axis 2 deg off.
    trajectory = plan(door_result(**DOOR), panda, "slip", PlanSettings(world_T_base=BASE))
    Q = trajectory.q
    miss = Miss(k=100, window=slice(90, 101), Q=Q, limited=np.zeros(len(Q), bool),
                target_position=trajectory.tool_position_world[100], position_error=0.5e-3,
                position_tol=2e-3, orientation_error=math.radians(2.0), manipulability=0.05,
                manipulability_start=0.06, dt=np.diff(trajectory.t), max_time_scale=10.0)
    why = explain(panda, "slip", miss)
    assert why.startswith("the orientation rule (the tool's slip axis parallel to the world slip axis)")
    assert "2.00 deg off" in why


@pytest.mark.parametrize("manipulability, singular", [(0.005, True), (0.05, False)])
def test_a_miss_is_put_on_a_singularity_only_where_the_manipulability_has_collapsed(door_result, panda,
                                                                                    manipulability, singular):
    """Neither reach, speed, a joint limit nor the orientation alone: a singularity if the
    manipulability fell below a quarter of the start's (0.005 of 0.06), else this start's
    tracking fell behind (0.05 of 0.06, as the Panda's rigid crank's coarse start check did)."""
    trajectory = plan(door_result(**DOOR), panda, "rigid", PlanSettings(world_T_base=BASE))
    Q = trajectory.q
    miss = Miss(k=100, window=slice(90, 101), Q=Q, limited=np.zeros(len(Q), bool),
                target_position=trajectory.tool_position_world[100], position_error=5e-3,
                position_tol=2e-3, orientation_error=0.0, manipulability=manipulability,
                manipulability_start=0.06, dt=np.diff(trajectory.t), max_time_scale=10.0)
    why = explain(panda, "rigid", miss)
    assert ("near a singularity" in why) is singular
    assert ("from this start" in why) is not singular
