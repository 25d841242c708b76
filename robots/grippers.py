"""The gripper's geometry, one source for the planner's collision check, the rollout and the view.

Tool frame (:mod:`robots.arms`): origin the held point (on the handle's axis between the
pads), x the slip axis, y the finger travel, z the approach (out of the hand). Metres.

- **The hand's body.** Where the URDF has the gripper (the Panda's Franka Hand) the planner
  checks the URDF's own collision meshes, and the rollout a box within their bounds
  (:data:`FRANKA_HAND_BOX`). Where it does not (the UR5, the xArm7, a ``--tool-offset``), a
  :class:`StandInGripper`: a cylinder along the approach from the flange to
  ``tip_clearance_m`` short of the held point, which the planner checks, the trajectory
  carries (key ``gripper``), the rollout builds and the view draws.
- **The fingers** (:class:`Fingers`): two pads either side of the held point along the finger
  travel, closed on a handle of radius ``r``, each on a finger that reaches back along the
  approach to the hand. The pads are the Franka Hand's rubber fingertips (``panda.urdf``:
  17.5 x 15.2 x 18.5 mm; 8 mm thick here, the handle between them).
"""

from __future__ import annotations

from dataclasses import dataclass

#: The handle's radius the pads close on by default, m (``execute.grip.GripSettings.handle_radius_m``).
HANDLE_RADIUS_M = 0.015

#: The stand-in's radius and how far short of the held point it stops, m.
STAND_IN_RADIUS_M = 0.04
STAND_IN_TIP_CLEARANCE_M = 0.03


@dataclass(frozen=True)
class Box:
    """A box in the tool frame: ``half_size`` (3,) and ``centre`` (3,), m, axes along the tool's."""
    name: str
    half_size: tuple
    centre: tuple


#: The Franka Hand's body in the tool frame (panda_hand_tcp): inside the bounds of
#: ``panda_description/meshes/collision/hand.stl`` (x +-0.032, y -0.104..0.100, z -0.129..-0.037
#: below the TCP), so that a plan the URDF's mesh keeps clear is clear of it too.
FRANKA_HAND_BOX = Box("hand", (0.03, 0.085, 0.025), (0.0, 0.0, -0.07))


@dataclass(frozen=True)
class StandInGripper:
    """A cylinder along the approach for a gripper the URDF lacks: from the flange (``length_m``
    behind the held point) to ``tip_clearance_m`` short of it, radius ``radius_m``."""
    length_m: float
    radius_m: float = STAND_IN_RADIUS_M
    tip_clearance_m: float = STAND_IN_TIP_CLEARANCE_M

    @property
    def span_m(self) -> tuple[float, float]:
        """(far, near) ends of the cylinder along the tool's z: ``-length_m``, ``-tip_clearance_m``."""
        return -self.length_m, -self.tip_clearance_m

    def to_dict(self) -> dict:
        """The trajectory's ``gripper`` key."""
        return {"stand_in": True, "length_m": self.length_m, "radius_m": self.radius_m,
                "tip_clearance_m": self.tip_clearance_m}

    @classmethod
    def from_dict(cls, gripper: dict | None) -> "StandInGripper | None":
        """The stand-in a trajectory's ``gripper`` key describes, or None (the URDF has the gripper)."""
        if not isinstance(gripper, dict) or not gripper.get("stand_in"):
            return None
        return cls(float(gripper["length_m"]), float(gripper["radius_m"]), float(gripper["tip_clearance_m"]))


@dataclass(frozen=True)
class Fingers:
    """Two fingers with pads, closed on a handle (each side along the finger travel, ``+y`` first)."""
    pad_half_size_m: tuple = (0.00875, 0.004, 0.00925)     # along the slip axis, finger travel, approach
    finger_half_size_m: tuple = (0.00875, 0.006, 0.018)    # the finger behind each pad
    finger_centre_z_m: float = -0.025                      # the finger's centre along the approach

    def pad(self, handle_radius_m: float, sign: float) -> Box:
        """The pad on side ``sign`` (+1: +y), its face on a handle of radius ``handle_radius_m``."""
        y = sign * (handle_radius_m + self.pad_half_size_m[1])
        return Box("pad", self.pad_half_size_m, (0.0, y, 0.0))

    def finger(self, handle_radius_m: float, sign: float) -> Box:
        """The finger on side ``sign`` just outside its pad."""
        y = sign * (handle_radius_m + 2 * self.pad_half_size_m[1] + self.finger_half_size_m[1])
        return Box("finger", self.finger_half_size_m, (0.0, y, self.finger_centre_z_m))

    def boxes(self, handle_radius_m: float) -> list[Box]:
        """Pads and fingers of both sides, closed on the handle."""
        return [part(handle_radius_m, sign) for sign in (1.0, -1.0) for part in (self.pad, self.finger)]


def stand_in_names(name: str) -> tuple[str, ...]:
    """The names :func:`stand_in_geometry_objects` gives its parts: ``name`` for the cylinder, then
    ``{name}_pad_0``, ``{name}_finger_0`` (the +y side), ``{name}_pad_1``, ``{name}_finger_1``."""
    return (name, *(f"{name}_{box.name}_{i // 2}" for i, box in enumerate(Fingers().boxes(HANDLE_RADIUS_M))))


def stand_in_geometry_objects(gripper: dict, joint: int, joint_T_tool, name: str) -> list:
    """The stand-in a trajectory's ``gripper`` key describes, as ``pin.GeometryObject`` s on
    ``joint`` (``joint_T_tool``: the tool frame in the joint's, ``pin.SE3``), named by
    :func:`stand_in_names`: the cylinder along the approach (:class:`StandInGripper`) and the
    pads and fingers closed on a handle of :data:`HANDLE_RADIUS_M` (:class:`Fingers`). One
    source for the planner's environment check and the view; the rollout builds the same
    boxes (``execute.physics.scene``)."""
    import coal
    import numpy as np
    import pinocchio as pin

    stand_in = StandInGripper.from_dict(gripper)
    far, near = stand_in.span_m
    parts = [(coal.Cylinder(stand_in.radius_m, near - far), (0.0, 0.0, (far + near) / 2))]
    parts += [(coal.Box(*(2 * np.asarray(box.half_size))), box.centre) for box in Fingers().boxes(HANDLE_RADIUS_M)]
    return [pin.GeometryObject(part_name, joint, joint_T_tool * pin.SE3(np.eye(3), np.asarray(centre, float)), shape)
            for part_name, (shape, centre) in zip(stand_in_names(name), parts, strict=True)]
