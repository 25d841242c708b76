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


def read_json(path) -> dict:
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


def _fail(source: str, key: str, message: str):
    raise ValidationError(f"{source}: key '{key}': {message}", file=source, key=key)


def field(document, key: str, source: str, label: str | None = None):
    """``document[key]``; ``label`` is the dotted name used in messages."""
    label = label or key
    if not isinstance(document, dict) or key not in document:
        raise ValidationError(f"{source}: key '{label}' is missing", file=source, key=label)
    return document[key]


def vector(document, key: str, source: str, size: int = 3, label: str | None = None,
           unit_length: bool = False) -> np.ndarray:
    """``document[key]`` as a finite float vector of ``size`` (normalised if ``unit_length``)."""
    label = label or key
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
        array = array / norm
    return array


def number(document, key: str, source: str, label: str | None = None, positive: bool = False) -> float:
    """``document[key]`` as a finite float (``positive``: and > 0)."""
    label = label or key
    value = field(document, key, source, label)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        _fail(source, label, f"expected a finite number, got {value!r}")
    if positive and not value > 0:
        _fail(source, label, f"must be positive, got {value!r}")
    return float(value)


def check_result(result: dict, source: str) -> dict:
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
            number(parameters, key, source, label, positive=True)
        else:
            vector(parameters, key, source, label=label, unit_length=key in AXIS_KEYS)
    if interaction == "slip" or "slip_axis" in parameters:
        vector(parameters, "slip_axis", source, label="parameters.slip_axis", unit_length=True)
    if base == "axial" and "zero_direction" in parameters:
        axis = vector(parameters, "axis", source, unit_length=True)
        e0 = vector(parameters, "zero_direction", source, label="parameters.zero_direction", unit_length=True)
        if np.linalg.norm(e0 - axis * (e0 @ axis)) < 1e-6:
            _fail(source, "parameters.zero_direction", "is parallel to 'parameters.axis'")
    if base == "planar" and "plane_axes" in parameters:
        axes = np.asarray(parameters["plane_axes"], dtype=float) \
            if isinstance(parameters["plane_axes"], list) else None
        if axes is None or axes.shape != (2, 3) or not np.all(np.isfinite(axes)):
            _fail(source, "parameters.plane_axes", "expected two 3-vectors")
    if "demonstration" in result:
        check_demonstration(result, base, source)
    return result


def check_demonstration(result: dict, base: str, source: str) -> tuple[np.ndarray, np.ndarray]:
    """``(t, coordinate)`` of the result's ``demonstration``: t (N,) s, strictly
    increasing; coordinate (N,) rad or m, or (N, 2) m for planar."""
    demonstration = field(result, "demonstration", source)
    try:
        t = np.asarray(field(demonstration, "t", source, "demonstration.t"), dtype=float)
        coordinate = np.asarray(field(demonstration, "coordinate", source, "demonstration.coordinate"),
                                dtype=float)
    except (TypeError, ValueError):
        _fail(source, "demonstration", "expected numbers in 't' and 'coordinate'")
    shape = (len(t), 2) if base == "planar" else (len(t),)
    if t.ndim != 1 or len(t) < 2 or coordinate.shape != shape:
        _fail(source, "demonstration.coordinate",
              f"does not match 'demonstration.t' ({coordinate.shape} vs {t.shape[:1]} times)")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(coordinate))):
        _fail(source, "demonstration", "has non-finite values")
    if np.any(np.diff(t) <= 0):
        _fail(source, "demonstration.t", "is not strictly increasing")
    return t, coordinate


def check_trajectory(trajectory: dict, source: str) -> dict:
    """Check a joint trajectory (contract §4, and ``grip_force_N`` when present).

    Returns ``trajectory`` unchanged.
    """
    if not isinstance(trajectory, dict):
        raise ValidationError(f"{source}: expected a JSON object", file=source)
    for key in TRAJECTORY_KEYS:
        field(trajectory, key, source)
    if trajectory["strategy"] not in STRATEGIES:
        _fail(source, "strategy", f"expected one of {', '.join(STRATEGIES)}, got {trajectory['strategy']!r}")
    names = trajectory["joint_names"]
    if not isinstance(names, list) or not names or not all(isinstance(name, str) for name in names):
        _fail(source, "joint_names", "expected a list of joint names")
    try:
        t = np.asarray(trajectory["t"], dtype=float)
        q = np.asarray(trajectory["q"], dtype=float)
    except (TypeError, ValueError):
        _fail(source, "q", "expected rows of numbers in 't' and 'q'")
    if t.ndim != 1 or len(t) < 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        _fail(source, "t", "expected strictly increasing finite times")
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
