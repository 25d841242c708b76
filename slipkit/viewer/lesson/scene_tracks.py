"""The lesson's 3D scene: meshcat's drawing commands and the motion the page plays.

The scene is :func:`slipkit.viewer.compose.build_scene`'s (task copies, arms
on their mounts, floor, labels, gauges), drawn without meshcat's animation
and with each arm model's meshes once (the page copies them to the other
arms, ``mesh_copies``). Added here: the person's tongs in every copy,
moving along the demonstration.

Everything that moves is sampled on one :class:`Clock`, the recording's
time (s): the tongs at their own sample times, each plan from ``plan_start``
(the recording time its first sample replays) on, held at its ends. A track
is a node's meshcat path and, per clock tick, a 4x4 transform of its parent
frame (column-major, as three.js reads it) or a scale; the page sets them
with meshcat's own ``set_transform`` and the scale of the node's object.
"""

from __future__ import annotations

import base64
from dataclasses import dataclass

import numpy as np

from slipkit.core.rotations import unit
from slipkit.core.vocabulary import DEFAULT_TONGS_JSON
from slipkit.viewer import compose, scene, shapes
from slipkit.viewer.sources import Sources

MAX_TICKS = 1200          # the page holds at most this many instants (a long recording is sampled coarser)
TONG_RGB = (0.1, 0.45, 0.85)
PAD_RGB = (0.95, 0.85, 0.2)


@dataclass(frozen=True)
class Clock:
    """The page's instants: ``start + k / fps`` for k in 0..count-1 (s, the recording's time)."""

    start: float
    fps: float
    count: int

    @classmethod
    def spanning(cls, start: float, end: float) -> "Clock":
        duration = max(end - start, 1e-3)
        fps = min(compose.FPS, (MAX_TICKS - 1) / duration)
        return cls(float(start), float(fps), int(np.floor(duration * fps + 1e-9)) + 1)

    @property
    def times(self) -> np.ndarray:
        return self.start + np.arange(self.count) / self.fps

    def to_dict(self) -> dict:
        return {"start": self.start, "fps": self.fps, "count": self.count, "end": float(self.times[-1])}


def nearest_rows(sample_t: np.ndarray, at: np.ndarray) -> np.ndarray:
    """For each time in ``at``, the row of the nearest of the increasing ``sample_t``."""
    upper = np.clip(np.searchsorted(sample_t, at), 1, len(sample_t) - 1)
    if len(sample_t) == 1:
        return np.zeros(len(at), dtype=int)
    lower = upper - 1
    return np.where(at - sample_t[lower] <= sample_t[upper] - at, lower, upper)


def track_dict(path: str, values: np.ndarray, kind: str) -> dict:
    """A track for the page: float32, transforms column-major, base64."""
    values = np.asarray(values, float)
    flat = values.transpose(0, 2, 1).reshape(len(values), 16) if kind == "transform" else values
    return {"path": path, "kind": kind, "width": int(flat.shape[1]),
            "values": base64.b64encode(np.ascontiguousarray(flat, dtype="<f4").tobytes()).decode("ascii")}


def packed_commands(commands: list[bytes]) -> str:
    """The drawing commands as one zlib stream, base64: each a 4-byte little-endian length, then
    its msgpack bytes. The meshes are XML text (COLLADA), which deflates about 3x; the page
    inflates it with the browser's own ``DecompressionStream("deflate")``."""
    import struct
    import zlib

    stream = b"".join(struct.pack("<I", len(command)) + command for command in commands)
    return base64.b64encode(zlib.compress(stream, 6)).decode("ascii")


