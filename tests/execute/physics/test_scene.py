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
