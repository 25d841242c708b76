"""execute.physics.scene: the gripper, the contact settings and the mechanism against closed forms.

No plan here: a mechanism placed by hand, the hand held still at its first pose,
forces applied directly, so that each figure has a textbook value."""

from __future__ import annotations

import math

import numpy as np
import pytest

from execute.physics.mechanism import Mechanism
from execute.physics.probes import Ids
from execute.physics.scene import Handle, scene_xml
from execute.physics.settings import RolloutSettings

MU, RADIUS = 0.6, 0.015
SETTINGS = RolloutSettings(load_force_N=10.0, handle_torque_Nm=0.3, handle_radius_m=RADIUS, handle_mass_kg=0.5,
                           mu=MU)
#: The hand's first pose: tool x (the handle) along world x, fingers along world y, approach along z.
WORLD_T_TOOL = np.eye(4)
WORLD_T_TOOL[:3, 3] = (0.5, 0.0, 0.8)


def _model(mechanism: Mechanism):
    import mujoco

    model = mujoco.MjModel.from_xml_string(scene_xml(mechanism, Handle(RADIUS, MU), WORLD_T_TOOL, SETTINGS))
    return model, mujoco.MjData(model), Ids.of(model)


def _slide(direction) -> Mechanism:
    point = WORLD_T_TOOL[:3, 3]
    return Mechanism("slide", "drawer", np.asarray(direction, float), point, point, np.array([1.0, 0, 0]),
                     (-0.5, 0.5), friction_loss=0.0, press_force_N=0.0, mass_kg=0.5, boxes=())


def _pull(mechanism: Mechanism, grip_N: float, pull_N: float, seconds: float = 0.3) -> dict:
    """Squeeze the handle at ``grip_N`` per pad, then pull its slide with ``pull_N`` for
    ``seconds``. Returns ``creep`` (m): the handle's motion relative to the hand over the
    second half (the first lets the hand's weld take the load); ``acceleration`` (m/s^2),
    the mean from 5 to 30 ms (a sliding soft contact chatters from step to step: its
    mean is what a closed form predicts); ``friction`` (N), the pads' force along the
    slide at 10 ms."""
    import mujoco

    from execute.physics.probes import read_contacts

    model, data, ids = _model(mechanism)
    data.ctrl[0] = grip_N
    for _ in range(200):
        mujoco.mj_step(model, data)
    data.qfrc_applied[ids.mechanism_dof] = pull_N
    steps, dt = int(seconds / model.opt.timestep), model.opt.timestep
    out = {}
    for k in range(1, steps + 1):
        mujoco.mj_step(model, data)
        if k in (5, 30):
            out[k] = float(data.qvel[ids.mechanism_dof])
        if k == 10:
            out["friction"] = float(read_contacts(model, data, ids, mechanism.handle_axis).handle_force
                                    @ mechanism.axis)
        if k == steps // 2:
            halfway = data.site_xpos[ids.handle_site] - data.site_xpos[ids.grasp_site]
    relative = data.site_xpos[ids.handle_site] - data.site_xpos[ids.grasp_site] - halfway
    return {"creep": float(np.linalg.norm(relative)), "acceleration": (out[30] - out[5]) / (25 * dt),
            "friction": out["friction"]}


@pytest.mark.parametrize("direction, across", [((0, 0, 1), "along the approach"), ((1, 0, 0), "along the handle")])
def test_a_handle_held_by_two_pads_slides_above_two_mu_n_and_not_below(direction, across):
    grip = 10.0
    limit = 2 * MU * grip
    held = _pull(_slide(direction), grip, 0.9 * limit)
    assert held["creep"] < 0.15 * 0.1e-3, across              # within the measured creep (< 0.1 mm/s)
    assert held["friction"] == pytest.approx(-0.9 * limit, rel=0.05), across   # static: all of the pull
    sliding = _pull(_slide(direction), grip, 1.3 * limit, seconds=0.04)
    # sliding: the kinetic friction is 2 mu N on average; the rest accelerates the 0.5 kg handle
    friction = 1.3 * limit - 0.5 * sliding["acceleration"]
    assert friction == pytest.approx(limit, rel=0.03), across


