"""Planned trajectories checked by forward kinematics on a model built afresh from the URDF.

The check reads only the trajectory's JSON form (contract section 4): base
placement, tool frame and pose, joint names and q, so it shares nothing with
the planner but the URDF file.
"""

import math

import numpy as np
import pinocchio as pin
import pytest
from conftest import PULL_BAR_STANDOFF_M, SLIP_DOOR
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from execute.constraint_check import constraint_distance
from execute.environment import EnvironmentSettings
from execute.planner import PlanSettings, plan
from robots.arms import load_arm

POSITION_TOL = 2e-3
ORIENTATION_TOL = math.radians(1.0)
#: Slip between flat pads holds only on a door it can open (conftest.SLIP_DOOR: 50 deg, a
#: pull bar); a 90 deg door's slip plan is refused (execute.pull_cone) and loses its grasp in physics.
PULL_BAR = EnvironmentSettings(handle_standoff_m=PULL_BAR_STANDOFF_M)


def turn_about(R, axis):
    """Signed total turn of the hand about ``axis`` (rad), from rotations (N, 3, 3)."""
    rotvec = Rotation.from_matrix(R @ R[0].T).as_rotvec()
    return float(rotvec[-1] @ axis), float(np.linalg.norm(rotvec, axis=1).max())


@pytest.fixture(scope="module")
def door_plans(door_result, panda):
    result = door_result(**SLIP_DOOR)
    settings = PlanSettings(environment_settings=PULL_BAR)
    return result, {s: plan(result, panda, s, settings).to_dict() for s in ("rigid", "slip")}


def test_door_slip_keeps_hand_still_rigid_turns_it(check_planned, door_plans):
    result, plans = door_plans
    axis = np.array(result["parameters"]["axis"])
    for strategy, traj in plans.items():
        assert traj["feasible"], traj.get("infeasible")
        R = check_planned(traj, result)
        about, largest = turn_about(R, axis)
        if strategy == "slip":
            assert largest < math.radians(10)
        else:
            assert abs(abs(about) - math.radians(SLIP_DOOR["degrees"])) < ORIENTATION_TOL


def test_door_plans_report_their_own_errors_honestly(independent_tool_poses, door_plans):
    result, plans = door_plans
    for traj in plans.values():
        P, _, _, _ = independent_tool_poses(traj)
        error = np.linalg.norm(P - np.asarray(traj["task"]["tool_position_world"]), axis=1).max()
        assert traj["metrics"]["position_error_max_mm"] == pytest.approx(error * 1e3, abs=1e-3)
        assert len(traj["grip_force_N"]) == len(traj["t"])


def test_slip_needs_less_grip_than_rigid(door_plans):
    _, plans = door_plans
    assert max(plans["slip"]["grip_force_N"]) < min(plans["rigid"]["grip_force_N"])


def test_fast_demonstration_is_slowed_down_not_made_inaccurate(door_result, check_planned, panda):
    # rigid: the timing is the subject (a 90 deg door's slip plan is refused by the cone, execute.pull_cone)
    result = door_result(degrees=90, duration=0.3)
    traj = plan(result, panda, "rigid").to_dict()
    assert traj["feasible"], traj.get("infeasible")
    assert traj["time_scale"] > 1.5
    assert traj["t"][-1] == pytest.approx(0.3 * traj["time_scale"])
    check_planned(traj, result)
    q, t = np.asarray(traj["q"]), np.asarray(traj["t"])
    speed = np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None] / panda.velocity_limits
    h = np.diff(t)
    acceleration = 2 * np.diff(np.diff(q, axis=0) / h[:, None], axis=0) / (h[1:] + h[:-1])[:, None]
    # Time-optimal: in most sample intervals some limit is nearly reached (within
    # the timing margin), never a uniformly slow path.
    busiest = np.maximum(speed[1:], np.abs(acceleration) / panda.acceleration_limits).max(axis=1)
    assert np.median(busiest) > 0.9
    timing = traj["metrics"]["timing"]
    assert timing["method"] == "toppra"
    assert t[-1] <= timing["uniform_scaling_duration_s"] + 1e-9


