"""A planned joint trajectory and its JSON form (contract section 4, plus extras).

Extras beyond the contract: ``qd`` and ``qdd`` (joint velocities, rad/s, and
accelerations, rad/s^2, one row per time: the timing of :mod:`execute.timing`),
``limits`` (the position, velocity, acceleration and jerk limits and the
grip-force range it was timed and checked with, and their source),
``grip_force_N`` (one per time sample, N),
``time_scale`` (>= 1: how much slower than the demonstration), ``metrics``,
``task`` (``tool_position_world``: the path the tool point must follow, and
the constraint), ``world_slip_axis`` (slip), and ``infeasible`` (a list of :class:`Failure`
dicts ``{"sample", "t", "where", "why"}``, first failure first) when
``feasible`` is false.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from execute.exceptions import ExecuteError
from slipkit.core.files import json_ready, write_json_atomically
from slipkit.core.validation import check_trajectory


@dataclass(frozen=True)
class Failure:
    """Why a plan cannot be followed, and where along the path.

    Attributes:
        sample: index of the first sample that fails.
        t: its time in the trajectory, s.
        where: the sample's place along the path, in words (angle, travel or (u, v)).
        why: the cause in one line (reach, a named joint's limit, a collision pair, ...).
        position_error_mm, orientation_error_deg: the tracking errors there, when
            the cause is a missed tolerance.
    """

    sample: int
    t: float
    where: str
    why: str
    position_error_mm: float | None = None
    orientation_error_deg: float | None = None

    def to_dict(self) -> dict:
        """JSON form: ``{"sample", "t", "where", "why"}`` plus the errors when known."""
        return {key: value for key, value in asdict(self).items() if value is not None}

    @classmethod
    def from_dict(cls, data: dict) -> "Failure":
        return cls(**{key: data[key] for key in data if key in cls.__dataclass_fields__})


@dataclass
class Trajectory:
    """A planned joint trajectory (contract §4) and what the planner learned about it.

    Frames: ``world_T_base`` places the model's root frame in the world
    (the recording's frame); ``frame_T_tool`` is the grasp point in the model
    frame ``tool_frame``; ``tool_slip_axis`` is in the tool frame,
    ``world_slip_axis`` and ``tool_position_world`` in the world.
    """

    robot: str
    urdf: str
    strategy: str
    joint_names: list
    t: np.ndarray                  # (N,) s
    q: np.ndarray                  # (N, n) rad (m for prismatic joints)
    world_T_base: object           # pin.SE3: the model's root frame in the world
    tool_frame: str
    frame_T_tool: object           # pin.SE3: the grasp point in tool_frame
    tool_slip_axis: np.ndarray | None  # (3,) in the tool frame (slip only)
    world_slip_axis: np.ndarray | None  # (3,) world (slip only)
    feasible: bool
    failures: list                 # [Failure], first failure first; empty when feasible
    time_scale: float
    grip_force_N: np.ndarray       # (N,)
    metrics: dict
    tool_position_world: np.ndarray  # (N, 3) the path the tool point must follow
    base: str
    interaction: str | None
    qd: np.ndarray | None = None   # (N, n) rad/s
    qdd: np.ndarray | None = None  # (N, n) rad/s^2
    limits: dict | None = None     # the limits it was timed and checked with
    gripper: dict | None = None    # a stand-in for a gripper the URDF lacks (execute.environment_check)

    @property
    def infeasible_reason(self) -> str | None:
        """The first failure in one line, or None when feasible."""
        if not self.failures:
            return None
        first = self.failures[0]
        return f"{first.why} at {first.where}"

    def to_dict(self) -> dict:
        """The trajectory as contract §4 JSON (a dict of plain types), with the extras above."""
        out = {
            "robot": self.robot,
            "urdf": self.urdf,
            "strategy": self.strategy,
            "joint_names": list(self.joint_names),
            "t": self.t,
            "q": self.q,
            "base_placement": _pose(self.world_T_base),
            "tool": {"frame": self.tool_frame, **_pose(self.frame_T_tool)},
            "feasible": bool(self.feasible),
        }
        if self.qd is not None:
            out["qd"], out["qdd"] = self.qd, self.qdd
        if self.limits is not None:
            out["limits"] = self.limits
        if self.gripper is not None:
            out["gripper"] = self.gripper
        if self.strategy == "slip":
            out["tool_slip_axis"] = self.tool_slip_axis
            out["world_slip_axis"] = self.world_slip_axis
        out.update({
            "time_scale": self.time_scale,
            "grip_force_N": self.grip_force_N,
            "metrics": self.metrics,
            "task": {"base": self.base, "interaction": self.interaction,
                     "tool_position_world": self.tool_position_world},
        })
        if not self.feasible:
            out["infeasible"] = [failure.to_dict() for failure in self.failures]
        return json_ready(out)

    @classmethod
    def from_dict(cls, data: dict, source: str = "trajectory") -> "Trajectory":
        """A trajectory from its JSON form (checked by :func:`slipkit.core.validation.check_trajectory`)."""
        check_trajectory(data, source)
        task = data.get("task") or {}
        slip = data["strategy"] == "slip"
        t = np.asarray(data["t"], float)
        return cls(
            robot=data["robot"], urdf=data["urdf"], strategy=data["strategy"],
            joint_names=list(data["joint_names"]), t=t, q=np.asarray(data["q"], float),
            world_T_base=_se3(data["base_placement"]), tool_frame=data["tool"]["frame"],
            frame_T_tool=_se3(data["tool"]),
            tool_slip_axis=np.asarray(data["tool_slip_axis"], float) if slip else None,
            world_slip_axis=np.asarray(data["world_slip_axis"], float) if slip else None,
            feasible=data["feasible"],
            failures=[Failure.from_dict(f) for f in data.get("infeasible", [])],
            time_scale=float(data.get("time_scale", 1.0)),
            grip_force_N=np.asarray(data.get("grip_force_N", np.zeros(len(t))), float),
            metrics=dict(data.get("metrics", {})),
            tool_position_world=np.asarray(task.get("tool_position_world", np.zeros((0, 3))), float),
            base=task.get("base"), interaction=task.get("interaction"),
            qd=np.asarray(data["qd"], float) if "qd" in data else None,
            qdd=np.asarray(data["qdd"], float) if "qdd" in data else None,
            limits=data.get("limits"), gripper=data.get("gripper"))

    def write(self, path) -> None:
        """Write :meth:`to_dict` as JSON to ``path``, whole or not at all."""
        write_json_atomically(path, self.to_dict(), ExecuteError, indent=None)


def _quaternion(rotation) -> list[float]:
    from scipy.spatial.transform import Rotation

    return [float(v) for v in Rotation.from_matrix(np.asarray(rotation)).as_quat()]


def _pose(se3) -> dict:
    return {"position": [float(v) for v in se3.translation], "quaternion": _quaternion(se3.rotation)}


def _se3(pose: dict):
    import pinocchio as pin
    from scipy.spatial.transform import Rotation

    rotation = Rotation.from_quat(np.asarray(pose["quaternion"], float)).as_matrix()
    return pin.SE3(rotation, np.asarray(pose["position"], float))
