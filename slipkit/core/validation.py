"""The one check of result and trajectory dictionaries, with one set of messages.

A recognition result (contract §3) and a joint trajectory (contract §4) reach
the planner and the viewer as JSON. Everything that reads one calls
:func:`check_result` or :func:`check_trajectory` here first, so a bad file
gets the same one-line message wherever it is read:
``SOURCE: key 'parameters.axis': expected 3 finite numbers, got [1, 0]``.

Each check raises :class:`~slipkit.core.errors.ValidationError` with ``file``
(the source) and ``key`` (dotted path) set.
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, NoReturn

import numpy as np

from slipkit.core.errors import SlipkitError, ValidationError
from slipkit.core.vocabulary import BASES, INTERACTIONS, STRATEGIES

#: The parameters each base needs (contract §3).
PARAMETER_KEYS = {
    "axial": ("axis", "center", "radius"),
    "prismatic": ("direction", "origin"),
    "planar": ("normal", "origin"),
}

#: Axis-like parameters: unit vectors whose sign carries no meaning.
AXIS_KEYS = ("axis", "direction", "normal", "slip_axis", "zero_direction")

#: The keys a trajectory must have (contract §4).
TRAJECTORY_KEYS = ("robot", "urdf", "strategy", "joint_names", "t", "q", "base_placement", "tool",
                   "feasible")

#: Shortest vector that still has a direction.
MIN_NORM = 1e-9

#: How far from unit length an axis-like vector, and from 0 the cosine between
#: vectors that must be perpendicular, may be: a direction typed by hand to
#: three decimals passes, two directions 0.06 degrees off perpendicular pass.
UNIT_TOLERANCE = 1e-3

#: Largest coordinate (m) and radius a result may hold: a task a kilometre
#: away is a unit mistake (mm for m), not a task.
MAX_COORDINATE_M = 1e3

#: Most samples a result's demonstration, or a trajectory, may hold (an hour at 1 kHz).
MAX_SAMPLES = 3_600_000


def read_json(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The JSON object in the file ``path``; a one-line error (file named) otherwise."""
    path = str(path)
    try:
        with open(path, encoding="utf-8") as stream:
            document = json.load(stream)
    except FileNotFoundError:
        raise SlipkitError(f"{path}: no such file", file=path) from None
    except IsADirectoryError:
        raise SlipkitError(f"{path}: is a folder, not a JSON file", file=path) from None
    except (OSError, UnicodeDecodeError) as error:
        raise SlipkitError(f"{path}: cannot read: {error}", file=path) from None
    except json.JSONDecodeError as error:
        raise SlipkitError(f"{path}: not JSON: {error.msg} (line {error.lineno})", file=path) from None
    except RecursionError:
        raise SlipkitError(f"{path}: not usable JSON: nested too deeply", file=path) from None
    if not isinstance(document, dict):
        raise SlipkitError(f"{path}: expected a JSON object, got {type(document).__name__}", file=path)
    return document


def _fail(source: str, key: str, message: str) -> NoReturn:
    raise ValidationError(f"{source}: key '{key}': {message}", file=source, key=key)


def field(document: Any, key: str | int, source: str, label: str | None = None) -> Any:
    """``document[key]``; ``label`` is the dotted name used in messages."""
    label = label or str(key)
    if not isinstance(document, dict) or key not in document:
        raise ValidationError(f"{source}: key '{label}' is missing", file=source, key=label)
    return document[key]


def vector(document: Any, key: str | int, source: str, size: int = 3, label: str | None = None,
           unit_length: bool = False) -> np.ndarray:
    """``document[key]`` as a finite float vector of ``size`` (normalised if ``unit_length``)."""
    label = label or str(key)
    value = field(document, key, source, label)
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        _fail(source, label, f"expected {size} finite numbers, got {value!r}")
    if array.shape != (size,) or not np.all(np.isfinite(array)):
        _fail(source, label, f"expected {size} finite numbers, got {value!r}")
    if unit_length:
        norm = float(np.linalg.norm(array))
        if norm < MIN_NORM:
            _fail(source, label, "is a zero vector")
        if abs(norm - 1.0) > UNIT_TOLERANCE:
            _fail(source, label, f"expected a unit vector, got length {norm:.6g}")
        array = array / norm
    elif size == 3 and not np.all(np.abs(array) <= MAX_COORDINATE_M):
        _fail(source, label, f"coordinates beyond {MAX_COORDINATE_M:g} m: {value!r}")
    return array


