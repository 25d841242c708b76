"""The mechanism a result describes, placed where the plan grasps it (world frame).

- axial: a **door leaf** (or a **crank**, turned further than the
  environment's ``crank_min_deg``) on a hinge joint on the recognized axis
  through the recognized centre;
- prismatic: a **drawer** on a slide joint along the recognized direction;
- planar: a **block** on the recognized surface, free to slide on it and
  pressed onto it.

The handle is a capsule on the moving body at the plan's first grasp point,
along the tool's slip axis there. Its resistance is the planner's load force
at the handle: the hinge's friction loss is ``F_load R`` (``R`` the handle's
distance from the axis), the slide's ``F_load``, the block's surface friction
``mu_s`` with a press force ``F_load / mu_s``; its inertia is the handle's
mass at the handle (``m R^2`` about the hinge). The joint's range is the
demonstrated one (``demonstration.coordinate``), widened to the planned
motion and by a margin, so that the joint stops a plan that overruns
neither. The door leaf, frame, drawer, cabinet or surface are the boxes the
plan was checked against (trajectory key ``metrics.environment``), on the
moving body or fixed in the world.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slipkit.core.rotations import perpendicular, unit

#: Widening of the joint range beyond the demonstrated and planned motion.
RANGE_MARGIN = {"hinge": math.radians(5.0), "slide": 0.01}

#: How far the surface lies beyond the handle when the plan modelled none, m.
DEFAULT_STANDOFF_M = 0.05


@dataclass(frozen=True)
class Box:
    """An environment box: ``size`` (3,) side lengths, m; ``world_T_box`` (4, 4) its centre at the start."""
    name: str
    size: np.ndarray
    world_T_box: np.ndarray
    moving: bool


@dataclass(frozen=True)
class Mechanism:
    """``kind``: hinge, slide or block. ``axis``: the hinge axis, slide direction
    or surface normal (for a block pointing from the handle into the surface);
    ``anchor``: a point of the hinge axis, or the handle's start for the others."""

    kind: str
    name: str                     # door, crank, drawer, block
    axis: np.ndarray              # (3,) world, unit
    anchor: np.ndarray            # (3,) world
    handle_point: np.ndarray      # (3,) world, the first grasp point
    handle_axis: np.ndarray       # (3,) world, unit
    joint_range: tuple | None     # (low, high) rad or m from the start; None: unlimited
    friction_loss: float          # N·m (hinge) or N (slide); block: surface friction coefficient
    press_force_N: float          # block only: pressing it onto its surface
    mass_kg: float
    boxes: tuple                  # (Box, ...)

    @property
    def lever_m(self) -> float:
        """The handle's distance from the hinge axis (hinge), else 1."""
        if self.kind != "hinge":
            return 1.0
        offset = self.handle_point - self.anchor
        return float(np.linalg.norm(offset - (offset @ self.axis) * self.axis))

    def plane_axes(self) -> np.ndarray:
        """(2, 3) two unit vectors spanning the block's surface."""
        first = perpendicular(self.axis)
        return np.array([first, np.cross(self.axis, first)])

    def coordinate(self, world_points: np.ndarray) -> np.ndarray:
        """(N, 1) angle (rad) or travel (m), or (N, 2) in-plane displacement (m), of
        grasp points (N, 3) relative to the first grasp point: the plan's coordinate."""
        offset = np.asarray(world_points, float) - self.handle_point
        if self.kind == "slide":
            return (offset @ self.axis)[:, None]
        if self.kind == "block":
            return offset @ self.plane_axes().T
        radial0 = _radial(self.handle_point - self.anchor, self.axis)
        radial = _radial(np.asarray(world_points, float) - self.anchor, self.axis)
        sin = np.cross(radial0, radial) @ self.axis
        return np.unwrap(np.arctan2(sin, radial @ radial0))[:, None]


def _radial(offset: np.ndarray, axis: np.ndarray) -> np.ndarray:
    return offset - np.outer(offset @ axis, axis) if offset.ndim == 2 else offset - (offset @ axis) * axis


def _boxes(trajectory: dict) -> list[Box]:
    environment = (trajectory.get("metrics") or {}).get("environment") or {}
    return [Box(o["name"], np.asarray(o["size_m"], float), np.asarray(o["world_T_box_start"], float),
                bool(o["moving"])) for o in environment.get("obstacles", [])]