def test_a_hinge_with_known_damping_follows_its_analytic_response():
    """A door whose handle (0.5 kg at 0.25 m) is not held, under a constant torque
    tau against damping c: omega(t) = tau / c (1 - exp(-c t / I)), I = m R^2 (+ the
    handle's own 1e-4 kg m^2)."""
    from dataclasses import replace

    import mujoco

    damping, torque, lever = 0.2, 0.05, 0.25
    point = WORLD_T_TOOL[:3, 3]
    hinge = Mechanism("hinge", "door", np.array([1.0, 0, 0]), point - np.array([0, 0, lever]), point,
                      np.array([1.0, 0, 0]), (-3.0, 3.0), friction_loss=0.0, press_force_N=0.0, mass_kg=0.5,
                      boxes=())
    global SETTINGS
    saved, SETTINGS = SETTINGS, replace(SETTINGS, joint_damping=damping)
    try:
        model, data, ids = _model(hinge)
    finally:
        SETTINGS = saved
    for side in ("finger_left", "finger_right"):       # fingers open: nothing touches the handle
        data.qpos[model.joint(side).qposadr[0]] = -0.02
    inertia = 0.5 * lever ** 2 + 1e-4
    data.qfrc_applied[ids.mechanism_dof] = torque
    times, speeds = [], []
    for k in range(1, 351):            # 0.35 s, 2.2 time constants: before the handle reaches a pad
        mujoco.mj_step(model, data)
        if k % 25 == 0:
            times.append(k * model.opt.timestep)
            speeds.append(data.qvel[ids.mechanism_dof])
    expected = torque / damping * (1 - np.exp(-damping * np.array(times) / inertia))
    assert np.max(np.abs(np.array(speeds) - expected)) < 0.01 * torque / damping
    assert math.isclose(hinge.lever_m, lever)


def _gripper_contacts(gripper, probe_half: float, probe_at) -> list[bool]:
    """For each probe position (tool frame), whether MuJoCo finds the rollout's hand, fingers
    or pads inside a probe cube of half-size ``probe_half`` there (a penetrating contact)."""
    import mujoco

    from execute.physics.scene import ENVIRONMENT, gripper_body

    out = []
    for point in probe_at:
        xml = (f'<mujoco><worldbody>{gripper_body(np.eye(4), Handle(RADIUS, MU), SETTINGS, gripper=gripper)}'
               f'<geom name="probe" type="box" size="{probe_half} {probe_half} {probe_half}" '
               f'pos="{" ".join(map(str, point))}" contype="{ENVIRONMENT}" conaffinity="0"/></worldbody></mujoco>')
        model = mujoco.MjModel.from_xml_string(xml)
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        probe = model.geom("probe").id
        out.append(any(probe in (c.geom1, c.geom2) and c.dist < 0 for c in data.contact[:data.ncon]))
    return out


def test_the_rollouts_stand_in_gripper_is_the_one_the_planner_checks():
    """A UR5 plan is checked against a stand-in gripper (no gripper in its URDF): the rollout must
    build that gripper, not another. A probe cube swept around the tool: MuJoCo's contact with the
    rollout's hand and fingers against coal's signed distance to the planner's stand-in geometries
    (robots.grippers, as execute.environment_check places them), at every probe further than 1 mm from touching."""
    import coal
    import pinocchio as pin

    from execute.environment_check import GRIPPER_GEOMETRY
    from robots.grippers import StandInGripper, stand_in_geometry_objects

    gripper = StandInGripper(length_m=0.15)
    planned = stand_in_geometry_objects(gripper.to_dict(), 0, pin.SE3.Identity(), GRIPPER_GEOMETRY)
    half = 0.005
    grid = [(x, y, z) for x in (0.0, 0.03) for y in np.arange(-0.1, 0.101, 0.01) for z in np.arange(-0.17, 0.03, 0.01)]

    def distance(point):
        probe = coal.Transform3s(np.eye(3), np.asarray(point, float))
        return min(coal.distance(g.geometry, coal.Transform3s(g.placement.rotation, g.placement.translation),
                                 coal.Box(2 * half, 2 * half, 2 * half), probe, coal.DistanceRequest(),
                                 coal.DistanceResult()) for g in planned)

    distances = [distance(p) for p in grid]
    touching = _gripper_contacts(gripper, half, grid)
    clear_of_boundary = [abs(d) > 1e-3 for d in distances]
    assert sum(clear_of_boundary) > 0.9 * len(grid)
    assert {d < 0 for d in distances} == {True, False}                # both sides of the gripper's surface probed
    disagree = [p for p, d, hit, c in zip(grid, distances, touching, clear_of_boundary) if c and (d < 0) != hit]
    assert not disagree, f"the rollout's gripper and the planner's differ at {disagree[:5]} (tool frame, m)"