def number(document: Any, key: str, source: str, label: str | None = None, positive: bool = False) -> float:
    """``document[key]`` as a finite float (``positive``: and > 0)."""
    label = label or key
    value = field(document, key, source, label)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        _fail(source, label, f"expected a finite number, got {value!r}")
    if positive and not value > 0:
        _fail(source, label, f"must be positive, got {value!r}")
    return float(value)


def _perpendicular(first: np.ndarray, second: np.ndarray, source: str, label: str, other: str) -> None:
    cosine = float(first @ second)
    if abs(cosine) > UNIT_TOLERANCE:
        _fail(source, label, f"is not perpendicular to '{other}' (angle {np.degrees(np.arccos(np.clip(cosine, -1, 1))):.3f}"
              " deg)")


def check_result(result: dict[str, Any], source: str) -> dict[str, Any]:
    """Check a recognition result (contract §3 and the extras the planner and viewer read).

    Returns ``result`` unchanged. Checked: ``base``, ``interaction``, the
    base's parameters (finite, axis-like ones non-zero, ``radius`` positive),
    ``slip_axis`` when the interaction is slip, ``zero_direction`` and
    ``plane_axes`` when present, and ``demonstration`` when present.
    """
    if not isinstance(result, dict):
        raise ValidationError(f"{source}: expected a JSON object", file=source)
    base = field(result, "base", source)
    if base not in BASES:
        _fail(source, "base", f"expected one of {', '.join(BASES)}, got {base!r}")
    interaction = result.get("interaction")
    if interaction is not None and interaction not in INTERACTIONS:
        _fail(source, "interaction", f"expected one of {', '.join(INTERACTIONS)} or null, got {interaction!r}")
    parameters = field(result, "parameters", source)
    if not isinstance(parameters, dict):
        _fail(source, "parameters", "expected an object")
    for key in PARAMETER_KEYS[base]:
        label = f"parameters.{key}"
        if key == "radius":
            if number(parameters, key, source, label, positive=True) > MAX_COORDINATE_M:
                _fail(source, label, f"beyond {MAX_COORDINATE_M:g} m: {parameters[key]!r}")
        else:
            vector(parameters, key, source, label=label, unit_length=key in AXIS_KEYS)
    if interaction == "slip" or "slip_axis" in parameters:
        vector(parameters, "slip_axis", source, label="parameters.slip_axis", unit_length=True)
    if base == "axial" and "zero_direction" in parameters:
        axis = vector(parameters, "axis", source, unit_length=True)
        e0 = vector(parameters, "zero_direction", source, label="parameters.zero_direction", unit_length=True)
        _perpendicular(e0, axis, source, "parameters.zero_direction", "parameters.axis")
    if base == "planar" and "plane_axes" in parameters:
        _check_plane_axes(parameters, source)
    if "demonstration" in result:
        check_demonstration(result, base, source)
    return result


def _check_plane_axes(parameters: dict[str, Any], source: str) -> None:
    """``plane_axes``: two unit vectors, perpendicular to each other and to ``normal``."""
    value = parameters["plane_axes"]
    if not isinstance(value, list) or len(value) != 2:
        _fail(source, "parameters.plane_axes", f"expected two 3-vectors, got {value!r}")
    normal = vector(parameters, "normal", source, label="parameters.normal", unit_length=True)
    rows = dict(enumerate(value))
    axes = [vector(rows, k, source, label=f"parameters.plane_axes[{k}]", unit_length=True) for k in (0, 1)]
    _perpendicular(axes[0], axes[1], source, "parameters.plane_axes[0]", "parameters.plane_axes[1]")
    for k in (0, 1):
        _perpendicular(axes[k], normal, source, f"parameters.plane_axes[{k}]", "parameters.normal")


