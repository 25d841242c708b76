"""One meshcat scene: the recognized task and each trajectory's arm, side by side.

Every trajectory gets its own copy of the task (constraint, handle,
demonstration, the environment it was planned against) and its arm, shifted sideways on the screen so that copies do
not overlap, with a label above it (``rigid grasp``, ``slip grasp``) and a
grip-force gauge beside the label. The tool path is drawn coloured by grip
force (blue: none, red: the largest of all trajectories). All arms move in one
meshcat animation (the viewer's Animations panel plays, pauses and scrubs it):
meshcat keeps one animation per scene, so the copies cannot have one each.

Frames: ``world`` is the recording's world frame (contract); each copy sits
at ``world`` shifted by ``offset`` along the camera's right; the whole scene
node is then shifted by ``-centre`` so that the orbit camera, which turns
about the origin, turns about the middle of what is shown.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import meshcat.geometry as mg
import numpy as np

from slipkit.core.result import as_result
from slipkit.viewer import arm_view, camera, environment_view, rollout_view, scene, shapes

FPS = 30.0
COPY_MARGIN_M = 0.35
GAUGE_HEIGHT_M = 0.2
LOOP_REPETITIONS = 1000
SCENE_NODE = "slipkit"


@dataclass
class Layout:
    """What was drawn where (for tests and for the command's summary)."""

    centre: np.ndarray                   # world point moved to the scene origin
    camera_position: np.ndarray          # relative to the centre, world axes, m
    view: camera.View
    offsets: list[np.ndarray] = field(default_factory=list)  # world shift of each copy
    points: np.ndarray | None = None     # (m, 3) everything framed, world + offsets
    duration_s: float = 0.0


def build_scene(vis, result, trajectories: list[dict], sources: list[str],
                result_source: str, demonstration: scene.TongPath | None = None,
                rollouts: dict | None = None) -> Layout:
    """Draw ``result`` (a :class:`~slipkit.core.result.Result` or its
    dictionary) and ``trajectories`` (checked dictionaries) into meshcat ``vis``;
    ``rollouts`` (strategy -> ``slipkit rollout -o`` dict) over the copy of their strategy."""
    import meshcat.animation

    result = as_result(result, result_source)
    paths = [arm_view.arm_path(trajectory, source, FPS) for trajectory, source in zip(trajectories, sources)]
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
    offsets = _side_by_side(copy_points, view.right)

    root = vis[SCENE_NODE]
    animation = meshcat.animation.Animation(default_framerate=FPS)
    grip_max = max((float(np.max(p.grip_force_N)) for p in paths if p.grip_force_N is not None), default=0.0)
    label_points = []
    for index, (path, placement, coordinates, offset) in enumerate(zip(paths, placements, path_coordinates, offsets)):
        node = root[f"{index}_{path.strategy}"]
        node.set_transform(shapes.homogeneous(np.eye(3), offset))
        _draw_copy(node, animation, path, placement, constraint, coordinates, low, high, up, demonstration,
                   result.engaged)
        if rollouts and path.strategy in rollouts:
            rollout_view.draw_rollout(node["rollout"], animation, rollouts[path.strategy], path.t - path.t[0],
                                      f"<{path.strategy} rollout>")
        environment_view.draw_environment(node["task"]["environment"], node["task"]["moving"],
                                          environment_view.obstacles_of(trajectories[index]))
        top = copy_points[index] @ up
        label_centre = (copy_points[index].mean(axis=0) - (copy_points[index].mean(axis=0) @ up) * up
                        + (top.max() + 0.2) * up)
        _draw_label(node, animation, path, label_centre, view, up, grip_max)
        label_points += [label_centre + offset, label_centre + offset + (GAUGE_HEIGHT_M + 0.05) * up]

    points = np.vstack([p + o for p, o in zip(copy_points, offsets)] + [np.asarray(label_points)])
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    root.set_transform(shapes.homogeneous(np.eye(3), -centre))
    # The grid (meshcat turns it into its node's x-y plane) at the first
    # arm's base, in the shifted scene.
    floor = paths[0].world_T_base.copy()
    floor[:3, 3] -= centre
    vis["/Grid"].set_transform(floor)
    vis["/Axes"].set_property("visible", False)
    distance = camera.fitting_distance(points - centre, view)
    camera_position = -distance * view.forward
    camera.set_camera(vis, camera_position)
    vis.set_animation(animation, play=True, repetitions=LOOP_REPETITIONS)
    return Layout(centre=centre, camera_position=camera_position, view=view, offsets=offsets,
                  points=points, duration_s=max(float(p.t[-1] - p.t[0]) for p in paths))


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


def _draw_copy(node, animation, path: arm_view.ArmPath, placement, constraint, coordinates,
               low, high, up, demonstration, engaged) -> None:
    """One trajectory's copy of the task and its arm, with their motion;
    ``engaged``: the result's engaged interval (approach and release drawn grey)."""
    scene.draw_constraint(node["task"]["constraint"], constraint, low, high, up)
    scene.draw_handle(node["task"]["moving"], constraint, coordinates[0], up)
    if demonstration is not None:
        scene.draw_demonstration(node["task"]["demonstration"], demonstration, engaged=engaged)
    visuals = arm_view.load_meshes(node, path)
    node["arm"].set_transform(path.world_T_base)
    for name, stack in placement.items():
        node[visuals][name].set_transform(stack[0])
    _draw_tool_path(node["tool_path"], path)

    moves = constraint.motion(coordinates)
    for k in range(len(path.t)):
        with animation.at_frame(node, k) as frame:
            frame["task"]["moving"].set_transform(moves[k])
            for name, stack in placement.items():
                frame[visuals][name].set_transform(stack[k])


def _draw_tool_path(node, path: arm_view.ArmPath) -> None:
    """The path of the robot's grasp point, coloured by grip force when there is one."""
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


def _draw_label(node, animation, path: arm_view.ArmPath, centre, view: camera.View, up, grip_max: float) -> None:
    """``STRATEGY grasp`` above the copy, and the animated grip-force gauge beside it."""
    text = f"{path.strategy} grasp"
    if path.feasible is False:
        text += " (infeasible)"
    height = 0.07
    facing_right = view.right
    shapes.set_label(node["label"], text, centre, facing_right, up, height)
    if path.grip_force_N is None or grip_max <= 0:
        return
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
    # The bars share one scale (grip_max, the largest of all plans) so that they compare;
    # each label gives its own plan's peak.
    peak = float(np.max(path.grip_force_N))
    shapes.set_label(gauge["scale"], gauge_text(peak, grip_max), [0.0, GAUGE_HEIGHT_M + 0.03, 0.0],
                     [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.035)
    for k, force in enumerate(path.grip_force_N):
        with animation.at_frame(gauge["level"], k) as frame:
            frame.set_property("scale", "vector3", [1.0, max(force / grip_max, 1e-3), 1.0])
