"""A hand sent off a held handle's path along the finger travel squeezes it between the pads.

The finding behind a rigid door plan that lost its grasp (the Panda, the 110 deg vertical
door, docs/physics.md): a hinge holds its handle on a circle; a plan 1.46 mm off that circle
along a radial finger travel (within the 2 mm position tolerance) has the arm press the
handle against the hinge, which presses back through the pads' normal forces: one pad
gains what the other loses, and past ``2 N`` the far pad comes off. Here the handle is
held still (a joint holding it across its path) and the hand's target moved ``d`` along
the finger travel: the pads' difference stays within the planner's ``K d``
(``execute.grip.GripSettings.arm_stiffness_N_m``), the far pad lifts off a grip below
``K d / 2``, and the grip the planner asks (``s K d / 2``) keeps both pads on."""

from __future__ import annotations

import numpy as np
import pytest

from execute.grip import GripSettings, grip_profile
from execute.physics.scene import Handle, gripper_body, gripper_extras
from execute.physics.settings import RolloutSettings

MU, RADIUS = 0.58, 0.015
SETTINGS = RolloutSettings(mu=MU, handle_radius_m=RADIUS)
STIFFNESS = GripSettings().arm_stiffness_N_m


def _scene() -> str:
    handle = Handle(RADIUS, MU)
    return (
        '<mujoco><compiler angle="radian"/>'
        f'<option timestep="0.001" cone="elliptic" impratio="10" noslip_iterations="3" gravity="0 0 0" '
        f'integrator="implicitfast"/><worldbody>'
        f'<body name="mechanism"><geom name="handle" type="capsule" fromto="-0.06 0 0 0.06 0 0" '
        f'size="{RADIUS}" friction="{MU} 0 0" contype="2" conaffinity="0"/></body>'
        '<body name="target" mocap="true"/>'
        f'{gripper_body(np.eye(4), handle, SETTINGS)}</worldbody>'
        f'<equality><weld body1="target" body2="hand" solref="{SETTINGS.hand_timeconst_s} 1"/>'
        f'{gripper_extras(SETTINGS)}</mujoco>')


def _pads(grip_N: float, offset_m: float) -> np.ndarray:
    """(2,) the pads' mean normal forces (N) with the hand's target ``offset_m`` along the travel."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(_scene())
    data = mujoco.MjData(model)
    pads = [model.geom(f"pad_{side}").id for side in ("left", "right")]
    data.ctrl[0] = grip_N
    for _ in range(200):
        mujoco.mj_step(model, data)
    data.mocap_pos[0] = [0.0, offset_m, 0.0]
    forces, wrench = [], np.zeros(6)
    for step in range(400):
        mujoco.mj_step(model, data)
        if step >= 200:
            normal = np.zeros(2)
            for i in range(data.ncon):
                contact = data.contact[i]
                for j, pad in enumerate(pads):
                    if pad in (contact.geom1, contact.geom2):
                        mujoco.mj_contactForce(model, data, i, wrench)
                        normal[j] += wrench[0]
            forces.append(normal)
    return np.mean(forces, axis=0)


@pytest.mark.parametrize("offset_mm", [0.5, 1.0, 1.5])
def test_the_pads_difference_stays_within_the_planners_stiffness(offset_mm):
    pads = _pads(29.0, offset_mm * 1e-3)
    squeeze = abs(pads[0] - pads[1])
    assert 0.3 * STIFFNESS * offset_mm * 1e-3 < squeeze <= STIFFNESS * offset_mm * 1e-3


def test_the_far_pad_lifts_off_below_half_the_squeeze_and_stays_on_at_the_planners_grip():
    offset = 1.5e-3
    assert _pads(0.7 * STIFFNESS * offset / 2, offset).min() < 0.5      # the pinch opens
    settings = GripSettings()
    t = np.linspace(0.0, 1.0, 11)
    planned = grip_profile("rigid", t, np.zeros((11, 3)), None, settings,
                           departure_m=np.full(11, offset)).force_N
    assert planned.min() == pytest.approx(settings.safety_factor * STIFFNESS * offset / 2)
    pads = _pads(float(planned.min()), offset)
    assert pads.min() > 0.2 * planned.min()                              # both pads stay on