def _numbers(value: Any, source: str, label: str) -> np.ndarray:
    """``value`` (nested lists of JSON numbers) as a float array; strings and
    booleans are not numbers here, though numpy would convert them."""
    try:
        array = np.asarray(value)
    except (ValueError, RecursionError):  # ragged rows, or nested too deeply
        _fail(source, label, "expected rows of numbers")
    if array.dtype.kind not in "fiu":
        _fail(source, label, "expected numbers")
    return array.astype(float)


def check_demonstration(result: dict[str, Any], base: str, source: str) -> tuple[np.ndarray, np.ndarray]:
    """``(t, coordinate)`` of the result's ``demonstration``: t (N,) s, strictly
    increasing; coordinate (N,) rad or m, or (N, 2) m for planar."""
    demonstration = field(result, "demonstration", source)
    t = _numbers(field(demonstration, "t", source, "demonstration.t"), source, "demonstration.t")
    coordinate = _numbers(field(demonstration, "coordinate", source, "demonstration.coordinate"), source,
                          "demonstration.coordinate")
    if len(t) > MAX_SAMPLES:
        _fail(source, "demonstration.t", f"{len(t)} samples, more than the {MAX_SAMPLES} allowed")
    shape = (len(t), 2) if base == "planar" else (len(t),)
    if t.ndim != 1 or len(t) < 2 or coordinate.shape != shape:
        _fail(source, "demonstration.coordinate",
              f"does not match 'demonstration.t' ({coordinate.shape} vs {t.shape[:1]} times)")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(coordinate))):
        _fail(source, "demonstration", "has non-finite values")
    if np.any(np.diff(t) <= 0):
        _fail(source, "demonstration.t", "is not strictly increasing")
    return t, coordinate


def check_trajectory(trajectory: dict[str, Any], source: str) -> dict[str, Any]:
    """Check a joint trajectory (contract §4, and ``grip_force_N`` when present).

    Returns ``trajectory`` unchanged.
    """
    if not isinstance(trajectory, dict):
        raise ValidationError(f"{source}: expected a JSON object", file=source)
    for key in TRAJECTORY_KEYS:
        field(trajectory, key, source)
    for key in ("robot", "urdf"):
        if not isinstance(trajectory[key], str) or not trajectory[key].strip():
            _fail(source, key, f"expected a name, got {trajectory[key]!r}")
    if trajectory["strategy"] not in STRATEGIES:
        _fail(source, "strategy", f"expected one of {', '.join(STRATEGIES)}, got {trajectory['strategy']!r}")
    names = trajectory["joint_names"]
    if not isinstance(names, list) or not names or not all(isinstance(name, str) for name in names):
        _fail(source, "joint_names", "expected a list of joint names")
    t = _numbers(trajectory["t"], source, "t")
    q = _numbers(trajectory["q"], source, "q")
    if t.ndim != 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        _fail(source, "t", "expected strictly increasing finite times")
    if not 2 <= len(t) <= MAX_SAMPLES:
        _fail(source, "t", f"expected 2 to {MAX_SAMPLES} samples, got {len(t)}")
    if q.shape != (len(t), len(names)) or not np.all(np.isfinite(q)):
        _fail(source, "q", f"expected {len(t)} rows of {len(names)} finite numbers")
    grip = trajectory.get("grip_force_N")
    if grip is not None:
        try:
            grip = np.asarray(grip, dtype=float)
        except (TypeError, ValueError):
            grip = None
        if grip is None or grip.shape != t.shape or not np.all(np.isfinite(grip)):
            _fail(source, "grip_force_N", f"expected {len(t)} finite numbers")
    placement = field(trajectory, "base_placement", source)
    vector(placement, "position", source, label="base_placement.position")
    vector(placement, "quaternion", source, size=4, label="base_placement.quaternion", unit_length=True)
    tool = trajectory["tool"]
    if not isinstance(tool, dict) or not isinstance(tool.get("frame"), str):
        _fail(source, "tool.frame", "expected a frame name")
    vector(tool, "position", source, label="tool.position")
    vector(tool, "quaternion", source, size=4, label="tool.quaternion", unit_length=True)
    if not isinstance(trajectory["feasible"], bool):
        _fail(source, "feasible", f"expected true or false, got {trajectory['feasible']!r}")
    return trajectory
