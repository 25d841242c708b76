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
from dataclasses import dataclass, field

import numpy as np

from execute.exceptions import ExecuteError
from slipkit.core.constraints import Hinge, Plane, Rail, as_unit
from slipkit.core.errors import ValidationError
from slipkit.core.profiles import minimum_jerk
from slipkit.core.result import Result, as_result


@dataclass(frozen=True)
class Task:
    """What the tool must do, in the world frame.

    ``world_R_handle[k]`` is the handle's rotation at sample k relative to
    sample 0 (identity for prismatic and planar). ``handle_axis`` is the world
    direction of the handle's axis at sample 0 when the result fixes it (the
    recognized slip axis, else the hinge axis for axial); ``None`` leaves it to
    the planner (prismatic and planar without a slip axis). ``constraint`` is
    the result's constraint as recognized (world frame, m).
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
    constraint: Hinge | Rail | Plane
    mu_k: float | None             # recognized kinetic friction coefficient
    up: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))  # (3,) world, unit

    @property
    def samples(self) -> int:
        return len(self.t)

    @property
    def pads_slid(self) -> bool:
        """Whether the pads slid over the handle while the demonstration's friction-to-grip
        ratio (``mu_k``) was measured, so that it is the kinetic coefficient: only in slip.
        In a rigid grasp nothing slid; in a free one the handle turned on its own bearing
        (the paper: "a free orientation granted through a hinge or bearing", whose
        friction reads "consistently higher than zero"), not in the pads. There the
        ratio only bounds the pads' coefficient from below (:mod:`execute.grip`)."""
        return self.interaction == "slip"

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


def minimum_jerk_motion(start, end, duration: float, rate_hz: float):
    """Times (N,) s and a minimum-jerk motion (N, d) from ``start`` to ``end`` in ``duration`` s."""
    n = max(int(round(duration * rate_hz)), 1) + 1
    t = np.linspace(0.0, duration, n)
    start, end = np.atleast_1d(start), np.atleast_1d(end)
    return t, start + minimum_jerk(t / duration)[:, None] * (end - start)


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


def world_up(result, source: str = "result") -> np.ndarray:
    """The world's up in the recording's frame, unit: the result's ``up`` (a
    :class:`~slipkit.core.result.Result` field, or a result dict's key, checked there;
    any non-zero length; camera-tracked recordings rarely have z up), else +z."""
    return as_result(result, source).world_up


#: Sample rates (Hz) a plan may ask for: below 1 Hz a door swing is a few
#: samples; above 1 kHz no arm controller takes the points.
RATE_RANGE_HZ = (1.0, 1000.0)

#: Longest motion (s) and most samples a plan may have.
MAX_DURATION_S = 3600.0
MAX_SAMPLES = 200_000

#: Fastest tool motion (m/s) that a --range motion may ask for, after the
#: slowest allowed time stretch: above any arm slipkit models (the Panda's
#: end effector is rated 1.7 m/s), so that such a motion is refused as too
#: fast rather than planned and blamed on the arm.
MAX_TOOL_SPEED_M_S = 2.0


def _check_size(rate_hz: float, duration: float, source: str) -> None:
    """Rate, duration and sample count within bounds; one line otherwise."""
    low, high = RATE_RANGE_HZ
    if not low <= rate_hz <= high:
        raise ExecuteError(f"{source}: rate {rate_hz:g} Hz: expected {low:g} to {high:g} Hz", key="rate")
    if not duration <= MAX_DURATION_S:
        raise ExecuteError(f"{source}: a {duration:g} s motion is longer than the {MAX_DURATION_S:g} s "
                           "a plan may last", key="duration")
    if duration * rate_hz > MAX_SAMPLES:
        raise ExecuteError(f"{source}: {duration:g} s at {rate_hz:g} Hz is {duration * rate_hz:.0f} samples, "
                           f"more than the {MAX_SAMPLES} a plan may have: lower the rate", key="rate")


def _check_speed(tool_position: np.ndarray, t: np.ndarray, max_time_scale: float, source: str) -> None:
    """A --range motion the arm could follow at some time stretch: peak tool speed
    at most :data:`MAX_TOOL_SPEED_M_S` once slowed by ``max_time_scale``."""
    if len(t) < 2:
        return
    speed = float(np.max(np.linalg.norm(np.diff(tool_position, axis=0), axis=1) / np.diff(t)))
    if speed / max_time_scale > MAX_TOOL_SPEED_M_S:
        raise ExecuteError(f"{source}: the motion is too fast: a {t[-1]:g} s motion moves the tool at up to "
                           f"{speed:.3g} m/s, {speed / max_time_scale:.3g} m/s even {max_time_scale:g}x slower; "
                           f"no arm goes faster than {MAX_TOOL_SPEED_M_S:g} m/s: give a longer --duration",
                           key="duration")


