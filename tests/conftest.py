"""Shared test helpers, as fixtures: recognition results to plan, and an
independent forward-kinematics check of trajectories (it reads only a
trajectory's JSON form and the URDF, and shares nothing with the planner)."""

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import settings
from scipy.spatial.transform import Rotation

from robots.arms import load_arm

# Property tests draw the same examples on every run and every machine (derandomize: each
# test's examples follow from the test itself), so CI cannot turn red on a lucky draw and a
# failure is one anyone reproduces; no example database is read or written (database=None),
# so no run replays what another run once found on that machine alone. A case that a random
# search finds goes into its test as @example. `pytest --hypothesis-profile=random` searches
# afresh (its failures are saved in .hypothesis/, which git ignores).
settings.register_profile("reproducible", derandomize=True, database=None)
settings.register_profile("random", derandomize=False)
settings.load_profile("reproducible")

POSITION_TOL = 2e-3
ORIENTATION_TOL = math.radians(1.0)


def make_door_result(radius=0.3, degrees=90.0, duration=5.0, axis=(0, 0, 1), center=(0.6, 0.0, 0.5),
                interaction="slip", rate=100.0):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    zero = np.cross(axis, [1.0, 0, 0]) if abs(axis[0]) < 0.9 else np.cross(axis, [0, 1.0, 0])
    zero /= np.linalg.norm(zero)
    n = int(duration * rate) + 1
    params = {"axis": axis.tolist(), "center": list(center), "radius": radius,
              "zero_direction": zero.tolist()}
    if interaction == "slip":
        params["slip_axis"] = axis.tolist()
    return {"base": "axial", "interaction": interaction, "parameters": params,
            "probabilities": {"rigid": 0.2, "slip": 0.6, "free": 0.2},
            "demonstration": {"t": np.linspace(0, duration, n).tolist(),
                              "coordinate": np.linspace(0, math.radians(degrees), n).tolist()}}


#: A door that slip between flat pads can open (for tests of slip as such): it opens 45 deg,
#: within 2 alpha = 2 x 0.8 atan(mu) = 48.2 deg at the default mu, so a still hand keeps the
#: pull within alpha of the finger travel (execute.pull_cone) ...
SLIP_DOOR = dict(radius=0.4, degrees=45.0, center=(0.55, 0.0, 0.45))
#: ... and its handle stands on a bar 15 cm off the leaf: the finger travel along the pull
#: puts the 20 cm wide hand across the door's motion, for which 5 cm leaves no room
#: (`slipkit plan --handle-standoff 0.15`; tests/execute/physics/test_pull_cone.py).
PULL_BAR_STANDOFF_M = 0.15


def make_drawer_result(travel=0.3, duration=4.0, direction=(-1, 0, 0), origin=(0.65, 0.1, 0.4)):
    n = int(duration * 100) + 1
    s = travel * (1 - np.cos(np.linspace(0, math.pi, n))) / 2
    return {"base": "prismatic", "interaction": "rigid",
            "parameters": {"direction": list(direction), "origin": list(origin)},
            "demonstration": {"t": np.linspace(0, duration, n).tolist(), "coordinate": s.tolist()}}


def compute_independent_tool_poses(traj: dict):
    """World tool positions (N, 3) and rotations (N, 3, 3) from the JSON alone."""
    arm = load_arm(traj["robot"])
    model = pin.buildModelFromUrdf(arm.urdf_path)  # the full URDF model, not the planner's
    data = model.createData()
    assert arm.urdf_path.endswith(traj["urdf"])
    frame = model.getFrameId(traj["tool"]["frame"])
    frame_T_tool = pin.SE3(Rotation.from_quat(traj["tool"]["quaternion"]).as_matrix(),
                           np.array(traj["tool"]["position"]))
    base = traj["base_placement"]
    world_T_base = pin.SE3(Rotation.from_quat(base["quaternion"]).as_matrix(),
                           np.array(base["position"]))
    index = [model.joints[model.getJointId(name)].idx_q for name in traj["joint_names"]]
    q_full = pin.neutral(model)
    P, R = [], []
    for q in np.asarray(traj["q"]):
        q_full[index] = q
        pin.framesForwardKinematics(model, data, q_full)
        world_T_tool = world_T_base * data.oMf[frame] * frame_T_tool
        P.append(world_T_tool.translation.copy())
        R.append(world_T_tool.rotation.copy())
    return np.array(P), np.array(R), model, index


