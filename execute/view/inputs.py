"""The viewer's inputs: a recognition result and joint trajectories, checked.

The viewer reads only what it draws: contract sections 3 and 4 plus the
extras of ``docs/architecture.md`` (``zero_direction``, ``plane_axes``,
``demonstration``, ``grip_force_N``). Each check raises
:class:`execute.exceptions.ExecuteError` with one line naming the file and key.
"""

from __future__ import annotations

import json
import math

import numpy as np

from execute.exceptions import ExecuteError

BASES = ("axial", "prismatic", "planar")
PARAMETER_KEYS = {
    "axial": ("axis", "center", "radius"),
    "prismatic": ("direction", "origin"),
    "planar": ("normal", "origin"),
}
TRAJECTORY_KEYS = ("robot", "urdf", "strategy", "joint_names", "t", "q", "base_placement", "tool")


def read_json(path: str) -> dict:
    """A JSON object from ``path``."""
    try:
        with open(path, encoding="utf-8") as stream:
            document = json.load(stream)
    except FileNotFoundError:
        raise ExecuteError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise ExecuteError(f"{path}: cannot read: {error}") from None
    except json.JSONDecodeError as error:
        raise ExecuteError(f"{path}: not JSON: {error.msg} (line {error.lineno})") from None
    if not isinstance(document, dict):
        raise ExecuteError(f"{path}: expected a JSON object, got {type(document).__name__}")
    return document


def vector(document: dict, key: str, source: str, size: int = 3, label: str | None = None,
           unit_length: bool = False) -> np.ndarray:
    """``document[key]`` as a finite float vector of ``size`` (normalised if ``unit_length``)."""
    label = label or key
    if key not in document:
        raise ExecuteError(f"{source}: missing key '{label}'")
    try:
        value = np.asarray(document[key], dtype=float)
    except (TypeError, ValueError):
        raise ExecuteError(f"{source}: key '{label}': expected {size} numbers") from None
    if value.shape != (size,) or not np.all(np.isfinite(value)):
        raise ExecuteError(f"{source}: key '{label}': expected {size} finite numbers, got {document[key]!r}")
    if unit_length:
        norm = float(np.linalg.norm(value))
        if norm < 1e-9:
            raise ExecuteError(f"{source}: key '{label}': zero vector")
        value = value / norm
    return value


def number(document: dict, key: str, source: str, label: str | None = None) -> float:
    label = label or key
    value = document.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ExecuteError(f"{source}: key '{label}': expected a finite number, got {value!r}")
    return float(value)


def check_result(result: dict, source: str) -> dict:
    """Check a recognition result (contract section 3) for what the viewer draws."""
    base = result.get("base")
    if base not in BASES:
        raise ExecuteError(f"{source}: key 'base': expected one of {', '.join(BASES)}, got {base!r}")
    parameters = result.get("parameters")
    if not isinstance(parameters, dict):
        raise ExecuteError(f"{source}: missing key 'parameters'")
    for key in PARAMETER_KEYS[base]:
        label = f"parameters.{key}"
        if key == "radius":
            if number(parameters, key, source, label) <= 0:
                raise ExecuteError(f"{source}: key '{label}': must be positive")
        else:
            vector(parameters, key, source, label=label, unit_length=key in ("axis", "direction", "normal"))
    if result.get("interaction") == "slip":
        vector(parameters, "slip_axis", source, label="parameters.slip_axis", unit_length=True)
    return result


def check_trajectory(trajectory: dict, source: str) -> dict:
    """Check a joint trajectory (contract section 4) for what the viewer draws."""
    for key in TRAJECTORY_KEYS:
        if key not in trajectory:
            raise ExecuteError(f"{source}: missing key '{key}'")
    names = trajectory["joint_names"]
    if not isinstance(names, list) or not all(isinstance(name, str) for name in names) or not names:
        raise ExecuteError(f"{source}: key 'joint_names': expected a list of joint names")
    try:
        t = np.asarray(trajectory["t"], dtype=float)
        q = np.asarray(trajectory["q"], dtype=float)
    except (TypeError, ValueError):
        raise ExecuteError(f"{source}: keys 't', 'q': expected numbers") from None
    if t.ndim != 1 or len(t) < 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise ExecuteError(f"{source}: key 't': expected strictly increasing finite times")
    if q.shape != (len(t), len(names)) or not np.all(np.isfinite(q)):
        raise ExecuteError(f"{source}: key 'q': expected {len(t)} rows of {len(names)} finite numbers")
    grip = trajectory.get("grip_force_N")
    if grip is not None:
        grip = np.asarray(grip, dtype=float)
        if grip.shape != t.shape or not np.all(np.isfinite(grip)):
            raise ExecuteError(f"{source}: key 'grip_force_N': expected {len(t)} finite numbers")
    placement = trajectory["base_placement"]
    if not isinstance(placement, dict):
        raise ExecuteError(f"{source}: key 'base_placement': expected an object")
    vector(placement, "position", source, label="base_placement.position")
    vector(placement, "quaternion", source, size=4, label="base_placement.quaternion", unit_length=True)
    tool = trajectory["tool"]
    if not isinstance(tool, dict) or not isinstance(tool.get("frame"), str):
        raise ExecuteError(f"{source}: key 'tool.frame': expected a frame name")
    vector(tool, "position", source, label="tool.position")
    vector(tool, "quaternion", source, size=4, label="tool.quaternion", unit_length=True)
    return trajectory