def derived_zero_direction(result: Result) -> np.ndarray | None:
    """The angle-0 direction (unit, world, ⊥ the axis) that a ``--range`` of an axial
    result without ``zero_direction`` counts from (the constraint's own
    :meth:`~slipkit.core.constraints.Hinge.orthonormal` choice); None where the result
    gives one, or is not axial."""
    if result.base != "axial" or result.constraint.zero_direction is not None:
        return None
    return result.constraint.orthonormal().zero_direction


def task_from_result(result: Result | dict, rate_hz: float = 100.0, coordinate_range=None,
                     duration: float | None = None, smooth_s: float = 0.15,
                     source: str = "result", max_time_scale: float | None = None) -> Task:
    """The :class:`Task` that ``result`` (a :class:`~slipkit.core.result.Result`,
    or its contract section 3 dictionary) describes.

    ``coordinate_range`` (start, end) in the constraint's coordinate (rad for
    axial, m for prismatic, (u, v) pairs in m for planar) and ``duration`` (s)
    replace the demonstrated range and timing when given (both or neither);
    with ``max_time_scale`` (the slowest allowed stretch), a range motion too
    fast for any arm even that much slower is refused. Rate, duration and
    samples are bounded (:data:`RATE_RANGE_HZ`, :data:`MAX_DURATION_S`,
    :data:`MAX_SAMPLES`).
    """
    if (coordinate_range is None) != (duration is None):
        raise ExecuteError("a range and a duration go together: give both or neither")
    result = as_result(result, source)
    base = result.base

    if coordinate_range is None:
        if result.demonstration is None:  # contract §3 alone: enough with a range to move through
            raise ValidationError(f"{source}: no demonstration to replay (key 'demonstration' is missing): give "
                                  "--range START END and --duration S", file=source, key="demonstration")
        t_demo, c_demo = result.demonstration.t, result.demonstration.coordinate
        _check_size(rate_hz, float(t_demo[-1] - t_demo[0]), source)
        t, coordinate = _resample(t_demo, c_demo, rate_hz, smooth_s)
    else:
        if not (duration > 0 and math.isfinite(duration)):
            raise ExecuteError(f"duration must be a positive number of seconds: {duration}")
        _check_size(rate_hz, duration, source)
        t, coordinate = minimum_jerk_motion(coordinate_range[0], coordinate_range[1], duration, rate_hz)
    if base != "planar":
        coordinate = coordinate[:, 0]

    if base == "axial" and result.constraint.zero_direction is None and coordinate_range is None:
        # Demonstrated angles count from the recognized zero direction; a --range's
        # angles count from the one derived below (derived_zero_direction).
        raise ValidationError(f"{source}: key 'parameters.zero_direction' is missing (the demonstrated angles "
                              "count from it): give it, or --range START END and --duration S",
                              file=source, key="parameters.zero_direction")
    geometry = result.constraint.orthonormal()
    tool_position = geometry.point_at(coordinate)
    world_R_handle = geometry.turn(coordinate)
    hinge_axis = geometry.axis if base == "axial" else None

    if coordinate_range is not None and max_time_scale is not None:
        _check_speed(tool_position, t, max_time_scale, source)
    handle_axis = as_unit(result.slip_axis) if result.slip_axis is not None else hinge_axis
    return Task(source=source, base=base, interaction=result.interaction, t=t, coordinate=coordinate,
                tool_position=tool_position, world_R_handle=world_R_handle,
                hinge_axis=hinge_axis, handle_axis=handle_axis, constraint=result.constraint,
                mu_k=result.mu_k, up=world_up(result, source))


@dataclass
class BaseTask:
    """The task expressed in the arm's base frame (the model's root frame)."""

    positions: np.ndarray          # (N, 3) base_p_tool to follow, m
    R_handle: np.ndarray           # (N, 3, 3) handle rotation since sample 0, base frame
    handle_axis: np.ndarray | None  # (3,) base frame
    dt: np.ndarray                 # (N-1,) s, demonstrated
    base_R_world: np.ndarray       # (3, 3)


def base_task(task: Task, world_T_base) -> BaseTask:
    """``task`` seen from an arm whose root frame is at ``world_T_base`` (pin.SE3)."""
    base_R_world = world_T_base.rotation.T
    positions = (task.tool_position - world_T_base.translation) @ base_R_world.T
    R_handle = base_R_world @ task.world_R_handle @ base_R_world.T
    axis = None if task.handle_axis is None else base_R_world @ task.handle_axis
    return BaseTask(positions, R_handle, axis, np.diff(task.t), base_R_world)

