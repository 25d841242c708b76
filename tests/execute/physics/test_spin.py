"""A handle that turns between two flat pads cannot also be pulled along their plane.

The finding behind the toaster slip plan's failure, on its own: two pads squeeze a
handle (per pad N, friction mu); the handle may slide along the pads' plane (the
approach axis) or along the finger travel, and turn about its own axis. Held
still, the pads pass a pull up to 2 mu N (test_scene.py). Turning, the two pads
slide in opposite directions and their friction makes the couple 2 mu N r, with
nothing left over for a pull along their plane: a pull of a quarter of 2 mu N
then slides the handle out. A pull along the finger travel is carried by the
pads' normal forces and holds while the handle turns."""

from __future__ import annotations

import numpy as np
import pytest

from execute.physics.scene import Handle, gripper_body, gripper_extras
from execute.physics.settings import RolloutSettings

MU, RADIUS, GRIP = 0.6, 0.015, 10.0
SETTINGS = RolloutSettings(mu=MU, handle_radius_m=RADIUS)


def _scene(pull_axis) -> str:
    handle = Handle(RADIUS, MU)
    return (
        '<mujoco><compiler angle="radian"/>'
        f'<option timestep="0.001" cone="elliptic" impratio="10" noslip_iterations="3" gravity="0 0 0" '
        f'integrator="implicitfast"/><worldbody>'
        f'<body name="mechanism"><joint name="mechanism" type="slide" axis="{pull_axis}"/>'
        '<inertial pos="0 0 0" mass="0.5" diaginertia="1e-4 1e-4 1e-4"/>'
        '<body name="spinner"><joint name="spin" type="hinge" axis="1 0 0"/>'
        '<inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>'
        f'<geom name="handle" type="capsule" fromto="-0.06 0 0 0.06 0 0" size="{RADIUS}" friction="{MU} 0 0" '
        'contype="2" conaffinity="0"/><site name="handle"/></body></body>'
        '<body name="target" mocap="true"/>'
        f'{gripper_body(np.eye(4), handle, SETTINGS)}</worldbody>'
        f'<equality><weld body1="target" body2="hand" solref="0.02 1"/>{gripper_extras(SETTINGS)}</mujoco>')


def _slid(pull_axis: str, pull_N: float, spin_torque_Nm: float, seconds: float = 0.3) -> tuple[float, float]:
    """How far the handle slid (m) and how far it turned (rad) in ``seconds``."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(_scene(pull_axis))
    data = mujoco.MjData(model)
    data.ctrl[0] = GRIP
    for _ in range(200):
        mujoco.mj_step(model, data)
    slide, spin = model.joint("mechanism"), model.joint("spin")
    data.qfrc_applied[slide.dofadr[0]] = pull_N
    data.qfrc_applied[spin.dofadr[0]] = spin_torque_Nm
    start = data.qpos[slide.qposadr[0]], data.qpos[spin.qposadr[0]]
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
    return float(data.qpos[slide.qposadr[0]] - start[0]), float(data.qpos[spin.qposadr[0]] - start[1])


def test_a_turning_handle_slides_out_along_the_pads_plane_under_a_quarter_of_its_holding_pull():
    couple = 2 * MU * GRIP * RADIUS                      # what turning takes
    pull = 0.25 * 2 * MU * GRIP
    held, turned = _slid("0 0 1", pull, 0.0)
    assert abs(held) < 1e-3 and abs(turned) < 1e-3        # still: a quarter of 2 mu N holds (the hand gives a little)
    slid, turned = _slid("0 0 1", pull, 1.5 * couple)
    assert abs(turned) > 0.5                              # it turns ...
    assert abs(slid) > 0.005                              # ... and slides out along the pads' plane


def test_a_pull_along_the_finger_travel_holds_while_the_handle_turns():
    couple = 2 * MU * GRIP * RADIUS
    slid, turned = _slid("0 1 0", 0.5 * GRIP, 1.5 * couple)
    assert abs(turned) > 0.5
    assert abs(slid) < 0.002                              # the pads' normal forces carry it


@pytest.mark.parametrize("torque_factor, turns", [(0.8, False), (1.3, True)])
def test_the_handle_turns_when_the_torque_exceeds_the_friction_couple_2_mu_n_r(torque_factor, turns):
    couple = 2 * MU * GRIP * RADIUS
    _, turned = _slid("0 1 0", 0.0, torque_factor * couple)
    assert (abs(turned) > 0.05) is turns
