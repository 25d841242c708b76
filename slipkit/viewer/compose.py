"""One meshcat scene: the recognized task and each trajectory's arm, side by side.

Every trajectory gets its own copy of the task (constraint, handle,
demonstration, the environment it was planned against) and its arm, shifted sideways on the screen so that copies do
not overlap, with a label above it (``rigid grasp``, ``slip grasp``) and a
grip-force gauge beside the label. The tool path is drawn coloured by grip
force (blue: none, red: the largest of all trajectories). Each arm stands on a
mount (a pedestal from the floor to its base) on a floor under the whole scene.
What moves is kept as :class:`Track` s (a node's transforms or scales per
frame): :func:`build_scene` turns them into one meshcat animation (the
viewer's Animations panel plays, pauses and scrubs it; meshcat keeps one
animation per scene, so the copies cannot have one each), or hands them to
the caller (the lesson page drives the scene itself). With ``share_meshes``
an arm whose model was drawn already gets no meshes of its own: the layout
names the nodes whose objects the page copies (``mesh_copies``), so a page
holds each model's meshes once.

Frames: ``world`` is the recording's world frame (contract); each copy sits
at ``world`` shifted by ``offset`` along the camera's right; the whole scene
node is then shifted by ``-centre`` so that the orbit camera, which turns
about the origin, turns about the middle of what is shown.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import meshcat.geometry as mg
import numpy as np

from slipkit.core.result import as_result
from slipkit.viewer import arm_view, camera, environment_view, rollout_view, scene, shapes
from slipkit.viewer.sources import Sources

FPS = 30.0
COPY_MARGIN_M = 0.35
GAUGE_HEIGHT_M = 0.2
GAUGE_TEXT_M = 0.035
MOUNT_RADIUS_M = 0.11
MOUNT_RGB = (0.35, 0.36, 0.4)
MOUNT_FRAMED_M = 0.1                 # how much of the mount the camera must show
FLOOR_RGB = (0.55, 0.5, 0.42)         # a warm mid grey: ground, not sky, and darker than the white arms
FLOOR_SIZE_M = 20.0                   # as large as meshcat's grid: the floor reaches the horizon
LOOP_REPETITIONS = 1000
SCENE_NODE = "slipkit"


@dataclass
class Track:
    """How one meshcat node moves: at times ``t`` (s, from the start of its
    trajectory), ``values`` are (n, 4, 4) transforms of its parent frame, or
    (n, 3) scales when ``kind`` is ``"scale"``; ``path`` the node's meshcat path."""

    path: str
    t: np.ndarray
    values: np.ndarray
    kind: str = "transform"


@dataclass
class Layout:
    """What was drawn where (for tests and for the command's summary)."""

    centre: np.ndarray                   # world point moved to the scene origin
    camera_position: np.ndarray          # relative to the centre, world axes, m
    view: camera.View
    offsets: list[np.ndarray] = field(default_factory=list)  # world shift of each copy
    points: np.ndarray | None = None     # (m, 3) everything framed, world + offsets
    duration_s: float = 0.0
    tracks: list[Track] = field(default_factory=list)
    mesh_copies: list[tuple[str, str]] = field(default_factory=list)  # (source node, target node) paths
    copy_paths: list[str] = field(default_factory=list)  # each copy's meshcat node, in trajectory order
    floor_height_m: float = 0.0          # the floor, along ``up`` in the world frame
    up: np.ndarray | None = None


