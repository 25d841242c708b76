"""The residual creep of the contact settings, measured with every rollout.

MuJoCo's friction is soft: a contact that should stick creeps a little. Before
the plan is tried, the same scene holds still: the hand at the first planned
pose, the grip at twice the planner's turning limit (:mod:`execute.physics.formulas`),
the mechanism's own resistance switched off and the planned load force pulling
the handle in the direction of the planned motion for ``creep_hold_s``. The
handle's motion relative to the hand over the second half of the hold is the
creep: a speed (mm/s) and a turn rate (deg/s). A rollout's figures are good
to about creep x duration.
"""

from __future__ import annotations

import math

import numpy as np

from execute.physics.formulas import window
from execute.physics.simulate import settle
from execute.pull_cone import turn_about


def _relative(data, ids) -> tuple[np.ndarray, np.ndarray]:
    """The handle's centre in the grasp frame (3,), and the handle's rotation in the world (3, 3)."""
    grasp_R = data.site_xmat[ids.grasp_site].reshape(3, 3)
    offset = grasp_R.T @ (data.site_xpos[ids.handle_site] - data.site_xpos[ids.grasp_site])
    return offset, grasp_R.T @ data.site_xmat[ids.handle_site].reshape(3, 3)


def apply_load(model, data, ids, mechanism, magnitude: float, direction: float) -> None:
    """The planned load (N at the handle) on the mechanism, along ``direction`` (+-1 or a (3,) vector)."""
    if mechanism.kind == "hinge":
        data.qfrc_applied[ids.mechanism_dof] = direction * magnitude * mechanism.lever_m
    elif mechanism.kind == "slide":
        data.qfrc_applied[ids.mechanism_dof] = direction * magnitude
    else:
        data.xfrc_applied[model.body("mechanism").id, :3] += magnitude * np.asarray(direction, float)


def press_block(model, data, mechanism) -> None:
    """A block is pressed onto its surface (gravity is off)."""
    if mechanism.kind == "block":
        data.xfrc_applied[model.body("mechanism").id, :3] = mechanism.press_force_N * mechanism.axis


def measure_creep(model, ids, driver, motion, mechanism, settings) -> dict:
    """``{"grip_N", "load_N", "hold_s", "speed_mm_s", "turn_deg_s"}`` of a static hold."""
    import mujoco

    data = mujoco.MjData(model)
    grip = 2.0 * window(settings)["turning_N"]
    settle(model, data, driver, grip, settings.settle_s)
    saved_loss, saved_friction = model.dof_frictionloss.copy(), model.geom_friction.copy()
    model.dof_frictionloss[ids.mechanism_dof] = 0.0
    planned = mechanism.coordinate(motion.world_T_tool[:, :3, 3])[-1]
    if mechanism.kind == "block":
        model.geom_friction[model.geom("block").id] = 0.0
        press_block(model, data, mechanism)
        along = planned @ mechanism.plane_axes()
        direction = along / max(np.linalg.norm(along), 1e-9)
    else:
        direction = 1.0 if planned[0] >= 0 else -1.0
    try:
        apply_load(model, data, ids, mechanism, settings.load_force_N, direction)
        steps = int(round(settings.creep_hold_s / model.opt.timestep))
        samples = []
        for k in range(steps):
            driver.apply(model, data, 0)
            mujoco.mj_step(model, data)
            if k in (steps // 2, steps - 1):
                samples.append(_relative(data, ids))
    finally:
        model.dof_frictionloss[:], model.geom_friction[:] = saved_loss, saved_friction
    span = (steps - 1 - steps // 2) * model.opt.timestep
    (p0, R0), (p1, R1) = samples
    turn = turn_about(np.array([R0, R1]), motion.tool_slip_axis)[-1]
    return {"grip_N": grip, "load_N": settings.load_force_N, "hold_s": settings.creep_hold_s,
            "speed_mm_s": float(np.linalg.norm(p1 - p0) / span * 1e3),
            "turn_deg_s": float(abs(math.degrees(turn)) / span)}
