"""A trajectory for robots: JSON, CSV, a ROS JointTrajectory, a MoveIt DisplayTrajectory.

All read the trajectory's JSON form (:meth:`execute.trajectory.Trajectory.to_dict`)
and write whole files or nothing (``slipkit.core.files``' atomic writers). The
ROS 2 bag is :mod:`execute.ros_bag`.

- **json**: the contract's trajectory (section 4) with slipkit's additions.
- **csv**: one row per sample: ``t``, then ``q_<joint>``, ``qd_<joint>``,
  ``qdd_<joint>`` per joint (rad, rad/s, rad/s^2), ``grip_force_N``.
- **ros**: exactly one ``trajectory_msgs/msg/JointTrajectory`` as YAML, fields as
  the message defines them (:mod:`execute.ros_messages`), what ``ros2 topic pub
  TOPIC trajectory_msgs/msg/JointTrajectory "$(cat FILE)"`` takes.
- **moveit**: one ``moveit_msgs/msg/DisplayTrajectory`` as YAML (the trajectory and
  the robot state at its start), for RViz's trajectory display
  (``/display_planned_path``).

The format follows the output's extension (``.json``, ``.csv``; ``.yaml`` or
``.yml``: ros, or moveit when asked); a format that the extension contradicts is
refused. Numbers in YAML: positions to 1e-7 rad, speeds to 1e-6 rad/s,
accelerations to 1e-5 rad/s^2 (a 5 s, 100 Hz, 7-joint plan is about 150 KB).
"""

from __future__ import annotations

import io
import json
import os
from dataclasses import dataclass

import numpy as np

from execute.exceptions import ExecuteError
from execute.ros_messages import WORLD_FRAME, display_trajectory, joint_trajectory, plain
from slipkit.core.files import check_output_path, write_json_atomically, write_text_atomically

FORMATS = ("json", "csv", "ros", "moveit")
#: The formats each extension may hold (the first when none is asked for).
EXTENSIONS = {".json": ("json",), ".csv": ("csv",), ".yaml": ("ros", "moveit"),
              ".yml": ("ros", "moveit")}
#: Decimal places in YAML by field (module docstring); other numbers as they are.
_DECIMALS = {"positions": 7, "position": 7, "velocities": 6, "accelerations": 5}


@dataclass(frozen=True)
class RosFrames:
    """What ROS outputs need beyond the trajectory: the arm's base link (``frame_id``)
    and its pose in the world, the URDF's robot name (MoveIt's ``model_id``) and the
    start time, ns since the epoch."""
    base_frame: str
    world_pose_base_frame: dict    # {"position", "quaternion"}
    model_id: str
    stamp_ns: int = 0


def ros_frames(model, data: dict, stamp_ns: int = 0) -> RosFrames:
    """:class:`RosFrames` for ``data`` planned on the Pinocchio ``model``: the base link
    is the first link fixed to the model's root that is not called ``world`` (a UR
    URDF's root link is ``world``, its base ``base_link``)."""
    import pinocchio as pin

    fixed = [f for f in model.frames if f.type == pin.FrameType.BODY and f.parentJoint == 0]
    frame = next((f for f in fixed if f.name != WORLD_FRAME), fixed[0])
    base = data["base_placement"]
    world_T_root = pin.XYZQUATToSE3(np.r_[base["position"], base["quaternion"]])
    world_T_frame = world_T_root * frame.placement
    xyz_quaternion = pin.SE3ToXYZQUAT(world_T_frame)
    pose = {"position": xyz_quaternion[:3].tolist(), "quaternion": xyz_quaternion[3:].tolist()}
    return RosFrames(frame.name, pose, model.name, int(stamp_ns))


def output_format(path: str, fmt: str | None) -> str:
    """The format to write ``path`` in: ``fmt`` when the extension allows it, else
    the extension's; an error when they disagree."""
    extension = os.path.splitext(path)[1].lower()
    allowed = EXTENSIONS.get(extension)
    if fmt is not None and fmt not in FORMATS:
        raise ExecuteError(f"unknown format '{fmt}' (one of {', '.join(FORMATS)})", key="--format")
    if allowed is None:
        return fmt or "json"
    if fmt is not None and fmt not in allowed:
        raise ExecuteError(f"-o {path}: a {extension} file holds {' or '.join(allowed)}, not "
                           f"--format {fmt} (name it .{_extension_of(fmt)}, or leave --format out)",
                           key="--format")
    return fmt or allowed[0]


def _extension_of(fmt: str) -> str:
    return next(ext[1:] for ext, formats in EXTENSIONS.items() if fmt in formats)


def strategy_path(path: str, strategy: str) -> str:
    """``STEM.STRATEGY.EXT`` beside ``path`` (``OUT.STRATEGY`` for a folder-like name)."""
    stem, extension = os.path.splitext(path.rstrip(os.sep))
    return f"{stem}.{strategy}{extension}"


