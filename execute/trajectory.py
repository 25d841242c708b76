"""A planned joint trajectory and its JSON form (contract section 4, plus extras).

Extras beyond the contract: ``grip_force_N`` (one per time sample, N),
``time_scale`` (>= 1: how much slower than the demonstration), ``metrics``,
``task`` (``tool_position_world``: the path the tool point must follow, and
the constraint), ``world_slip_axis`` (slip), and ``infeasible`` (a list of
``{"sample", "t", "where", "why"}``, first failure first) when ``feasible`` is
false.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from execute.exceptions import ExecuteError
from recognize.output import write_json_atomically


@dataclass
class Trajectory:
    robot: str
    urdf: str
    strategy: str
    joint_names: list
    t: np.ndarray                  # (N,) s
    q: np.ndarray                  # (N, n) rad
    world_T_base: object           # pin.SE3: the model's root frame in the world
    tool_frame: str
    frame_T_tool: object           # pin.SE3: the grasp point in tool_frame
    tool_slip_axis: np.ndarray | None  # (3,) in the tool frame (slip only)
    world_slip_axis: np.ndarray | None  # (3,) world (slip only)
    feasible: bool
    failures: list
    time_scale: float
    grip_force_N: np.ndarray       # (N,)
    metrics: dict
    tool_position_world: np.ndarray  # (N, 3) the path the tool point must follow
    base: str
    interaction: str | None

    @property
    def infeasible_reason(self) -> str | None:
        """The first failure in one line, or None when feasible."""
        if not self.failures:
            return None
        first = self.failures[0]
        return f"{first['why']} at {first['where']}"


def _quaternion(rotation) -> list[float]:
    from scipy.spatial.transform import Rotation

    return [float(v) for v in Rotation.from_matrix(np.asarray(rotation)).as_quat()]


def _pose(se3) -> dict:
    return {"position": [float(v) for v in se3.translation], "quaternion": _quaternion(se3.rotation)}


def _clean(value):
    """JSON-safe: floats finite or None, numpy to lists."""
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.ndarray):
        return _clean(value.tolist())
    if isinstance(value, (np.floating, float)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def trajectory_to_dict(trajectory: Trajectory) -> dict:
    """The trajectory as contract section 4 JSON (a dict), with the extras above."""
    out = {
        "robot": trajectory.robot,
        "urdf": trajectory.urdf,
        "strategy": trajectory.strategy,
        "joint_names": list(trajectory.joint_names),
        "t": trajectory.t,
        "q": trajectory.q,
        "base_placement": _pose(trajectory.world_T_base),
        "tool": {"frame": trajectory.tool_frame, **_pose(trajectory.frame_T_tool)},
        "feasible": bool(trajectory.feasible),
    }
    if trajectory.strategy == "slip":
        out["tool_slip_axis"] = trajectory.tool_slip_axis
        out["world_slip_axis"] = trajectory.world_slip_axis
    out.update({
        "time_scale": trajectory.time_scale,
        "grip_force_N": trajectory.grip_force_N,
        "metrics": trajectory.metrics,
        "task": {"base": trajectory.base, "interaction": trajectory.interaction,
                 "tool_position_world": trajectory.tool_position_world},
    })
    if not trajectory.feasible:
        out["infeasible"] = trajectory.failures
    return _clean(out)


def write_json(data, path: str) -> None:
    """Write ``data`` as JSON to ``path`` whole or not at all."""
    write_json_atomically(path, data, ExecuteError, indent=None)