def build_scene(vis, result, trajectories: list[dict], sources: Sources,
                demonstration: scene.TongPath | None = None, rollouts: dict | None = None, *,
                animate: bool = True, share_meshes: bool = False) -> Layout:
    """Draw ``result`` (a :class:`~slipkit.core.result.Result` or its dictionary) and
    ``trajectories`` (checked dictionaries, named by ``sources.trajectories``, one each)
    into meshcat ``vis``; ``rollouts`` (strategy ->
    ``slipkit rollout -o`` dict) over the copy of their strategy; ``animate``: play the
    layout's tracks (and the rollouts) as meshcat's animation."""
    import meshcat.animation

    animation = meshcat.animation.Animation(default_framerate=FPS)
    result_source = sources.result
    result = as_result(result, result_source)
    paths = [arm_view.arm_path(trajectory, source, FPS)
             for trajectory, source in zip(trajectories, sources.trajectories)]
    up = paths[0].world_T_base[:3, 2]
    constraint = scene.SceneConstraint.from_result(result, result_source, paths[0].tool_position_world[0])
    if demonstration is None:
        demonstration = scene.tong_path_from_result(result, constraint)
    path_coordinates = [constraint.coordinates(path.tool_position_world) for path in paths]
    task_coordinates = list(path_coordinates)
    if demonstration is not None:
        task_coordinates.append(constraint.coordinates(demonstration.positions))
    low, high = scene.coordinate_range(task_coordinates)

    placements = [arm_view.geometry_placements(path) for path in paths]
    task_points = _task_points(constraint, low, high, demonstration)
    copy_points = [np.vstack([arm_view.link_positions_world(path, placement), task_points])
                   for path, placement in zip(paths, placements)]
    view = camera.three_quarter_view(up, task_points.mean(axis=0) - paths[0].world_T_base[:3, 3])
    floor = min(0.0, min(float(np.min(p @ up)) for p in copy_points) - 0.02)
    copy_points = [np.vstack([p, _mount_points(path, up, floor)]) for p, path in zip(copy_points, paths)]
    offsets = _side_by_side(copy_points, view.right)

    task = _Task(constraint, low, high, up, demonstration, result.engaged)
    root = vis[SCENE_NODE]
    tracks: list[Track] = []
    mesh_copies: list[tuple[str, str]] = []
    drawn: dict[str, object] = {}  # urdf -> the node whose meshes an arm of that model copies
    grip_max = max((float(np.max(p.grip_force_N)) for p in paths if p.grip_force_N is not None), default=0.0)
    label_points, copy_paths = [], []
    for index, (path, placement, coordinates, offset) in enumerate(zip(paths, placements, path_coordinates, offsets)):
        node = root[f"{index}_{path.strategy}"]
        node.set_transform(shapes.homogeneous(np.eye(3), offset))
        copy_paths.append(node.path.lower())
        source = drawn.get(trajectories[index]["urdf"]) if share_meshes else None
        tracks += _draw_copy(node, path, placement, coordinates, task, source)
        mesh_copies += [] if source is None else [
            (source[arm_view.VISUALS][name].path.lower(), node[arm_view.VISUALS][name].path.lower()) for name in placement]
        drawn.setdefault(trajectories[index]["urdf"], node)
        _draw_mount(node["mount"], path, up, floor)
        if rollouts and path.strategy in rollouts:
            rollout_view.draw_rollout(node["rollout"], animation, rollouts[path.strategy], path.t - path.t[0],
                                      f"<{path.strategy} rollout>")
        environment_view.draw_environment(node["task"]["environment"], node["task"]["moving"],
                                          environment_view.obstacles_of(trajectories[index]))
        top = copy_points[index] @ up
        label_centre = (copy_points[index].mean(axis=0) - (copy_points[index].mean(axis=0) @ up) * up
                        + (top.max() + 0.2) * up)
        gauge_track, extent = _draw_label(node, path, label_centre, view, up, grip_max)
        tracks += gauge_track
        label_points += [p + offset for p in extent]

    points = np.vstack([p + o for p, o in zip(copy_points, offsets)] + [np.asarray(label_points)])
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    root.set_transform(shapes.homogeneous(np.eye(3), -centre))
    _draw_floor(vis, root["floor"], points, up, floor, centre)
    vis["/Axes"].set_property("visible", False)
    distance = camera.fitting_distance(points - centre, view)
    camera_position = -distance * view.forward
    camera.set_camera(vis, camera_position)
    if animate:
        vis.set_animation(_animate(vis, animation, tracks), play=True, repetitions=LOOP_REPETITIONS)
    return Layout(centre=centre, camera_position=camera_position, view=view, offsets=offsets,
                  points=points, duration_s=max(float(p.t[-1] - p.t[0]) for p in paths),
                  tracks=tracks, mesh_copies=mesh_copies, copy_paths=copy_paths, floor_height_m=floor, up=up)


def _animate(vis, animation, tracks: list[Track]):
    """``animation`` with the tracks added, at ``FPS`` (every track is sampled at it)."""
    for track in tracks:
        node = vis[track.path]
        for k, value in enumerate(track.values):
            with animation.at_frame(node, k) as frame:
                if track.kind == "scale":
                    frame.set_property("scale", "vector3", [float(v) for v in value])
                else:
                    frame.set_transform(value)
    return animation