@pytest.mark.parametrize("radius", [0.1, 0.15])
def test_rigid_vertical_crank_turns_the_hand_a_whole_revolution(radius, door_result, check_planned, panda,
                                                               clear_of_the_environment):
    # The hand turns 360 deg about a vertical axis. A coarse chunk of the start search
    # that cannot be linearised (6 deg and 1 cm a step, the wrist turning fast) is
    # tracked again at the fine knots, so the placement search finds a rigid start that
    # holds the whole path (before, no coarse plan met the tolerances anywhere and the
    # placements were ranked without the rigid plan; the r = 0.1 m crank was refused).
    result = door_result(radius=radius, degrees=360, interaction="rigid")
    traj = plan(result, panda, "rigid").to_dict()
    assert traj["feasible"], traj.get("infeasible")
    assert traj["metrics"]["placement"]["strategies_ok"] == 1
    R = check_planned(traj, result)   # the hand turns with the handle at every 7th sample
    axis = np.asarray(result["parameters"]["axis"])
    turned = np.unwrap([math.atan2(*(np.cross(R[0][:, 1], Rk[:, 1]) @ axis, R[0][:, 1] @ Rk[:, 1]))
                        for Rk in R])
    assert abs(turned[-1]) == pytest.approx(2 * math.pi, abs=math.radians(1))
    clear_of_the_environment(traj, result)


def test_door_plans_keep_clear_of_the_leaf_and_frame(door_plans, clear_of_the_environment):
    result, plans = door_plans
    for traj in plans.values():
        names = [o["name"] for o in traj["metrics"]["environment"]["obstacles"]]
        assert names == ["door leaf", "door frame"]
        clear_of_the_environment(traj, result, settings=PULL_BAR)


def test_an_arm_placed_behind_the_door_is_infeasible_saying_what_it_touches(door_result, panda):
    # The door swings towards -x (the person's side); a base at +x must reach
    # through the leaf or its frame.
    plan_settings = PlanSettings(world_T_base=pin.SE3(pin.utils.rotate("z", math.pi),
                                               np.array([1.1, 0.3, 0.2])))
    traj = plan(door_result(), panda, "slip", plan_settings).to_dict()
    assert not traj["feasible"]
    assert any("door" in failure["why"] for failure in traj["infeasible"]), traj["infeasible"]


def test_drawer_rigid_keeps_orientation(drawer_result, check_planned, panda):
    result = drawer_result()
    traj = plan(result, panda, "rigid").to_dict()
    assert traj["feasible"], traj.get("infeasible")
    check_planned(traj, result)


def test_unreachable_task_is_infeasible(door_result, panda):
    result = door_result(center=(0.0, 0.0, 0.5))
    plan_settings = PlanSettings(world_T_base=pin.SE3(np.eye(3), np.array([3.0, 0.0, 0.0])))
    traj = plan(result, panda, "slip", plan_settings)
    assert not traj.feasible
    assert "reach" in traj.infeasible_reason


@pytest.mark.parametrize("name", ["ur5", "xarm7"])
def test_other_arms_plan_a_door_with_slip(door_result, check_planned, name):
    result = door_result(**SLIP_DOOR)
    traj = plan(result, load_arm(name), "slip", PlanSettings(environment_settings=PULL_BAR)).to_dict()
    assert traj["feasible"], traj.get("infeasible")
    check_planned(traj, result)


def test_library_calls_with_the_wrong_kind_of_argument_raise_the_projects_error(door_result, panda):
    from execute.compare import compare
    from slipkit.core.errors import SlipkitError

    result = door_result(duration=1.0)
    with pytest.raises(SlipkitError, match="expected an arm from robots.arms.load_arm"):
        plan(result, "panda", "slip")
    with pytest.raises(SlipkitError, match="expected an arm from robots.arms.load_arm"):
        compare(result, "panda")
    with pytest.raises(SlipkitError, match="expected PlanSettings, got dict"):
        plan(result, panda, "slip", {"rate_hz": 50})
    with pytest.raises(SlipkitError, match="result: expected a JSON object"):
        plan("door.result.json", panda, "slip")


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(radius=st.floats(0.15, 0.45), degrees=st.floats(20.0, 90.0), tilt_deg=st.floats(0.0, 20.0),
       x=st.floats(0.45, 0.7), z=st.floats(0.3, 0.6), strategy=st.sampled_from(["rigid", "slip"]))
def test_random_plans_called_feasible_are_on_the_constraint_by_independent_fk(
        door_result, panda, check_planned, independent_tool_poses, radius, degrees, tilt_deg, x, z, strategy):
    """Random doors: a plan called feasible passes the forward-kinematics check on a
    model built afresh from the URDF (path, rule, limits, speeds), and its tool stays
    on the result's own circle; one called infeasible says why."""
    tilt = math.radians(tilt_deg)
    result = door_result(radius=radius, degrees=degrees, duration=2.0, axis=(math.sin(tilt), 0.0, math.cos(tilt)),
                         center=(x, 0.0, z), interaction=strategy)
    traj = plan(result, panda, strategy).to_dict()
    if not traj["feasible"]:
        assert traj["infeasible"] and traj["infeasible"][0]["why"]
        return
    check_planned(traj, result)
    P, _, _, _ = independent_tool_poses(traj)
    assert constraint_distance(result, P).max() < POSITION_TOL