def check_outputs(paths) -> None:
    """Before planning: every file output can be written (its folder exists and it
    is not a folder, device or other special file)."""
    for path in paths:
        check_output_path(path, ExecuteError)


def to_csv(data: dict) -> str:
    t = np.asarray(data["t"], dtype=float)
    q = np.asarray(data["q"], dtype=float)
    columns = [_column(data, key, q.shape) for key in ("qd", "qdd")]
    names = data["joint_names"]
    grip = _column(data, "grip_force_N", t.shape)
    header = (["t"] + [f"q_{n}" for n in names] + [f"qd_{n}" for n in names]
              + [f"qdd_{n}" for n in names] + ["grip_force_N"])
    stream = io.StringIO()
    np.savetxt(stream, np.column_stack([t, q, *columns, grip]), delimiter=",",
               header=",".join(map(_csv_field, header)), comments="", fmt="%.9g")
    return stream.getvalue()


def _column(data: dict, key: str, shape) -> np.ndarray:
    value = data.get(key)
    if value is None:
        return np.zeros(shape)
    array = np.asarray(value, dtype=float)
    if array.shape != shape:
        raise ExecuteError(f"trajectory key '{key}' has shape {array.shape}, expected {shape}")
    return array


def _number(value, decimals: int | None) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    text = f"{value:.{decimals}f}".rstrip("0") if decimals is not None else repr(float(value))
    text = "0.0" if text in ("-0.", "0.", "-0") else text
    return text + "0" if text.endswith(".") else text


def _flow(value, key: str | None = None) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_flow(v, k)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_flow(v, key) for v in value) + "]"
    if isinstance(value, str):
        return json.dumps(value)
    return _number(value, _DECIMALS.get(key))


def _csv_field(name: str) -> str:
    """A header field as RFC 4180 quotes it: a joint name with ``,``, ``"`` or a line
    break inside double quotes (``"`` doubled), others as they are."""
    return '"' + name.replace('"', '""') + '"' if any(c in name for c in ',"\r\n') else name


def _has_records(value) -> bool:
    """Whether ``value`` holds a list of mappings (written as a block sequence)."""
    if isinstance(value, dict):
        return any(_has_records(v) for v in value.values())
    if isinstance(value, list):
        return any(isinstance(v, dict) or _has_records(v) for v in value)
    return False


def to_yaml(document: dict, indent: str = "") -> str:
    """``document`` (plain types) as YAML: mappings in block style down to the
    first level without lists of mappings, which goes on one line (a point per line)."""
    lines = []
    for key, value in document.items():
        if isinstance(value, dict) and _has_records(value):
            lines.append(f"{indent}{key}:\n{to_yaml(value, indent + '  ')}")
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            lines.append(f"{indent}{key}:")
            for item in value:
                if _has_records(item):
                    lines.append(f"{indent}- " + to_yaml(item, indent + "  ").lstrip())
                else:
                    lines.append(f"{indent}- {_flow(item)}")
        else:
            lines.append(f"{indent}{key}: {_flow(value, key)}")
    return "\n".join(lines)


def _comment(data: dict, message: str) -> str:
    state = "feasible" if data.get("feasible") else "INFEASIBLE"
    # json.dumps: a robot name with a line break or '#' stays inside the comment line.
    return f"# slipkit plan: {message}, {json.dumps(data['robot'])} {data['strategy']}, {state}\n"


def to_ros_yaml(data: dict, frames: RosFrames) -> str:
    """One ``trajectory_msgs/msg/JointTrajectory`` as YAML (a comment line, then the message)."""
    message = joint_trajectory(data, frames.stamp_ns, frames.base_frame)
    return _comment(data, "trajectory_msgs/msg/JointTrajectory") + to_yaml(plain(message)) + "\n"


def to_moveit_yaml(data: dict, frames: RosFrames) -> str:
    """One ``moveit_msgs/msg/DisplayTrajectory`` as YAML."""
    message = display_trajectory(data, frames.stamp_ns, frames.base_frame, frames.model_id)
    return _comment(data, "moveit_msgs/msg/DisplayTrajectory") + to_yaml(plain(message)) + "\n"


def write(data: dict, path: str, fmt: str, frames: RosFrames | None = None) -> None:
    """Write ``data`` to ``path`` as ``fmt`` (one of :data:`FORMATS`), whole or not at all."""
    if fmt == "json":
        write_json_atomically(path, data, ExecuteError, indent=None)
    elif fmt == "csv":
        write_text_atomically(path, to_csv(data), ExecuteError)
    elif fmt in ("ros", "moveit"):
        if frames is None:
            raise ExecuteError(f"--format {fmt} needs the arm's base frame and model name")
        text = to_ros_yaml(data, frames) if fmt == "ros" else to_moveit_yaml(data, frames)
        write_text_atomically(path, text, ExecuteError)
    else:
        raise ExecuteError(f"unknown format '{fmt}' (one of {', '.join(FORMATS)})")