def _mount_points(path: arm_view.ArmPath, up, floor: float) -> np.ndarray:
    """The top of the mount (world) for the camera to frame: the arm visibly stands on it.
    Not its foot: a tall mount would shrink the arms; the floor shows behind them anyway."""
    base = path.world_T_base[:3, 3]
    return np.array([base, base - min(float(base @ up - floor), MOUNT_FRAMED_M) * up])


def _draw_mount(node, path: arm_view.ArmPath, up, floor: float) -> None:
    """A pedestal from the floor up to the arm's base (none for a base on the floor)."""
    base = path.world_T_base[:3, 3]
    height = float(base @ up - floor)
    if height > 0.01:
        shapes.set_cylinder(node, base - height * up, base - 0.002 * up, MOUNT_RADIUS_M, MOUNT_RGB)


def _draw_floor(vis, node, points: np.ndarray, up, floor: float, centre: np.ndarray) -> None:
    """A solid floor under everything shown, with meshcat's grid lying on it."""
    frame = shapes.rotation_y_along(up)  # local y up: the box's thin side
    u, w = points @ frame[:, 0], points @ frame[:, 2]
    middle = (0.5 * (u.min() + u.max()) * frame[:, 0] + 0.5 * (w.min() + w.max()) * frame[:, 2]
              + floor * np.asarray(up, float))
    node.set_object(mg.Box([FLOOR_SIZE_M, 0.01, FLOOR_SIZE_M]), shapes.material(FLOOR_RGB))
    node.set_transform(shapes.homogeneous(frame, middle - 0.0051 * np.asarray(up, float)))
    # meshcat draws its grid in its node's x-y plane: (frame z, frame x, up) is right-handed.
    grid = shapes.homogeneous(np.column_stack([frame[:, 2], frame[:, 0], up]), middle - centre + 0.001 * up)
    vis["/Grid"].set_transform(grid)


def _task_points(constraint: scene.SceneConstraint, low, high, demonstration) -> np.ndarray:
    """World points the camera must frame for the task."""
    if constraint.base == "planar":
        corners = np.array([[low[0], low[1]], [low[0], high[1]], [high[0], low[1]], [high[0], high[1]]])
        points = constraint.grasp_points(corners)
    else:
        points = constraint.grasp_points(np.linspace(float(low[0]), float(high[0]), 16))
    if constraint.base == "axial":
        half = scene.hinge_half_length(constraint)
        points = np.vstack([points, constraint.point, constraint.point + half * constraint.axis,
                            constraint.point - half * constraint.axis])
    if demonstration is not None:
        points = np.vstack([points, demonstration.positions[np.all(np.isfinite(demonstration.positions), axis=1)]])
    return points


def _side_by_side(copy_points: list[np.ndarray], right: np.ndarray) -> list[np.ndarray]:
    """World offsets along ``right`` that put the copies next to each other on screen."""
    offsets, edge = [], None
    for points in copy_points:
        along = points @ right
        shift = 0.0 if edge is None else edge + COPY_MARGIN_M - along.min()
        offsets.append(shift * right)
        edge = along.max() + shift
    return offsets


class _Task(NamedTuple):
    """What every copy of the task draws alike: the constraint over the
    coordinate range ``low``..``high``, ``up`` (world frame), the tong path,
    and ``engaged``, the result's engaged interval (approach and release drawn grey)."""

    constraint: scene.SceneConstraint
    low: np.ndarray
    high: np.ndarray
    up: np.ndarray
    demonstration: scene.TongPath | None
    engaged: object


def _draw_copy(node, path: arm_view.ArmPath, placement, coordinates, task: _Task, mesh_source=None) -> list[Track]:
    """One trajectory's copy of the task and its arm; returns their motion.

    ``mesh_source``: a copy whose arm meshes this one's page copies
    (none drawn here), or None to draw them."""
    constraint, up, demonstration = task.constraint, task.up, task.demonstration
    scene.draw_constraint(node["task"]["constraint"], constraint, task.low, task.high, up)
    scene.draw_handle(node["task"]["moving"], constraint, coordinates[0], up)
    if demonstration is not None:
        scene.draw_demonstration(node["task"]["demonstration"], demonstration, engaged=task.engaged)
    if mesh_source is None:
        arm_view.load_meshes(node, path)
    node[arm_view.ARM_NODE].set_transform(path.world_T_base)
    for name, stack in placement.items():
        node[arm_view.VISUALS][name].set_transform(stack[0])
    _draw_tool_path(node["tool_path"], path)
    moving = node["task"]["moving"]
    return [Track(moving.path.lower(), path.t, constraint.motion(coordinates))] + [
        Track(node[arm_view.VISUALS][name].path.lower(), path.t, stack) for name, stack in placement.items()]


