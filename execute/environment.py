"""The environment a recognized constraint implies, as collision geometry (coal through Pinocchio).

A door swings on a leaf that closes into a fixed frame; a drawer slides on a
front into a cabinet; a wipe presses on a surface. The arm may touch the
handle with its gripper, and nothing else may touch these. This module builds
them as coal boxes, sized from the recognized parameters with the defaults of
:class:`EnvironmentSettings`, and checks an arm's joint path against them
(every arm collision geometry against every obstacle, through a Pinocchio
``GeometryModel``).

The handle (not modelled: the gripper may touch it) stands ``handle_standoff_m``
off the object, which lies on the side away from the person:

- with the demonstration's tong orientation (result key
  ``demonstration.start_quaternion``): the tongs' grasp end points from the
  hand to the handle (tong frame x), so the object lies along it;
- without it, the obvious side: a door or drawer opens towards the person
  (the leaf swings, the front slides, towards the person from the start to
  the end of the demonstration); a crank's machine lies below it, or, for
  an axis within 17 deg of horizontal, on the side from which the person saw
  the crank turn clockwise (the working direction of most cranks). Both are
  the same for an axis given either way round: an axis's sign carries no
  meaning (contract §3), and the turn's sign flips with it.
- a surface within 45 deg of horizontal always lies below the wiped patch
  (a table); a wall or slope: from the tongs as above, else a slope (tilted
  more than ``SLOPE_MIN_DEG`` from vertical) lies below the patch too, and a
  wall on the side of the normal as given, opposite to ``+normal`` (the only
  rule left that depends on an axis's sign).

Obstacles (world frame; "moving" ones have one placement per sample):

- axial, turned at most ``crank_min_deg``: the **door leaf** (moving), from
  the hinge to ``leaf_beyond_m`` past the handle, ``leaf_half_height_m`` above
  and below the handle along the hinge, ``leaf_thickness_m`` thick; and the
  **frame** it closes into (fixed): a box behind the leaf where it is most
  closed along the demonstration, as tall and wide, ``frame_depth_m`` deep.
- axial, turned more (a **crank**): the crank arm from the axis to the handle
  (moving), and the **machine** behind it (fixed), ``crank_body_depth_m`` deep.
- prismatic: the **drawer front** (moving), ``front_half_m`` around the rail;
  the **drawer body** behind it (moving), as deep as the travel; and the
  **cabinet** (fixed), its face ``cabinet_half_m`` around the rail at the
  closed front, ``cabinet_depth_m`` deep.
- planar: the **surface** (fixed), ``surface_margin_m`` beyond the
  demonstrated patch on every side, ``surface_thickness_m`` thick.

The arm's base belongs on the person's side: :attr:`Environment.person_side`
is the world direction from the object towards the person.

Arms whose gripper is not in their URDF (``robots.arms``: "no mesh") get a
stand-in for it (:mod:`robots.grippers`, the rollout's too): a cylinder from the
flange to ``gripper_tip_clearance_m`` short of the held point, radius
``gripper_radius_m``, and the fingers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from robots.grippers import STAND_IN_RADIUS_M, STAND_IN_TIP_CLEARANCE_M
from slipkit.core.result import as_result
from slipkit.core.rotations import perpendicular


@dataclass(frozen=True)
class EnvironmentSettings:
    handle_standoff_m: float = 0.05      # handle axis to the object's face
    leaf_half_height_m: float = 0.3      # door leaf above and below the handle
    leaf_beyond_m: float = 0.05          # door leaf past the handle (away from the hinge)
    leaf_thickness_m: float = 0.02
    frame_depth_m: float = 0.3           # fixed frame/cabinet behind the closed leaf
    crank_min_deg: float = 200.0         # an axial task turned further is a crank
    crank_arm_m: float = 0.03            # crank arm cross-section
    crank_body_depth_m: float = 0.2
    front_half_m: float = 0.2            # drawer front around the rail
    cabinet_half_m: float = 0.4          # cabinet face around the rail
    cabinet_depth_m: float = 0.4
    surface_margin_m: float = 0.15       # surface beyond the demonstrated patch
    surface_thickness_m: float = 0.05
    gap_m: float = 0.005                 # between a moving part and the fixed one
    clearance_m: float = 0.01            # the planner's safety distance to every obstacle
    gripper_radius_m: float = STAND_IN_RADIUS_M   # modelled gripper (arms without one in the URDF)
    gripper_tip_clearance_m: float = STAND_IN_TIP_CLEARANCE_M


@dataclass
class Obstacle:
    name: str
    size: np.ndarray                     # (3,) box side lengths, m
    world_T_box: np.ndarray              # (4, 4) fixed, or (N, 4, 4) moving, box centre

    @property
    def moving(self) -> bool:
        return self.world_T_box.ndim == 3

    def at(self, k: int) -> np.ndarray:
        return self.world_T_box[k] if self.moving else self.world_T_box

    def shape(self):
        import coal

        return coal.Box(*[float(v) for v in self.size])


@dataclass
class Environment:
    obstacles: list[Obstacle]
    person_side: np.ndarray              # (3,) world, unit: from the object towards the person
    side_from: str                       # "tongs" or the rule used (module docstring)
    settings: EnvironmentSettings = field(default_factory=EnvironmentSettings)

    def describe(self) -> dict:
        """JSON form (trajectory key ``metrics.environment``): each obstacle's name, box
        size, whether it moves, and its pose at the first sample; the rule and settings."""
        return {"obstacles": [{"name": o.name, "size_m": o.size.tolist(), "moving": o.moving,
                               "world_T_box_start": o.at(0).tolist()} for o in self.obstacles],
                "person_side": self.person_side.tolist(), "side_from": self.side_from,
                "settings": dict(self.settings.__dict__)}


# -- geometry helpers -----------------------------------------------------

def _pose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def _frames(x: np.ndarray, y: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """(N, 4, 4) poses whose x and y axes are the rows of ``x``, ``y`` (N, 3), at ``centres``."""
    z = np.cross(x, y)
    T = np.broadcast_to(np.eye(4), (len(centres), 4, 4)).copy()
    T[:, :3, 0], T[:, :3, 1], T[:, :3, 2], T[:, :3, 3] = x, y, z, centres
    return T


def _tong_direction(result) -> np.ndarray | None:
    """World direction from the hand to the handle at the start (tong frame x), if recorded."""
    from scipy.spatial.transform import Rotation

    demonstration = as_result(result).demonstration
    if demonstration is None or demonstration.start_quaternion is None:
        return None
    return Rotation.from_quat(demonstration.start_quaternion).as_matrix()[:, 0]


def _object_sign(axis: np.ndarray, tongs: np.ndarray | None, fallback: float):
    """(+1 or -1, source): the sign of ``axis`` pointing into the object."""
    if tongs is not None and abs(float(tongs @ axis)) > 0.2:
        return (1.0 if tongs @ axis > 0 else -1.0), "tongs"
    return fallback, "rule"


# -- the environments -----------------------------------------------------

def _hinge(task):
    """(axis, centre, radius, (N, 3) unit directions from the axis to the handle)."""
    a = task.hinge_axis
    centre = np.asarray(task.constraint.center, float)
    radial = task.tool_position - centre
    radial -= np.outer(radial @ a, a)
    return a, centre, float(task.constraint.radius), radial / np.linalg.norm(
        radial, axis=1, keepdims=True)


def _door(task, settings, tongs):
    s = settings
    a, centre, radius, e = _hinge(task)                             # e: hinge -> handle
    n = np.cross(a, e)                                              # the leaf's swing direction
    swing = np.sign(task.coordinate[-1] - task.coordinate[0]) or 1.0
    # The leaf swings towards the person: the object side is -swing n (module docstring).
    sign, source = _object_sign(n[0], tongs, -swing)
    into = sign * n                                                 # (N, 3) handle -> object
    # The leaf moves into the object side where sign * d(angle) > 0: the
    # closed position is the angle furthest that way (a demonstration may
    # start part-open, or push the door shut past where it began).
    closed = int(np.argmax(sign * task.coordinate))
    depth = s.handle_standoff_m + s.leaf_thickness_m / 2
    width = radius + s.leaf_beyond_m
    # The arc's centre lies on the hinge at the handle's height.
    leaf_centres = centre + e * (width / 2) + into * depth
    leaf = Obstacle("door leaf", np.array([width, 2 * s.leaf_half_height_m, s.leaf_thickness_m]),
                    _frames(e, np.broadcast_to(a, e.shape), leaf_centres))
    frame_offset = s.handle_standoff_m + s.leaf_thickness_m + s.gap_m + s.frame_depth_m / 2
    frame_centre = centre + e[closed] * (width / 2) + into[closed] * frame_offset
    frame = Obstacle("door frame", np.array([width, 2 * s.leaf_half_height_m, s.frame_depth_m]),
                     _frames(e[closed][None], a[None], frame_centre[None])[0])
    return [leaf, frame], -into[closed], source if source == "tongs" else "door opens towards the person"


def _crank(task, settings, tongs):
    s = settings
    a, centre, radius, e = _hinge(task)
    if abs(a @ task.up) > 0.3:  # the machine below
        fallback = -1.0 if a @ task.up > 0 else 1.0
    else:  # seen clockwise from the person: the right-handed turn about `into` is positive
        fallback = 1.0 if task.coordinate[-1] >= task.coordinate[0] else -1.0
    sign, source = _object_sign(a, tongs, fallback)
    into = sign * a
    arm_offset = s.handle_standoff_m + s.crank_arm_m / 2
    arm_centres = centre + e * (radius / 2) + into * arm_offset
    crank_arm = Obstacle("crank arm", np.array([radius + s.crank_arm_m, s.crank_arm_m, s.crank_arm_m]),
                         _frames(e, np.cross(into, e), arm_centres))
    body_offset = s.handle_standoff_m + s.crank_arm_m + s.gap_m + s.crank_body_depth_m / 2
    side = 2 * (radius + s.leaf_beyond_m)
    u = perpendicular(into)
    body = Obstacle("crank machine", np.array([side, side, s.crank_body_depth_m]),
                    _frames(u[None], np.cross(into, u)[None], (centre + into * body_offset)[None])[0])
    return [crank_arm, body], -into, source if source == "tongs" else "crank machine below / turned clockwise"


def _drawer(task, settings, tongs):
    s = settings
    d = np.array(task.constraint.direction, float)
    d /= np.linalg.norm(d)
    pull = np.sign(task.coordinate[-1] - task.coordinate[0]) or 1.0
    sign, source = _object_sign(d, tongs, -pull)                  # pulled towards the person
    into = sign * d
    travel = float(np.ptp(task.coordinate))
    u = perpendicular(into)
    v = np.cross(into, u)
    n = task.samples
    U, V = np.broadcast_to(u, (n, 3)), np.broadcast_to(v, (n, 3))
    front_offset = s.handle_standoff_m + s.leaf_thickness_m / 2
    front = Obstacle("drawer front", np.array([2 * s.front_half_m, 2 * s.front_half_m,
                                               s.leaf_thickness_m]),
                     _frames(U, V, task.tool_position + into * front_offset))
    body_depth = travel + s.gap_m
    body_offset = s.handle_standoff_m + s.leaf_thickness_m + body_depth / 2
    body_half = s.front_half_m - s.gap_m
    body = Obstacle("drawer body", np.array([2 * body_half, 2 * body_half, body_depth]),
                    _frames(U, V, task.tool_position + into * body_offset))
    # The closed front: the sample furthest into the object.
    closed = int(np.argmax(task.tool_position @ into))
    cabinet_offset = s.handle_standoff_m + s.leaf_thickness_m + s.gap_m + s.cabinet_depth_m / 2
    cabinet = Obstacle("cabinet", np.array([2 * s.cabinet_half_m, 2 * s.cabinet_half_m,
                                            s.cabinet_depth_m]),
                       _pose(np.column_stack([u, v, into]),
                             task.tool_position[closed] + into * cabinet_offset))
    return [front, body, cabinet], -into, source if source == "tongs" else "drawer pulled towards the person"


#: A surface tilted more than this from vertical (deg) is a slope, wiped from above.
SLOPE_MIN_DEG = 10.0


def _surface(task, settings, tongs):
    s = settings
    normal = np.array(task.constraint.normal, float)
    normal /= np.linalg.norm(normal)
    if abs(normal @ task.up) >= math.cos(math.radians(45)):
        sign, source = (-1.0 if normal @ task.up > 0 else 1.0), "table: below a horizontal surface"
    else:
        # A slope is wiped from above, as a table is: the same side for either sign of the
        # normal. Only a wall (within SLOPE_MIN_DEG of vertical) falls back on the sign as given.
        sloped = abs(normal @ task.up) > math.sin(math.radians(SLOPE_MIN_DEG))
        fallback = (-1.0 if normal @ task.up > 0 else 1.0) if sloped else -1.0
        sign, source = _object_sign(normal, tongs, fallback)
        if source != "tongs":
            source = "slope: below the surface" if sloped else "surface behind the normal as given"
    into = sign * normal
    u = perpendicular(into)
    v = np.cross(into, u)
    local = task.tool_position @ np.column_stack([u, v])
    low, high = local.min(axis=0) - s.surface_margin_m, local.max(axis=0) + s.surface_margin_m
    middle = (low + high) / 2
    plane_depth = float((task.tool_position @ into).max())          # the deepest contact point
    centre = (middle[0] * u + middle[1] * v
              + into * (plane_depth + s.handle_standoff_m + s.surface_thickness_m / 2))
    surface = Obstacle("surface", np.r_[high - low, s.surface_thickness_m],
                       _pose(np.column_stack([u, v, into]), centre))
    return [surface], -into, source


def environment_for(task, result, settings: EnvironmentSettings | None = None) -> Environment:
    """The obstacles ``task`` (from ``result``, a Result or its dictionary) implies, in the world frame (module docstring)."""
    settings = settings or EnvironmentSettings()
    tongs = _tong_direction(result)
    if task.base == "axial":
        turned = math.degrees(float(np.ptp(task.coordinate)))
        build = _crank if turned > settings.crank_min_deg else _door
    else:
        build = _drawer if task.base == "prismatic" else _surface
    obstacles, person_side, source = build(task, settings, tongs)
    return Environment(obstacles, person_side / np.linalg.norm(person_side), source, settings)