def check_planned_trajectory(traj: dict, result: dict):
    """Path, orientation rule, limits and speeds, from FK; returns the tool rotations."""
    P, R, model, index = compute_independent_tool_poses(traj)
    target = np.asarray(traj["task"]["tool_position_world"])
    assert np.linalg.norm(P - target, axis=1).max() < POSITION_TOL
    strategy = traj["strategy"]
    if strategy == "slip":
        slip_world = np.asarray(result["parameters"].get("slip_axis", traj["world_slip_axis"]))
        a = R @ np.asarray(traj["tool_slip_axis"])
        misalignment = np.arccos(np.clip(np.abs(a @ slip_world), 0, 1))
        assert misalignment.max() < ORIENTATION_TOL
    if strategy == "rigid" and result["base"] == "axial":
        axis = np.asarray(result["parameters"]["axis"])
        # The handle turns with the door: the hand's rotation since the start is
        # a rotation about the hinge by the door's angle, measured from the path.
        center = np.asarray(result["parameters"]["center"])
        radial = target - center
        radial -= np.outer(radial @ axis, axis)
        angle = np.unwrap(np.arctan2(np.cross(radial[0], radial) @ axis, radial @ radial[0]))
        for k in range(0, len(R), 7):
            expected = Rotation.from_rotvec(axis * angle[k]).as_matrix() @ R[0]
            error = Rotation.from_matrix(expected.T @ R[k]).magnitude()
            assert error < ORIENTATION_TOL
    if strategy == "rigid" and result["base"] != "axial":
        for k in range(0, len(R), 7):
            assert Rotation.from_matrix(R[0].T @ R[k]).magnitude() < ORIENTATION_TOL
    q = np.asarray(traj["q"])
    t = np.asarray(traj["t"])
    assert np.all(q >= model.lowerPositionLimit[index] - 1e-9)
    assert np.all(q <= model.upperPositionLimit[index] + 1e-9)
    speed = np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None]
    assert np.all(speed <= model.velocityLimit[index] * (1 + 1e-6))
    # Accelerations, by finite differences, within the maker's limits (robots.limits).
    from robots.limits import limits_for

    h = np.diff(t)
    acceleration = 2 * np.diff(np.diff(q, axis=0) / h[:, None], axis=0) / (h[1:] + h[:-1])[:, None]
    documented = limits_for(traj["robot"]).acceleration_array(q.shape[1])
    assert np.allclose(traj["limits"]["acceleration"], documented)
    assert np.all(np.abs(acceleration) <= documented * (1 + 1e-6))
    return R


def assert_clear_of_the_environment(traj: dict, result: dict, every: int = 5, settings=None):
    """coal distances from every arm geometry to every obstacle, on a freshly built model
    (``settings``: the plan's EnvironmentSettings, the defaults when None)."""
    import coal

    from execute.environment import EnvironmentSettings, environment_for
    from execute.task import task_from_result

    arm = load_arm(traj["robot"])
    environment = environment_for(task_from_result(result, 100.0), result, settings or EnvironmentSettings())
    placement = traj["base_placement"]
    world_T_base = pin.SE3(Rotation.from_quat(placement["quaternion"]).as_matrix(),
                           np.asarray(placement["position"]))
    model, data = arm.model, arm.model.createData()
    geometry_data = arm.collision_model.createData()
    q = np.asarray(traj["q"])
    for k in range(0, len(q), every):
        pin.updateGeometryPlacements(model, data, arm.collision_model, geometry_data, q[k])
        for i, geometry in enumerate(arm.collision_model.geometryObjects):
            world_T_geometry = world_T_base * geometry_data.oMg[i]
            for obstacle in environment.obstacles:
                box_T = obstacle.at(k)
                distance = coal.distance(
                    geometry.geometry, coal.Transform3s(world_T_geometry.rotation,
                                                        world_T_geometry.translation),
                    obstacle.shape(), coal.Transform3s(box_T[:3, :3], box_T[:3, 3]),
                    coal.DistanceRequest(), coal.DistanceResult())
                assert distance > 0, (k, geometry.name, obstacle.name)


@pytest.fixture(scope="session")
def door_result():
    """``door_result(radius=0.3, degrees=90, ...)``: an axial result with a demonstration."""
    return make_door_result