def _draw_tool_path(node, path: arm_view.ArmPath) -> None:
    """The path of the robot's grasp point, coloured by grip force when there is one; none for a
    plan that no start holds (the arm written still at its reference: a tube needs a length)."""
    if np.ptp(np.asarray(path.tool_position_world, float), axis=0).max() < 1e-9:
        return
    colors = None
    if path.grip_force_N is not None:
        colors = grip_colors(path.grip_force_N, max(float(np.max(path.grip_force_N)), 1e-9))
    shapes.set_tube(node, path.tool_position_world, 0.003, rgb=(0.3, 0.3, 0.3), rgb_per_point=colors)


def grip_colors(grip_force_N: np.ndarray, grip_max_N: float) -> np.ndarray:
    """(n, 3) colours: blue for no grip, through purple, to red at ``grip_max_N``."""
    level = np.clip(np.asarray(grip_force_N, float) / grip_max_N, 0.0, 1.0)[:, None]
    return (1.0 - level) * np.array([0.1, 0.3, 0.95]) + level * np.array([0.9, 0.1, 0.1])


def gauge_text(peak_N: float, top_N: float) -> str:
    """A gauge's label: its plan's own peak grip force, and the force at the top of the bar
    where that is another plan's."""
    peak, top = f"{peak_N:.0f}", f"{top_N:.0f}"
    return f"grip, peak {peak} N" + ("" if peak == top else f" (bar top {top} N)")


def _draw_label(node, path: arm_view.ArmPath, centre, view: camera.View, up,
                grip_max: float) -> tuple[list[Track], list[np.ndarray]]:
    """``STRATEGY grasp`` above the copy, and the grip-force gauge beside it.

    The gauge's bar is full at ``grip_max`` (the largest grip of all copies,
    so that bars compare); its label says this plan's own peak. Returns the
    bar's track and the world points (copy frame) the camera must frame.
    """
    text = f"{path.strategy} grasp"
    if path.feasible is False:
        text += " (infeasible)"
    height = 0.07
    facing_right = view.right
    shapes.set_label(node["label"], text, centre, facing_right, up, height)
    label_width = shapes.text_png(text)[1] * height
    extent = [centre - 0.5 * label_width * facing_right, centre + 0.5 * label_width * facing_right]
    if path.grip_force_N is None or grip_max <= 0:
        return [], extent
    label_width = shapes.text_png(text)[1] * height
    gauge_base = centre + (0.5 * label_width + 0.06) * facing_right - 0.5 * height * up
    # Gauge frame: x along the label, y up; the bar grows along y from the base.
    gauge = node["grip_gauge"]
    gauge.set_transform(shapes.homogeneous(np.column_stack([facing_right, up, np.cross(facing_right, up)]),
                                           gauge_base))
    gauge["frame"].set_object(mg.Cylinder(GAUGE_HEIGHT_M, 0.016), shapes.material((0.6, 0.6, 0.6), opacity=0.3))
    gauge["frame"].set_transform(shapes.homogeneous(np.eye(3), [0.0, 0.5 * GAUGE_HEIGHT_M, 0.0]))
    gauge["level"]["bar"].set_object(mg.Cylinder(GAUGE_HEIGHT_M, 0.012), shapes.material((0.9, 0.1, 0.1)))
    gauge["level"]["bar"].set_transform(shapes.homogeneous(np.eye(3), [0.0, 0.5 * GAUGE_HEIGHT_M, 0.0]))
    scale_text = gauge_text(float(np.max(path.grip_force_N)), grip_max)
    text_width = shapes.text_png(scale_text)[1] * GAUGE_TEXT_M
    shapes.set_label(gauge["scale"], scale_text, [0.0, GAUGE_HEIGHT_M + 0.03, 0.0], [1.0, 0.0, 0.0],
                     [0.0, 1.0, 0.0], GAUGE_TEXT_M)
    levels = np.column_stack([np.ones(len(path.t)), np.maximum(path.grip_force_N / grip_max, 1e-3),
                              np.ones(len(path.t))])
    # The text, centred over the gauge, is framed whole: the camera does not cut it off.
    top = gauge_base + (GAUGE_HEIGHT_M + 0.05) * up
    extent += [top - 0.5 * text_width * facing_right, top + 0.5 * text_width * facing_right]
    return [Track(gauge["level"].path.lower(), path.t, levels, kind="scale")], extent
