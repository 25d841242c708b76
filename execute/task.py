"""The task a recognition result asks of a robot: a grasp-point path and how the handle turns.

From a result (contract section 3, with the extras of docs/architecture.md) this
module builds a :class:`Task`: the tool-point path in the world frame, sampled
uniformly in time, and the handle's rotation along it (about the hinge for an
axial constraint; none for prismatic and planar).

The coordinate along the constraint comes from the demonstration
(``demonstration.t`` and ``demonstration.coordinate``), resampled at
``rate_hz`` and smoothed (Savitzky-Golay, cubic, ``smooth_s`` window) because a
person's hand is noisy at the sample level; or, when a range and a duration are
given, from a minimum-jerk profile between the two ends of the range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from execute.exceptions import ExecuteError

BASES = ("axial", "prismatic", "planar")
INTERACTIONS = ("rigid", "slip", "free")


@dataclass(frozen=True)
class Task:
    """What the tool must do, in the world frame.

    ``world_R_handle[k]`` is the handle's rotation at sample k relative to
    sample 0 (identity for prismatic and planar). ``handle_axis`` is the world
    direction of the handle's axis at sample 0 when the result fixes it (the
    recognized slip axis, else the hinge axis for axial); ``None`` leaves it to
    the planner (prismatic and planar without a slip axis).
    """

    source: str                    # for messages
    base: str
    interaction: str | None
    t: np.ndarray                  # (N,) s, from 0
    coordinate: np.ndarray         # (N,) rad or m; (N, 2) m for planar
    tool_position: np.ndarray      # (N, 3) world, m
    world_R_handle: np.ndarray     # (N, 3, 3)
    hinge_axis: np.ndarray | None  # (3,) world, axial only
    handle_axis: np.ndarray | None  # (3,) world
    parameters: dict
    mu_k: float | None             # recognized kinetic friction coefficient

    @property
    def samples(self) -> int:
        return len(self.t)

    def describe_sample(self, k: int) -> str:
        """Where sample k lies along the path, in words."""
        fraction = 100.0 * k / max(self.samples - 1, 1)
        if self.base == "axial":
            where = f"angle {math.degrees(self.coordinate[k] - self.coordinate[0]):.1f} deg"
        elif self.base == "prismatic":
            where = f"travel {self.coordinate[k] - self.coordinate[0]:.3f} m"
        else:
            u, v = self.coordinate[k]
            where = f"(u, v) = ({u:.3f}, {v:.3f}) m"
        return f"sample {k} (t = {self.t[k]:.2f} s demonstrated, {fraction:.0f}% of the path, {where})"


def _get(mapping, key: str, where: str, source: str):
    if not isinstance(mapping, dict) or key not in mapping:
        raise ExecuteError(f"{source}: key '{where}{key}' is missing")
    return mapping[key]


def _vector(mapping, key: str, where: str, source: str, unit: bool = True) -> np.ndarray:
    value = _get(mapping, key, where, source)
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ExecuteError(f"{source}: key '{where}{key}' is not a 3-vector: {value!r}") from None
    if array.shape != (3,) or not np.all(np.isfinite(array)):
        raise ExecuteError(f"{source}: key '{where}{key}' is not a finite 3-vector: {value!r}")
    if unit:
        norm = np.linalg.norm(array)
        if norm < 1e-9:
            raise ExecuteError(f"{source}: key '{where}{key}' is a zero vector")
        array = array / norm
    return array


def axis_rotation(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Rotations by ``angles`` (rad, (N,)) about the unit ``axis``: (N, 3, 3), Rodrigues."""
    x, y, z = axis
    K = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    s, c = np.sin(angles)[:, None, None], np.cos(angles)[:, None, None]
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def minimum_jerk(start, end, duration: float, rate_hz: float):
    """Times (N,) and a minimum-jerk profile (N, d) from ``start`` to ``end``."""
    n = max(int(round(duration * rate_hz)), 1) + 1
    t = np.linspace(0.0, duration, n)
    s = t / duration
    blend = 10 * s**3 - 15 * s**4 + 6 * s**5
    start, end = np.atleast_1d(start), np.atleast_1d(end)
    return t, start + blend[:, None] * (end - start)


def _resample(t: np.ndarray, coordinate: np.ndarray, rate_hz: float, smooth_s: float):
    from scipy.signal import savgol_filter

    duration = t[-1] - t[0]
    n = max(int(round(duration * rate_hz)), 1) + 1
    t_out = np.linspace(0.0, duration, n)
    columns = coordinate.reshape(len(t), -1)
    out = np.column_stack([np.interp(t_out, t - t[0], c) for c in columns.T])
    window = int(round(smooth_s * rate_hz)) | 1
    if window >= 5 and n > window:
        out = savgol_filter(out, window, 3, axis=0, mode="interp")
    return t_out, out