def tong_poses(demonstration: scene.TongPath) -> np.ndarray | None:
    """(n, 4, 4) ``world_T_tong`` of the demonstration's rows, or None without orientations."""
    from scipy.spatial.transform import Rotation

    if demonstration.quaternions is None:
        return None
    rows = np.all(np.isfinite(demonstration.quaternions), axis=1) & np.all(np.isfinite(demonstration.positions), axis=1)
    if not rows.any():
        return None
    quaternions = demonstration.quaternions.copy()
    positions = demonstration.positions.copy()
    # A dropout row shows the last pose before it.
    last = np.maximum.accumulate(np.where(rows, np.arange(len(rows)), 0))
    first = int(np.argmax(rows))
    last = np.where(last < first, first, last)
    quaternions, positions = quaternions[last], positions[last]
    tong_p_grasp = (np.asarray(demonstration.tong_p_grasp, float) if demonstration.tong_p_grasp is not None
                    else np.asarray(DEFAULT_TONGS_JSON["grasp_point"], float))
    world_R_tong = Rotation.from_quat(quaternions).as_matrix()
    poses = np.tile(np.eye(4), (len(positions), 1, 1))
    poses[:, :3, :3] = world_R_tong
    poses[:, :3, 3] = positions - world_R_tong @ tong_p_grasp
    return poses


def draw_tongs(node, tong_p_grasp) -> None:
    """The tongs in their own frame: two arms from the hinge (origin) to a pad
    either side of the grasp point, across the grip axis (tong y)."""
    grasp = np.asarray(tong_p_grasp, float)
    along = unit(grasp) if np.linalg.norm(grasp) > 1e-6 else np.array([1.0, 0.0, 0.0])
    for name, sign in (("left", 1.0), ("right", -1.0)):
        pad = grasp + sign * 0.025 * np.array([0.0, 1.0, 0.0])
        shapes.set_cylinder(node[name]["arm"], np.zeros(3), pad - 0.015 * along, 0.006, TONG_RGB)
        shapes.set_cylinder(node[name]["pad"], pad - 0.015 * along, pad + 0.012 * along, 0.012, PAD_RGB)


def scene_data(result: dict, trajectories: list[dict], sources: Sources,
               demonstration: scene.TongPath | None, plan_start: float) -> dict:
    """The scene's commands and tracks for the page (trajectories and result checked).

    Returns ``{"commands": packed_commands(...), "mesh_copies": [[from, to]], "tracks": [...],
    "clock": Clock.to_dict(), "camera": ...}``.
    """
    from slipkit.viewer.recorder import recording_visualizer

    visualizer = recording_visualizer()
    layout = compose.build_scene(visualizer, result, trajectories, sources, demonstration,
                                 animate=False, share_meshes=True)
    if demonstration is None:
        demonstration = _demonstration_of_result(result, sources.result, trajectories)
    tongs = None
    if demonstration is not None and demonstration.t is not None:
        tongs = tong_poses(demonstration)
    starts = [float(demonstration.t[0])] if tongs is not None else []
    ends = [float(demonstration.t[-1])] if tongs is not None else []
    clock = Clock.spanning(min(starts + [plan_start]),
                           max(ends + [plan_start + track.t[-1] for track in layout.tracks]))
    ticks = clock.times
    tracks = [track_dict(track.path, track.values[nearest_rows(track.t + plan_start, ticks)], track.kind)
              for track in layout.tracks]
    if tongs is not None:
        rows = nearest_rows(np.asarray(demonstration.t, float), ticks)
        for copy in layout.copy_paths:
            node = visualizer[copy]["tongs"]
            draw_tongs(node, demonstration.tong_p_grasp if demonstration.tong_p_grasp is not None
                       else DEFAULT_TONGS_JSON["grasp_point"])
            node.set_transform(tongs[rows[0]])
            tracks.append(track_dict(node.path.lower(), tongs[rows], "transform"))
    return {"commands": packed_commands(visualizer.window.scene_commands()),
            "mesh_copies": [list(pair) for pair in layout.mesh_copies], "tracks": tracks,
            "clock": clock.to_dict(), "has_tongs": tongs is not None}


def _demonstration_of_result(result: dict, result_source: str, trajectories: list[dict]):
    """The tongs as the result records them (its ``demonstration``, with its times), or None."""
    from slipkit.viewer import arm_view

    reference = arm_view.arm_path(trajectories[0], "<trajectory>").tool_position_world[0]
    demonstration = scene.tong_path_from_result(result, scene.SceneConstraint.from_result(result, result_source,
                                                                                         reference))
    times = (result.get("demonstration") or {}).get("t")
    if demonstration is None or times is None or len(times) != len(demonstration.positions):
        return None
    demonstration.t = np.asarray(times, float)
    return demonstration