def test_a_free_demonstrations_friction_ratio_is_only_a_lower_bound(drawer_result):
    """In a free demonstration the handle turns on its own bearing, not in the pads: the
    friction-to-grip ratio it reads (0.03-0.12 in the simulator, "consistently higher than
    zero" in the paper) is no kinetic coefficient. Taken as one, a 10 N load would ask
    1.5 * 10 / (2 * 0.09) = 83 N, beyond the Panda hand's 70 N; as a lower bound the
    default 0.58 holds, and the plan says which it used."""
    arm = load_arm("panda")
    drawer = drawer_result()
    free = {**drawer, "interaction": "free", "friction": {"mu_k_median": 0.09}}
    grip = plan(free, arm, "free").metrics["grip_force_N"]
    assert grip["mu"] == pytest.approx(0.58) and grip["mu_source"] == "default"
    assert grip["mu_lower_bound"] == pytest.approx(0.09)
    assert grip["min_N"] >= 1.5 * 10.0 / (2 * 0.58) - 1e-9 and grip["within_rating"]
    # A slip demonstration's ratio is the kinetic coefficient, read as it is.
    slipped = {**drawer, "interaction": "slip", "friction": {"mu_k_median": 0.4},
               "parameters": {**drawer["parameters"], "slip_axis": [0.0, 0.0, 1.0]}}
    grip = plan(slipped, arm, "free").metrics["grip_force_N"]
    assert grip["mu"] == pytest.approx(0.4) and grip["mu_source"] == "recognized"


def test_a_slip_plan_no_still_hand_can_hold_turns_the_hand_as_the_cone_asks(door_result, panda,
                                                                            independent_tool_poses):
    """A 90 deg door sweeps the pull 90 deg past a still hand, beyond 2 atan(mu): the slip plan's
    hand turns about the slip axis by the schedule (execute.slip_schedule), about 90 - 2 alpha deg,
    and the handle turns 2 alpha in the fingers; the hand's turn by FK of the written joints."""
    from execute.pull_cone import turn_about as twist
    from execute.slip_schedule import half_width

    result = door_result(radius=0.4, degrees=90.0, center=(0.55, 0.0, 0.45))
    trajectory = plan(result, panda, "slip", PlanSettings(environment_settings=PULL_BAR)).to_dict()
    assert trajectory["feasible"], trajectory["infeasible"]
    assert trajectory["strategy"] == "slip"
    slip = trajectory["metrics"]["slip"]
    alpha = math.degrees(half_width(trajectory["metrics"]["grip_force_N"]["mu"]))
    assert slip["bounded_by_cone"] and slip["cone_half_width_deg"] == pytest.approx(alpha)
    _, R, _, _ = independent_tool_poses(trajectory)
    hand = np.degrees(np.ptp(twist(R, np.asarray(trajectory["world_slip_axis"]))))
    assert hand == pytest.approx(90.0 - 2 * alpha, abs=3.0)
    assert hand == pytest.approx(slip["hand_turn_deg"], abs=1.0)
    assert slip["slip_in_fingers_deg"] == pytest.approx(2 * alpha, abs=3.0)


def test_a_still_hand_slip_plan_no_still_hand_can_hold_is_planned_once_and_refused(door_result, panda):
    """``bounded_slip=False``: the hand kept still, as before the schedule; no start or placement
    can make it feasible, so one is planned, to be shown and tried, and refused by the cone's check."""
    result = door_result(radius=0.4, degrees=90.0, center=(0.55, 0.0, 0.45))
    settings = PlanSettings(environment_settings=PULL_BAR, bounded_slip=False)
    trajectory = plan(result, panda, "slip", settings).to_dict()
    assert not trajectory["feasible"]
    assert trajectory["infeasible"][0]["why"].startswith("the pull on the turning handle lies")
    assert "a still hand holds at most 2 atan(mu)" in trajectory["infeasible"][0]["why"]
    assert trajectory["metrics"]["placement"]["plans"] == 1 and trajectory["metrics"]["start_attempts"] == 1
    assert not trajectory["metrics"]["slip"]["bounded_by_cone"]
    assert len(trajectory["q"]) == len(trajectory["t"]) > 2  # a whole joint path, not the arm held still