def test_the_rollouts_franka_hand_lies_within_the_urdfs_hand_mesh():
    """Where the URDF has the gripper (the Panda), the planner checks its collision mesh; the rollout's
    hand box must lie inside that mesh's bounds in the tool frame (panda_hand_tcp), so that a plan
    the mesh keeps clear is clear in the rollout too."""
    import itertools

    from robots.arms import load_arm
    from robots.grippers import FRANKA_HAND_BOX

    arm = load_arm("panda")
    hand = next(g for g in arm.collision_model.geometryObjects if g.name.startswith("panda_hand"))
    hand.geometry.computeLocalAABB()
    box = hand.geometry.aabb_local
    tool_T_mesh = arm.model.frames[arm.tool_frame_id].placement.inverse() * hand.placement
    corners = np.array([tool_T_mesh.act(np.array(c)) for c in itertools.product(*zip(box.min_, box.max_))])
    centre, half = np.asarray(FRANKA_HAND_BOX.centre), np.asarray(FRANKA_HAND_BOX.half_size)
    assert np.all(centre - half >= corners.min(axis=0) - 1e-9), corners.min(axis=0)
    assert np.all(centre + half <= corners.max(axis=0) + 1e-9), corners.max(axis=0)


@pytest.mark.parametrize("press, pointing", [((1.0, 0, 0), "the handle along the normal"),
                                             ((0, 0, 1.0), "the handle along the surface")])
def test_a_wiped_block_keeps_to_where_the_planner_keeps_the_robot_away_from(press, pointing):
    """The block a wipe's handle stands on is the rollout's own: it must lie within the planner's
    clearance of the surface (1 cm, execute.environment), where no part of a plan's robot may be,
    whichever way the handle points. With the handle along the normal, a block starting 2 cm
    behind the handle reached 3.5 cm along the handle into the UR5's 4 cm stand-in gripper."""
    import mujoco

    from execute.environment import EnvironmentSettings
    from execute.physics.mechanism import Box
    from robots.grippers import StandInGripper

    press = np.asarray(press)
    point = WORLD_T_TOOL[:3, 3]
    standoff, thickness = 0.05, 0.05
    world_T_surface = np.eye(4)
    world_T_surface[:3, 3] = point + (standoff + thickness / 2) * press
    size = np.where(press != 0, thickness, 1.0)
    block = Mechanism("block", "block", press, point, point, np.array([1.0, 0, 0]), None, friction_loss=0.5,
                      press_force_N=20.0, mass_kg=0.5, boxes=(Box("surface", size, world_T_surface, False),))
    clearance = EnvironmentSettings().clearance_m
    for gripper in (None, StandInGripper(length_m=0.15)):
        model = mujoco.MjModel.from_xml_string(scene_xml(block, Handle(RADIUS, MU), WORLD_T_TOOL, SETTINGS,
                                                         gripper=gripper))
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        ids = Ids.of(model)
        touching = [(c.geom1, c.geom2) for c in data.contact[:data.ncon]
                    if model.geom("block").id in (c.geom1, c.geom2) and ({c.geom1, c.geom2} & ids.gripper)]
        assert not touching, (pointing, gripper)
        # the block's face towards the hand lies within the clearance of the surface's face
        geom = model.geom("block").id
        near_face = (data.geom_xpos[geom] - point) @ press - model.geom_size[geom][2]
        assert standoff - clearance < near_face < standoff, pointing


@pytest.mark.parametrize("grip_share, holds", [(0.6, True), (0.4, False)])
def test_a_pull_along_the_finger_travel_is_held_by_the_pads_normal_forces_down_to_half_of_it(grip_share, holds):
    """Along the finger travel the pads' normal forces carry the pull, not their friction: the far pad
    keeps its contact while N >= f / 2 (statics of the coupled fingers), whatever mu. So a grasp whose
    pull lies along the finger travel holds at 0.6 f / N, below the friction bound f / (2 mu) = 0.83 f,
    and loses the far pad at 0.4 f (why a rigid crank plan with the finger travel along the crank's
    tangent holds at a fifth of its grip: docs/physics.md)."""
    import mujoco

    from execute.physics.probes import read_contacts

    pull = 10.0
    model, data, ids = _model(_slide((0, 1, 0)))
    data.ctrl[0] = grip_share * pull
    for _ in range(200):
        mujoco.mj_step(model, data)
    start = data.site_xpos[ids.handle_site] - data.site_xpos[ids.grasp_site]
    data.qfrc_applied[ids.mechanism_dof] = pull
    far_pad = []
    for _ in range(300):
        mujoco.mj_step(model, data)
        far_pad.append(read_contacts(model, data, ids, np.array([1.0, 0, 0])).pad_normal_N[1])
    moved = np.linalg.norm(data.site_xpos[ids.handle_site] - data.site_xpos[ids.grasp_site] - start)
    assert grip_share * pull < pull / (2 * MU)                        # below the friction-only bound
    if holds:
        assert moved < 0.2e-3
        assert np.mean(far_pad[150:]) == pytest.approx(grip_share * pull - pull / 2, abs=0.5)
    else:
        assert moved > 5e-3 and max(far_pad[150:]) == 0.0              # the far pad came off the handle