def _demonstration(result: dict, base: str, source: str):
    demo = _get(result, "demonstration", "", source)
    t = np.asarray(_get(demo, "t", "demonstration.", source), dtype=float)
    coordinate = np.asarray(_get(demo, "coordinate", "demonstration.", source), dtype=float)
    shape = (len(t), 2) if base == "planar" else (len(t),)
    if t.ndim != 1 or len(t) < 2 or coordinate.shape != shape:
        raise ExecuteError(f"{source}: key 'demonstration.coordinate' does not match "
                           f"'demonstration.t' ({coordinate.shape} vs {len(t)} times)")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(coordinate))):
        raise ExecuteError(f"{source}: key 'demonstration' has non-finite values")
    if np.any(np.diff(t) <= 0):
        raise ExecuteError(f"{source}: key 'demonstration.t' is not strictly increasing")
    return t, coordinate


def _orthonormal_to(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    helper = np.eye(3)[np.argmin(np.abs(normal))]
    u = np.cross(normal, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(normal, u)


def _mu_k(result: dict) -> float | None:
    friction = result.get("friction")
    if isinstance(friction, dict):
        value = friction.get("mu_k_median")
        if isinstance(value, (int, float)) and math.isfinite(value) and value > 0:
            return float(value)
    return None


def task_from_result(result: dict, rate_hz: float = 100.0, coordinate_range=None,
                     duration: float | None = None, smooth_s: float = 0.15,
                     source: str = "result") -> Task:
    """The :class:`Task` that ``result`` (contract section 3) describes.

    ``coordinate_range`` (start, end) in the constraint's coordinate (rad for
    axial, m for prismatic, (u, v) pairs in m for planar) and ``duration`` (s)
    replace the demonstrated range and timing when given (both or neither).
    """
    if (coordinate_range is None) != (duration is None):
        raise ExecuteError("a range and a duration go together: give both or neither")
    base = _get(result, "base", "", source)
    if base not in BASES:
        raise ExecuteError(f"{source}: key 'base' must be one of {', '.join(BASES)}: {base!r}")
    interaction = result.get("interaction")
    if interaction is not None and interaction not in INTERACTIONS:
        raise ExecuteError(f"{source}: key 'interaction' must be one of "
                           f"{', '.join(INTERACTIONS)} or null: {interaction!r}")
    params = _get(result, "parameters", "", source)
    where = "parameters."

    if coordinate_range is None:
        t_demo, c_demo = _demonstration(result, base, source)
        t, coordinate = _resample(t_demo, c_demo, rate_hz, smooth_s)
    else:
        if not (duration > 0 and math.isfinite(duration)):
            raise ExecuteError(f"duration must be a positive number of seconds: {duration}")
        t, coordinate = minimum_jerk(coordinate_range[0], coordinate_range[1], duration, rate_hz)
    if base != "planar":
        coordinate = coordinate[:, 0]

    n = len(t)
    hinge_axis = None
    world_R_handle = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
    if base == "axial":
        hinge_axis = _vector(params, "axis", where, source)
        center = _vector(params, "center", where, source, unit=False)
        radius = float(_get(params, "radius", where, source))
        if not (radius > 0 and math.isfinite(radius)):
            raise ExecuteError(f"{source}: key 'parameters.radius' must be positive: {radius}")
        e0 = _vector(params, "zero_direction", where, source)
        e0 = e0 - hinge_axis * (e0 @ hinge_axis)
        if np.linalg.norm(e0) < 1e-6:
            raise ExecuteError(f"{source}: key 'parameters.zero_direction' is parallel to 'axis'")
        e0 /= np.linalg.norm(e0)
        e1 = np.cross(hinge_axis, e0)
        tool_position = center + radius * (np.cos(coordinate)[:, None] * e0
                                           + np.sin(coordinate)[:, None] * e1)
        world_R_handle = axis_rotation(hinge_axis, coordinate - coordinate[0])
    elif base == "prismatic":
        direction = _vector(params, "direction", where, source)
        origin = _vector(params, "origin", where, source, unit=False)
        tool_position = origin + coordinate[:, None] * direction
    else:
        normal = _vector(params, "normal", where, source)
        origin = _vector(params, "origin", where, source, unit=False)
        if "plane_axes" in params:
            axes = np.asarray(params["plane_axes"], dtype=float)
            if axes.shape != (2, 3):
                raise ExecuteError(f"{source}: key 'parameters.plane_axes' must be two 3-vectors")
            u, v = axes
        else:
            u, v = _orthonormal_to(normal)
        tool_position = origin + coordinate[:, :1] * u + coordinate[:, 1:] * v

    if "slip_axis" in params:
        handle_axis = _vector(params, "slip_axis", where, source)
    elif interaction == "slip":
        raise ExecuteError(f"{source}: key 'parameters.slip_axis' is missing (interaction is slip)")
    else:
        handle_axis = hinge_axis
    return Task(source=source, base=base, interaction=interaction, t=t, coordinate=coordinate,
                tool_position=tool_position, world_R_handle=world_R_handle,
                hinge_axis=hinge_axis, handle_axis=handle_axis, parameters=params,
                mu_k=_mu_k(result))