def _demonstrated_span(result: dict) -> np.ndarray:
    """The demonstrated coordinate relative to its start (empty when not given)."""
    demonstration = result.get("demonstration") or {}
    coordinate = np.asarray(demonstration.get("coordinate") or [], float)
    return coordinate - coordinate[0] if coordinate.ndim == 1 and len(coordinate) else np.zeros(0)


def _range(kind: str, result: dict, planned: np.ndarray) -> tuple:
    span = np.concatenate([_demonstrated_span(result), planned[:, 0], [0.0]])
    margin = RANGE_MARGIN[kind]
    return float(span.min() - margin), float(span.max() + margin)


def mechanism_for(result: dict, trajectory: dict, motion, settings) -> Mechanism:
    """The :class:`Mechanism` of a checked ``result``, grasped where ``motion``
    (:class:`~execute.physics.planned.PlannedMotion`) starts; ``settings`` a
    :class:`~execute.physics.settings.RolloutSettings` with its handle resolved."""
    parameters, base = result["parameters"], result["base"]
    handle_point = motion.world_T_tool[0, :3, 3].copy()
    handle_axis = unit(motion.world_handle_axis)
    boxes = _boxes(trajectory)
    load, mass = settings.load_force_N, settings.handle_mass_kg
    common = dict(handle_point=handle_point, handle_axis=handle_axis, boxes=tuple(boxes))
    if base == "axial":
        axis = unit(parameters["axis"])
        draft = Mechanism("hinge", "door", axis, np.asarray(parameters["center"], float),
                          joint_range=None, friction_loss=0.0, press_force_N=0.0, mass_kg=mass, **common)
        planned = draft.coordinate(motion.world_T_tool[:, :3, 3])
        name = "crank" if any(box.name.startswith("crank") for box in boxes) else "door"
        return Mechanism("hinge", name, axis, draft.anchor, joint_range=_range("hinge", result, planned),
                         friction_loss=load * draft.lever_m, press_force_N=0.0, mass_kg=mass, **common)
    if base == "prismatic":
        axis = unit(parameters["direction"])
        draft = Mechanism("slide", "drawer", axis, handle_point, joint_range=None, friction_loss=0.0,
                          press_force_N=0.0, mass_kg=mass, **common)
        planned = draft.coordinate(motion.world_T_tool[:, :3, 3])
        return Mechanism("slide", "drawer", axis, handle_point, joint_range=_range("slide", result, planned),
                         friction_loss=load, press_force_N=0.0, mass_kg=mass, **common)
    normal = unit(parameters["normal"])
    surface = [box for box in boxes if not box.moving]
    towards = (surface[0].world_T_box[:3, 3] - handle_point) if surface else motion.world_T_tool[0, :3, 2]
    press = normal if towards @ normal > 0 else -normal
    if not surface:
        boxes.append(_default_surface(handle_point, press))
    common["boxes"] = tuple(boxes)
    return Mechanism("block", "block", press, handle_point, joint_range=None, friction_loss=settings.block_surface_mu,
                     press_force_N=load / settings.block_surface_mu, mass_kg=mass, **common)


def _default_surface(handle_point: np.ndarray, press: np.ndarray, thickness: float = 0.05) -> Box:
    """A surface ``DEFAULT_STANDOFF_M`` beyond the handle, when the plan modelled none."""
    T = np.eye(4)
    first = perpendicular(press)
    T[:3, :3] = np.column_stack([first, np.cross(press, first), press])
    T[:3, 3] = handle_point + (DEFAULT_STANDOFF_M + thickness / 2) * press
    return Box("surface", np.array([1.0, 1.0, thickness]), T, moving=False)


def surface_distance(mechanism: Mechanism) -> float:
    """Block: distance from the handle's axis to its surface's face, m (the block fills it)."""
    box = next(box for box in mechanism.boxes if not box.moving)
    R = box.world_T_box[:3, :3]
    thickness = float(box.size[int(np.argmax(np.abs(R.T @ mechanism.axis)))])
    return float((box.world_T_box[:3, 3] - mechanism.handle_point) @ mechanism.axis - thickness / 2)