@pytest.fixture(scope="session")
def drawer_result():
    """``drawer_result(travel=0.3, ...)``: a prismatic rigid result with a demonstration."""
    return make_drawer_result


@pytest.fixture(scope="session")
def independent_tool_poses():
    """``independent_tool_poses(traj) -> (P, R, model, index)`` from the JSON and URDF alone."""
    return compute_independent_tool_poses


@pytest.fixture(scope="session")
def clear_of_the_environment():
    """``clear_of_the_environment(traj, result)``: no arm geometry touches the environment."""
    return assert_clear_of_the_environment


@pytest.fixture(scope="session")
def check_planned():
    """``check_planned(traj, result)``: path, rule, limits and speeds by independent FK."""
    return check_planned_trajectory


@pytest.fixture(scope="session")
def panda():
    return load_arm("panda")


def blank_rows(columns: dict, names, every: int, offset: int = 0, value: float = np.nan) -> dict:
    """A copy of recording ``columns`` with ``names`` set to ``value`` (NaN:
    blank, 0: a zero quaternion) on every ``every``-th row from ``offset``: the
    regular dropouts of real tracking."""
    mangled = {name: np.array(values, dtype=float) for name, values in columns.items()}
    for name in names:
        mangled[name][offset::every] = value
    return mangled


@pytest.fixture(scope="session")
def with_gaps():
    """``with_gaps(columns, names, every, offset=0, value=nan)``: see :func:`blank_rows`."""
    return blank_rows


def _defines(module: str, name: str) -> bool:
    """Whether ``module`` exists and has ``name`` (an import error inside it still raises)."""
    import importlib

    try:
        return hasattr(importlib.import_module(module), name)
    except ModuleNotFoundError as error:
        if error.name is not None and module.startswith(error.name):
            return False
        raise


@pytest.fixture(scope="session")
def defines():
    """``defines(module, name)``: whether ``module`` exists and has ``name``. The front
    door is written against the module paths decided for issue 14, which its other parts
    create; tests of a name skip, saying so, while its module is not there yet."""
    return _defines


@pytest.fixture(scope="session")
def skip_while_front_door_pending():
    """Skip, saying which, while a name of ``slipkit``'s front door is not on this
    branch (the other parts of issue 14 add them); a no-op once all are there."""
    import slipkit

    pending = [f"{module}.{name}" for name, module in slipkit._EXPORTS.items() if not _defines(module, name)]
    if pending:
        pytest.skip(f"front door names not on this branch yet (issue 14): {', '.join(pending)}")


@pytest.fixture(scope="session")
def toaster():
    """``{"result": dict, "rigid": dict, "slip": dict}``: the toaster demo's result and its rigid
    and still-hand slip plans on the Panda (simulated, recognized and compared as ``slipkit demo``
    does, the slip hand kept still: ``PlanSettings(bounded_slip=False)``)."""
    import slipkit
    from execute.settings import PlanSettings
    from recognize.readers.recording import recording_from_columns
    from recognize.simulation.scenario import toaster_door_slip

    demonstration = slipkit.simulate(toaster_door_slip(), 0)
    recording = recording_from_columns(demonstration.columns, demonstration.geometry, path="<simulated>")
    result = slipkit.recognize(recording).result
    comparison = slipkit.compare(result, slipkit.load_arm("panda"), PlanSettings(bounded_slip=False),
                                 strategies=("rigid", "slip"))
    plans = {s: tr.to_dict() for s, tr in comparison.trajectories.items()}
    # The door opens 80 deg, more than 2 atan(mu) = 64 deg: no still hand keeps the pull within
    # atan(mu) of the finger travel while the handle turns, so the cone refuses the still hand's
    # plan (execute.pull_cone); physics agrees (tests/execute/physics/test_trial.py). It is still
    # written whole, to be tried and shown. (The planner's own slip plan turns the hand by the
    # cone's schedule, which puts the Panda's hand against the door leaf 5 cm behind the handle:
    # no grasp starts it, tests/execute/test_end_to_end.py.)
    assert plans["rigid"]["feasible"] and not plans["slip"]["feasible"]
    assert plans["slip"]["infeasible"][0]["why"].startswith("the pull on the turning handle lies")
    return {"result": result.to_dict(), **plans}
