"""The recognized task drawn in meshcat: constraint, handle, demonstration.

:class:`SceneConstraint` is a recognition result's constraint
(:mod:`slipkit.core.constraints`, which owns the geometry: where the grasp
point is for a constraint coordinate, and the way back) with what drawing it
needs: the handle's direction and its motion. :class:`TongPath` is the tong
path drawn. The ``draw_*`` functions put them in a meshcat node whose frame is
the world frame.

What is drawn:

- axial: the hinge axis (a long thin rod), the grasp-point arc over the
  demonstrated angles, a translucent leaf from the axis to the handle that
  turns with it;
- prismatic: the rail over the demonstrated travel, a translucent front that
  slides with the handle;
- planar: a translucent patch of the plane covering the demonstrated region;
- the slip axis (when the interaction is slip) as an arrow at the handle's
  start, fixed in the world (paper section III);
- the handle as a cylinder along the slip axis if there is one, otherwise
  along the hinge axis (axial), across the rail (prismatic) or along the
  normal (planar).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from slipkit.core.constraints import Hinge, Plane, Rail, as_unit
from slipkit.core.result import as_result
from slipkit.core.rotations import perpendicular, unit
from slipkit.viewer import shapes

HANDLE_LENGTH_M = 0.12
HANDLE_RADIUS_M = 0.014
ROD_RADIUS_M = 0.006
PATH_RADIUS_M = 0.004

CONSTRAINT_RGB = (0.95, 0.55, 0.05)   # orange: what was recognized
HANDLE_RGB = (0.15, 0.15, 0.15)
PANEL_RGB = (0.55, 0.7, 0.85)
SLIP_RGB = (0.85, 0.1, 0.6)           # magenta: the slip axis
DEMO_RGB = (0.2, 0.6, 0.9)            # blue: the human demonstration
APPROACH_RGB = (0.6, 0.6, 0.6)        # grey: approach and release, outside the engaged part


#: The axis-like parameter of each base: what the view draws the constraint along.
_AXIS_KEY = {"axial": "axis", "prismatic": "direction", "planar": "normal"}


@dataclass
class SceneConstraint:
    """A recognized constraint as the view draws it: the result's constraint
    made orthonormal (:mod:`slipkit.core.constraints`, world frame, m, rad),
    its interaction and its slip axis (unit, world; None unless slip)."""

    geometry: Hinge | Rail | Plane
    interaction: str | None
    slip_axis: np.ndarray | None

    @classmethod
    def from_result(cls, result, source: str, reference_point=None) -> "SceneConstraint":
        """From a :class:`~slipkit.core.result.Result` or its dictionary
        (checked); ``reference_point`` (world, m) fixes the angle-0 direction
        where an axial result lacks ``zero_direction``."""
        result = as_result(result, source)
        slip_axis = as_unit(result.slip_axis) if result.interaction == "slip" else None
        return cls(result.constraint.orthonormal(toward=reference_point), result.interaction, slip_axis)

    @property
    def base(self) -> str:
        """``"axial"``, ``"prismatic"`` or ``"planar"``."""
        return self.geometry.base

    @property
    def point(self) -> np.ndarray:
        """Axial: the centre; prismatic, planar: the origin (world, m)."""
        return self.geometry.center if self.base == "axial" else self.geometry.origin

    @property
    def axis(self) -> np.ndarray:
        """Axial: the hinge axis; prismatic: the direction; planar: the normal (unit, world)."""
        return getattr(self.geometry, _AXIS_KEY[self.base])

    @property
    def radius(self) -> float:
        """Axial: the radius (m); else 0."""
        return float(self.geometry.radius) if self.base == "axial" else 0.0

    @property
    def plane_axes(self) -> np.ndarray:
        """Planar: the in-plane basis (2, 3), world."""
        return self.geometry.plane_axes

    def grasp_points(self, coordinate: np.ndarray) -> np.ndarray:
        """(n, 3) grasp points for coordinates: (n,) angles or travels, or (n, 2) plane (u, v)."""
        coordinate = np.asarray(coordinate, float)
        if self.base == "planar":
            return self.geometry.point_at(coordinate.reshape(-1, 2))
        return self.geometry.point_at(coordinate.reshape(-1))

    def grasp_point(self, coordinate) -> np.ndarray:
        """(3,) grasp point for one coordinate: an angle or travel, or a plane (u, v)."""
        return self.grasp_points(coordinate)[0]

    def coordinates(self, points: np.ndarray) -> np.ndarray:
        """The constraint coordinate of world points (their projection); angles unwrapped."""
        coordinate = self.geometry.coordinate(np.asarray(points, float))
        return np.unwrap(coordinate) if self.base == "axial" else coordinate

    def handle_axis(self, up) -> np.ndarray:
        """Direction of the handle in the world (constant for all three bases)."""
        if self.slip_axis is not None:
            return self.slip_axis
        if self.base != "prismatic":
            return self.axis
        across = np.cross(self.axis, up)
        return unit(across) if np.linalg.norm(across) > 1e-6 else perpendicular(self.axis)

    def motion(self, coordinate: np.ndarray) -> np.ndarray:
        """(n, 4, 4) ``world_T_moved``: how the handle's start pose moves to each coordinate.

        Axial: rotation about the hinge axis by the angle from the first
        coordinate; prismatic and planar: translation from the first point.
        """
        coordinate = np.asarray(coordinate, float)
        points = self.grasp_points(coordinate)
        moves = np.tile(np.eye(4), (len(points), 1, 1))
        if self.base == "axial":
            rotations = self.geometry.turn(coordinate)
            moves[:, :3, :3] = rotations
            moves[:, :3, 3] = self.point - rotations @ self.point
        else:
            moves[:, :3, 3] = points - points[0]
        return moves


@dataclass
class TongPath:
    """The tong path to draw: grasp points (n, 3) in the world, m; tong
    orientations (n, 4) ``[qx, qy, qz, qw]`` or None; ``tong_p_grasp``: the
    grasp point in the tong frame (draws the tongs' stem) or None; ``t``: the
    recording's time of each point (s), which places approach and release, or None."""

    positions: np.ndarray
    quaternions: np.ndarray | None = None
    tong_p_grasp: np.ndarray | None = None
    t: np.ndarray | None = None


def tong_path_from_result(result, constraint: SceneConstraint) -> TongPath | None:
    """The tong path that the result's demonstration records, or None.

    The result keeps the constraint coordinate per sample and the tong
    orientation at the first sample only. Later orientations follow the
    model: with a rigid axial grasp the tongs turn with the door; otherwise
    (slip, free, prismatic, planar) the start orientation is kept, which is
    consistent with the model (slip: the tongs may only turn about the fixed
    slip axis relative to the handle, which does not turn).
    """
    from scipy.spatial.transform import Rotation

    demonstration = as_result(result).demonstration
    if demonstration is None:
        return None
    coordinate = np.asarray(demonstration.coordinate, float)
    positions = constraint.grasp_points(coordinate)
    if demonstration.start_quaternion is None:
        return TongPath(positions)
    world_R_tong0 = Rotation.from_quat(demonstration.start_quaternion).as_matrix()
    if constraint.base == "axial" and constraint.interaction == "rigid":
        rotations = constraint.motion(coordinate)[:, :3, :3] @ world_R_tong0
    else:
        rotations = np.tile(world_R_tong0, (len(positions), 1, 1))
    return TongPath(positions, Rotation.from_matrix(rotations).as_quat())


def coordinate_range(coordinates: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Smallest and largest coordinate (each (1,) or (2,)) over several coordinate arrays."""
    stacked = np.concatenate([np.asarray(c, float).reshape(len(c), -1) for c in coordinates])
    return stacked.min(axis=0), stacked.max(axis=0)


def hinge_half_length(constraint: SceneConstraint) -> float:
    """Half the length of the hinge rod drawn for an axial constraint, m."""
    return max(0.6 * constraint.radius, 0.25)


def draw_constraint(node, constraint: SceneConstraint, low, high, up) -> None:
    """The fixed part of the constraint over coordinates ``low``..``high``."""
    import meshcat.geometry as mg

    if constraint.base == "axial":
        half = hinge_half_length(constraint)
        shapes.set_cylinder(node["axis"], constraint.point - half * constraint.axis,
                            constraint.point + half * constraint.axis, ROD_RADIUS_M, CONSTRAINT_RGB)
        angles = np.linspace(float(low[0]), float(high[0]), 64)
        shapes.set_tube(node["arc"], constraint.grasp_points(angles), ROD_RADIUS_M, CONSTRAINT_RGB)
    elif constraint.base == "prismatic":
        margin = 0.05
        ends = constraint.grasp_points(np.array([float(low[0]) - margin, float(high[0]) + margin]))
        shapes.set_cylinder(node["rail"], ends[0], ends[1], ROD_RADIUS_M, CONSTRAINT_RGB)
    else:
        margin = 0.06
        lo, hi = np.asarray(low, float) - margin, np.asarray(high, float) + margin
        centre = constraint.grasp_points(0.5 * (lo + hi)[None, :])[0]
        size = hi - lo
        frame = np.column_stack([constraint.plane_axes[0], constraint.plane_axes[1], constraint.axis])
        node["patch"].set_object(mg.Box([size[0], size[1], 0.004]), shapes.material(CONSTRAINT_RGB, opacity=0.35))
        node["patch"].set_transform(shapes.homogeneous(frame, centre - 0.002 * constraint.axis))
    if constraint.slip_axis is not None:
        start = constraint.grasp_point(low)
        shapes.set_arrow(node["slip_axis"], start - 0.12 * constraint.slip_axis, constraint.slip_axis,
                         0.24, 0.005, SLIP_RGB)


def draw_handle(node, constraint: SceneConstraint, start_coordinate, up) -> None:
    """The handle (and the leaf or front that carries it) at its start pose.

    ``node`` is then moved by :meth:`SceneConstraint.motion` to follow the task.
    """
    import meshcat.geometry as mg

    start = constraint.grasp_point(start_coordinate)
    along = constraint.handle_axis(up)
    shapes.set_cylinder(node["handle"], start - 0.5 * HANDLE_LENGTH_M * along,
                        start + 0.5 * HANDLE_LENGTH_M * along, HANDLE_RADIUS_M, HANDLE_RGB)
    if constraint.base == "axial":
        # The leaf: from the hinge line to just past the handle, across the axis.
        radial = start - constraint.point
        radial -= (radial @ constraint.axis) * constraint.axis
        width = 0.03 if constraint.radius < 0.15 else min(1.2 * constraint.radius, 0.45)
        length = np.linalg.norm(radial) + 0.04
        normal = np.cross(constraint.axis, unit(radial))
        frame = np.column_stack([unit(radial), constraint.axis, normal])
        centre = constraint.point + 0.5 * length * unit(radial) - 0.025 * normal * np.sign(
            normal @ (start - constraint.point) + 1e-12)
        node["leaf"].set_object(mg.Box([length, width, 0.012]), shapes.material(PANEL_RGB, opacity=0.45))
        node["leaf"].set_transform(shapes.homogeneous(frame, centre))
    elif constraint.base == "prismatic":
        # The drawer front: behind the handle (opening moves towards +direction).
        across = constraint.handle_axis(up)
        frame = np.column_stack([across, np.cross(constraint.axis, across), constraint.axis])
        node["front"].set_object(mg.Box([0.36, 0.16, 0.012]), shapes.material(PANEL_RGB, opacity=0.45))
        node["front"].set_transform(shapes.homogeneous(frame, start - 0.045 * constraint.axis))


def engaged_rows(demonstration: TongPath, engaged: dict | None) -> np.ndarray:
    """Which points lie in the result's ``engaged`` interval (all, without times or interval)."""
    n = len(demonstration.positions)
    bounds = [engaged.get(key) for key in ("t_start", "t_end")] if isinstance(engaged, dict) else []
    if demonstration.t is None or not all(isinstance(b, (int, float)) for b in bounds) or len(bounds) != 2:
        return np.ones(n, dtype=bool)  # no times, or no usable interval: nothing to grey
    return (demonstration.t >= bounds[0]) & (demonstration.t <= bounds[1])


def draw_demonstration(node, demonstration: TongPath, frames: int = 5, engaged: dict | None = None) -> None:
    """The tong path (grasp points) and ``frames`` tong frames along its engaged
    part; approach and release (outside the result's ``engaged`` interval) grey."""
    from scipy.spatial.transform import Rotation

    inside = engaged_rows(demonstration, engaged)
    rows = np.flatnonzero(inside)
    if rows.size < 2:
        inside, rows = np.ones(len(inside), dtype=bool), np.arange(len(inside))
    shapes.set_tube(node["path"], demonstration.positions[rows[0]:rows[-1] + 1], PATH_RADIUS_M, DEMO_RGB,
                    opacity=0.8)
    for name, part in (("approach", slice(0, rows[0] + 1)), ("release", slice(rows[-1], None))):
        if len(demonstration.positions[part]) >= 2:
            shapes.set_tube(node[name], demonstration.positions[part], PATH_RADIUS_M, APPROACH_RGB, opacity=0.5)
    if demonstration.quaternions is None:
        return
    valid = np.flatnonzero(np.all(np.isfinite(demonstration.quaternions), axis=1)
                           & np.all(np.isfinite(demonstration.positions), axis=1) & inside)
    for index, k in enumerate(valid[np.linspace(0, len(valid) - 1, frames).round().astype(int)]):
        world_R_tong = Rotation.from_quat(demonstration.quaternions[k]).as_matrix()
        world_T_frame = shapes.homogeneous(world_R_tong, demonstration.positions[k])
        shapes.set_triad(node[f"tongs_{index}"]["axes"], world_T_frame, 0.06, 0.0025)
        if demonstration.tong_p_grasp is not None and np.linalg.norm(demonstration.tong_p_grasp) > 1e-6:
            tong_origin = demonstration.positions[k] - world_R_tong @ demonstration.tong_p_grasp
            shapes.set_cylinder(node[f"tongs_{index}"]["stem"], tong_origin, demonstration.positions[k],
                                0.004, DEMO_RGB, opacity=0.7)