def test_the_grip_keeps_the_far_pad_on_against_the_plans_own_departure_from_the_hinge(
        door_result, independent_tool_poses, panda):
    # execute.grip: the hinge presses back on the plan's error across the door's circle, K e;
    # a very stiff arm (2 MN/m) makes that the largest term. Computed here from FK of the JSON alone.
    from dataclasses import replace

    from execute.grip import GripSettings

    result = door_result(degrees=90, interaction="rigid")
    grip = GripSettings(arm_stiffness_N_m=2e6)
    traj = plan(result, panda, "rigid", replace(PlanSettings(), grip=grip)).to_dict()
    P, R, _, _ = independent_tool_poses(traj)
    axis, center = np.asarray(result["parameters"]["axis"]), np.asarray(result["parameters"]["center"])
    offset = P - center
    along = offset @ axis
    radial = offset - np.outer(along, axis)
    radius = np.linalg.norm(radial, axis=1)
    off_circle = radial / radius[:, None] * (radius - result["parameters"]["radius"])[:, None]
    off_circle += np.outer(along - along[0], axis)           # the handle's height is the start's
    departure = np.abs(np.einsum("ij,ij->i", off_circle, R[:, :, 1]))   # along the finger travel
    force = np.asarray(traj["grip_force_N"])
    assert departure.max() > 1e-4                              # the plan is off the circle somewhere ...
    required = grip.safety_factor * grip.arm_stiffness_N_m * departure / 2
    assert np.all(force >= 0.95 * required - 0.05)             # ... and the grip covers it (5 %: targets vs circle)
    assert force.max() > 1.05 * np.hypot(10.0, 20.0) * 1.5 / (2 * 0.58)   # above the plain rigid grip
    assert traj["metrics"]["grip_force_N"]["departure_max_mm"] == pytest.approx(1e3 * departure.max(), rel=0.1)


def _wall_wipe(n=501, duration=5.0):
    """The planning benchmark's 'wipe wall side': a 0.3 m stroke three times over on the wall
    whose normal is y, creeping 6 cm across (contract §3 planar)."""
    from slipkit.core.profiles import minimum_jerk

    s = np.linspace(0.0, 1.0, n)
    coordinate = np.column_stack([0.3 * (0.5 - 0.5 * np.cos(6 * math.pi * s)), 0.06 * minimum_jerk(s)])
    return {"base": "planar", "interaction": "free",
            "parameters": {"normal": [0.0, 1.0, 0.0], "origin": [0.0, 0.0, 0.5],
                           "plane_axes": [[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]]},
            "demonstration": {"t": np.linspace(0.0, duration, n).tolist(), "coordinate": coordinate.tolist()}}


def test_a_slip_wipe_holds_its_hand_still_about_the_slip_axis(panda):
    """Nothing turns a wipe's handle, so the slip plan holds the hand still in full (HeldSlip): by
    forward kinematics of the written joints its turn about the slip axis stays within a quarter
    degree (the tracking target), where SLIP's light cost let the Panda's wall-side wipe drift 11 deg
    and the plan was refused; and it is feasible."""
    from execute.pull_cone import turn_about

    trajectory = plan(_wall_wipe(), panda, "slip", PlanSettings())
    assert trajectory.feasible, trajectory.infeasible_reason
    data = panda.model.createData()
    R = []
    for q in trajectory.q:
        pin.framesForwardKinematics(panda.model, data, q)
        R.append(data.oMf[panda.tool_frame_id].rotation.copy())
    R = np.array(R)
    axis = R[0] @ np.asarray(trajectory.tool_slip_axis, float)
    assert np.degrees(np.abs(turn_about(R, axis / np.linalg.norm(axis)))).max() < 0.25


def test_a_slip_plan_whose_turning_hand_meets_the_leaf_from_every_grasp_is_planned_from_one_placement(
        door_result, panda):
    """A 90 deg door at the default 5 cm standoff: the bounded slip hand meets the leaf from every
    grasp the cone allows, placed by the tool pose alone (execute.start_search.hand_blocked, the
    rule by which the placement search already declines to search for it): one placement is
    planned, refused saying so; rigid, and slip on a pull bar, keep every placement attempt."""
    from execute.environment import environment_for
    from execute.planner import placement_attempts
    from execute.task import task_from_result

    result = door_result(radius=0.4, degrees=90.0, center=(0.55, 0.0, 0.45))
    settings = PlanSettings()
    task = task_from_result(result, settings.rate_hz)
    environment = environment_for(task, result, settings.environment_settings)
    assert placement_attempts(task, "slip", settings, panda, environment) == 1
    assert placement_attempts(task, "slip", settings) == settings.placement_attempts > 1  # no environment given
    assert placement_attempts(task, "rigid", settings, panda, environment) == settings.placement_attempts
    bar = environment_for(task, result, PULL_BAR)
    bar_settings = PlanSettings(environment_settings=PULL_BAR)
    assert placement_attempts(task, "slip", bar_settings, panda, bar) == settings.placement_attempts
    trajectory = plan(result, panda, "slip", settings).to_dict()
    assert not trajectory["feasible"]
    assert "against the door leaf" in trajectory["infeasible"][0]["why"]
    assert trajectory["metrics"]["placement"]["plans"] == 1
