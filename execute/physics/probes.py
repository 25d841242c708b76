"""What a rollout reads from MuJoCo at each recorded step: contact forces on the pads, the
handle and the environment (the contact rows of ``efc_force``), the poses of the hand and the handle."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Ids:
    """Geom, site, joint and body indices of a rollout scene."""
    pads: tuple                  # (left, right) geom ids
    handle: int
    gripper: frozenset           # the robot's geoms: pads, fingers, hand (arm mode: its links too)
    environment: frozenset       # the boxes (and a block)
    grasp_site: int
    handle_site: int
    mechanism_qpos: int          # first qpos of the mechanism's joint
    mechanism_dof: int

    @classmethod
    def of(cls, model) -> "Ids":
        import mujoco

        def geom(name):
            return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)

        # the robot's geoms (pads, fingers, hand; in arm mode its links) touch the environment
        # and are not part of it (contype 0)
        gripper = [i for i in range(model.ngeom) if model.geom_contype[i] == 0 and model.geom_conaffinity[i] & 4]
        pads = (geom("pad_left"), geom("pad_right"))
        skip = set(gripper) | {geom("handle")}
        environment = [i for i in range(model.ngeom) if i not in skip and model.geom_contype[i] & 4]
        joint = model.joint("mechanism")
        return cls(pads=pads, handle=geom("handle"), gripper=frozenset(gripper),
                   environment=frozenset(environment), grasp_site=model.site("grasp").id,
                   handle_site=model.site("handle").id, mechanism_qpos=int(joint.qposadr[0]),
                   mechanism_dof=int(joint.dofadr[0]))


@dataclass(frozen=True)
class Contacts:
    """One step's contact totals (world frame, N and N·m)."""
    pad_normal_N: np.ndarray     # (2,) left, right: normal force of each pad on the handle
    pad_contacts: np.ndarray     # (2,) number of contacts of each pad with the handle
    handle_force: np.ndarray     # (3,) net force of the pads on the handle
    handle_couple_Nm: float      # moment of the pads' forces about the handle's axis (its centre)
    environment_N: float         # total normal force between the gripper and the environment


def read_contacts(model, data, ids: Ids, handle_axis: np.ndarray) -> Contacts:
    """Sum the step's contacts: the pads on the handle, and the gripper on the environment.

    With elliptic cones a contact's first ``efc_force`` rows are its force in the
    contact frame (normal, then the two tangents). A plain loop: a step has a few
    contacts, fewer than numpy's overhead is worth."""
    normal, count = np.zeros(2), np.zeros(2)
    force, couple, environment = np.zeros(3), 0.0, 0.0
    centre = data.site_xpos[ids.handle_site]
    efc = data.efc_force
    for i in range(data.ncon):
        contact = data.contact[i]
        g1, g2 = int(contact.geom1), int(contact.geom2)
        address = int(contact.efc_address)
        if address < 0:       # within the margin, not touching: no force
            continue
        if g1 == ids.handle or g2 == ids.handle:
            pad = g2 if g1 == ids.handle else g1
            if pad not in ids.pads:
                continue
            side = 0 if pad == ids.pads[0] else 1
            world = contact.frame.reshape(3, 3).T @ efc[address:address + 3]   # on geom2 by geom1
            on_handle = world if g2 == ids.handle else -world
            normal[side] += efc[address]
            count[side] += 1
            force += on_handle
            couple += float(np.cross(contact.pos - centre, on_handle) @ handle_axis)
        elif (g1 in ids.gripper and g2 in ids.environment) or (g2 in ids.gripper and g1 in ids.environment):
            environment += efc[address]
    return Contacts(normal, count, force, couple, environment)
