"""Tong geometry: where the grasp point and the two pad sensors sit on the tongs.

This is contract §2. Frames:

- tong frame: the frame whose pose the recording's ``x, y, z, qx, qy, qz, qw``
  columns give in the world frame;
- sensor frame of each pad: the frame its force-torque sensor reports in, placed in
  the tong frame by ``position`` (m) and ``quaternion`` (tong_q_sensor,
  ``[qx, qy, qz, qw]``).

``grip_axis`` and ``friction_axis`` are unit vectors in the pad's own sensor frame.
The two grip axes point the same way in the tong frame, and so do the two friction
axes, so that internal forces (squeeze, friction couple) read with opposite signs on
the two pads and the net external force with the same sign (paper eq. kinetic1).
"""

from __future__ import annotations

import json
import math
import numbers
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from recognize.exceptions import RecognizeError
from slipkit.core import inputs
from slipkit.core.inputs import MAX_DATA_BYTES, MAX_SMALL_BYTES
from slipkit.core.rotations import matrices_from_quaternions, unit
from slipkit.core.vocabulary import DEFAULT_TONGS_JSON

#: Largest magnitude accepted for any number (m, N, N·m, s); keeps every product finite.
MAX_ABS_VALUE = 1e12

#: Smallest cosine between the two pads' grip (or friction) axes in the tong frame:
#: they must point the same way within 45 degrees.
MIN_AXES_ALIGNMENT_COS = math.cos(math.radians(45.0))

#: Largest |cos| between a pad's grip and friction axes: they must be at least
#: 45 degrees apart, or eq. kinetic1 cannot tell grip from friction.
MAX_GRIP_FRICTION_COS = math.cos(math.radians(45.0))

#: A quaternion or axis shorter than this is "zero length".
MIN_NORM = 1e-9


def _vector(values, length: int) -> np.ndarray:
    # A fresh copy, left writeable: scipy's Rotation.apply refuses read-only arrays.
    vector = np.array(values, dtype=float).reshape(-1)
    if vector.shape != (length,):
        raise ValueError(f"expected {length} numbers, got shape {vector.shape}")
    return vector


@dataclass(frozen=True, eq=False)
class PadGeometry:
    """One pad's force-torque sensor on the tongs.

    Attributes:
        position: (3,) sensor origin in the tong frame, m.
        quaternion: (4,) tong_q_sensor ``[qx, qy, qz, qw]``, unit.
        grip_axis: (3,) unit grip (normal) direction in the sensor frame.
        friction_axis: (3,) unit friction direction in the sensor frame.
    """

    position: np.ndarray
    quaternion: np.ndarray
    grip_axis: np.ndarray
    friction_axis: np.ndarray

    def __post_init__(self):
        # Normalised here so that hand-built geometries obey the same invariants.
        object.__setattr__(self, "position", _vector(self.position, 3))
        object.__setattr__(self, "quaternion", _vector(unit(self.quaternion), 4))
        object.__setattr__(self, "grip_axis", _vector(unit(self.grip_axis), 3))
        object.__setattr__(
            self, "friction_axis", _vector(unit(self.friction_axis), 3)
        )

    @property
    def tong_R_sensor(self) -> np.ndarray:
        """(3, 3) rotation from the sensor frame to the tong frame."""
        return matrices_from_quaternions(self.quaternion)

    def __eq__(self, other) -> bool:
        if not isinstance(other, PadGeometry):
            return NotImplemented
        return all(
            np.array_equal(getattr(self, name), getattr(other, name))
            for name in ("position", "quaternion", "grip_axis", "friction_axis")
        )

    __hash__ = None


@dataclass(frozen=True, eq=False)
class TongGeometry:
    """Grasp point and the two pad sensors, all in the tong frame (contract §2).

    Attributes:
        grasp_point: (3,) the point held between the pads, tong frame, m.
        left: the left pad's sensor.
        right: the right pad's sensor.
    """

    grasp_point: np.ndarray
    left: PadGeometry
    right: PadGeometry

    def __post_init__(self):
        object.__setattr__(self, "grasp_point", _vector(self.grasp_point, 3))

    def __eq__(self, other) -> bool:
        if not isinstance(other, TongGeometry):
            return NotImplemented
        return (
            np.array_equal(self.grasp_point, other.grasp_point)
            and self.left == other.left
            and self.right == other.right
        )

    __hash__ = None


#: The built-in geometry (the example of contract §2): grasp point 0.20 m along the
#: tong x axis, pads 0.025 m either side of it in y, the right sensor turned 180
#: degrees about x so that both grip axes point along tong +y.
DEFAULT_TONGS = TongGeometry(
    grasp_point=DEFAULT_TONGS_JSON["grasp_point"],
    left=PadGeometry(**DEFAULT_TONGS_JSON["left"]),
    right=PadGeometry(**DEFAULT_TONGS_JSON["right"]),
)


def geometry_to_dict(geometry: TongGeometry) -> dict:
    """The contract §2 JSON object of a geometry (plain lists of floats)."""

    def pad(sensor: PadGeometry) -> dict:
        return {
            "position": sensor.position.tolist(),
            "quaternion": sensor.quaternion.tolist(),
            "grip_axis": sensor.grip_axis.tolist(),
            "friction_axis": sensor.friction_axis.tolist(),
        }

    return {
        "grasp_point": geometry.grasp_point.tolist(),
        "left": pad(geometry.left),
        "right": pad(geometry.right),
    }


def display_name(path) -> str:
    """A file name fit for a one-line message (control characters escaped)."""
    name = os.fsdecode(os.fspath(path)) if isinstance(path, (str, bytes, os.PathLike)) else str(path)
    return name if name.isprintable() else repr(name)[1:-1]


def _numbers(data: dict, key: str, length: int, name: str, prefix: str = "") -> np.ndarray:
    full_key = prefix + key
    if key not in data:
        raise RecognizeError(f"{name}: missing key '{full_key}'", file=name, key=full_key)
    values = data[key]
    if isinstance(values, np.ndarray):
        values = values.tolist()
    ok = (
        isinstance(values, (list, tuple))
        and len(values) == length
        and all(isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_)) for v in values)
    )
    if not ok:
        raise RecognizeError(f"{name}: key '{full_key}': expected {length} numbers", file=name, key=full_key)
    # abs(v) <= bound is False for NaN and inf, and safe for integers too big for a float.
    if not all(abs(v) <= MAX_ABS_VALUE for v in values):
        raise RecognizeError(
            f"{name}: key '{full_key}': expected {length} finite numbers of magnitude at most {MAX_ABS_VALUE:g}",
            file=name
        )
    return np.array(values, dtype=float)


def _direction(data: dict, key: str, length: int, name: str, prefix: str) -> np.ndarray:
    vector = _numbers(data, key, length, name, prefix)
    if np.linalg.norm(vector) < MIN_NORM:
        raise RecognizeError(f"{name}: key '{prefix}{key}': zero length", file=name, key=prefix + key)
    return unit(vector)


def _pad_from_dict(data: dict, side: str, name: str) -> PadGeometry:
    if side not in data:
        raise RecognizeError(f"{name}: missing key '{side}'", file=name, key=side)
    pad = data[side]
    if not isinstance(pad, dict):
        raise RecognizeError(f"{name}: key '{side}': expected an object", file=name, key=side)
    prefix = side + "."
    grip_axis = _direction(pad, "grip_axis", 3, name, prefix)
    friction_axis = _direction(pad, "friction_axis", 3, name, prefix)
    if abs(float(grip_axis @ friction_axis)) > MAX_GRIP_FRICTION_COS:
        raise RecognizeError(
            f"{name}: keys '{prefix}grip_axis' and '{prefix}friction_axis': "
            "the two axes must be at least 45 degrees apart",
            file=name
        )
    return PadGeometry(
        position=_numbers(pad, "position", 3, name, prefix),
        quaternion=_direction(pad, "quaternion", 4, name, prefix),
        grip_axis=grip_axis,
        friction_axis=friction_axis,
    )


def _check_same_way(geometry: TongGeometry, axis: str, name: str) -> None:
    tong_left = geometry.left.tong_R_sensor @ getattr(geometry.left, axis)
    tong_right = geometry.right.tong_R_sensor @ getattr(geometry.right, axis)
    cos = float(np.clip(tong_left @ tong_right, -1.0, 1.0))
    if cos < MIN_AXES_ALIGNMENT_COS:
        angle = math.degrees(math.acos(cos))
        raise RecognizeError(
            f"{name}: keys 'left.{axis}' and 'right.{axis}': the two axes must point the same "
            f"way in the tong frame (within 45 degrees), they are {angle:.1f} degrees apart",
            file=name
        )


def geometry_from_dict(data, name: str = "<memory>") -> TongGeometry:
    """Validate a contract §2 JSON object and build its :class:`TongGeometry`.

    Axes and quaternions are normalised to unit length; extra keys are ignored.

    Args:
        data: the parsed JSON object.
        name: the file (or other source) named in error messages.

    Raises:
        RecognizeError: a key is missing or malformed, an axis or quaternion has zero
            length, a pad's grip and friction axes are less than 45 degrees apart, or the
            two pads' grip (friction) axes do not point the same way in the tong frame.
    """
    name = display_name(name)
    if not isinstance(data, dict):
        raise RecognizeError(f"{name}: expected a JSON object with keys 'grasp_point', 'left', 'right'", file=name)
    geometry = TongGeometry(
        grasp_point=_numbers(data, "grasp_point", 3, name),
        left=_pad_from_dict(data, "left", name),
        right=_pad_from_dict(data, "right", name),
    )
    _check_same_way(geometry, "grip_axis", name)
    _check_same_way(geometry, "friction_axis", name)
    return geometry


def read_text(path, what: str) -> str:
    """Read a UTF-8 text file (a leading byte-order mark is dropped).

    Args:
        path: the file.
        what: what the file should be, for messages (e.g. "recording").

    Raises:
        RecognizeError: the file cannot be read, is not a regular file (a FIFO, a device),
            is larger than ``slipkit.core.inputs``' bound, or is not UTF-8.
    """
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise RecognizeError(f"expected the path of a {what} file, got {type(path).__name__} {display_name(path)[:60]}")
    limit = MAX_DATA_BYTES if what == "recording" else MAX_SMALL_BYTES
    return inputs.read_text(os.fsdecode(os.fspath(path)), what, RecognizeError, limit, name=display_name(path))


#: Geometries already read, by their file's text: a batch's recordings usually share one
#: geometry (each beside its recording), validated once. Geometries are read-only by convention.
_GEOMETRY_OF_TEXT: dict[str, TongGeometry] = {}


def load_tongs(path) -> TongGeometry:
    """Read and validate a tong geometry JSON file (contract §2).

    Raises:
        RecognizeError: unreadable file, invalid JSON, or any check of
            :func:`geometry_from_dict`; the message names the file and key.
    """
    name = display_name(path)
    text = read_text(path, "tong geometry")
    known = _GEOMETRY_OF_TEXT.get(text)
    if known is not None:
        return known
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise RecognizeError(
            f"{name}: not valid JSON: {error.msg} (line {error.lineno}, column {error.colno})",
            file=name
        ) from None
    except (RecursionError, ValueError) as error:
        raise RecognizeError(f"{name}: not valid JSON: {type(error).__name__}", file=name) from None
    geometry = geometry_from_dict(data, name)
    if len(_GEOMETRY_OF_TEXT) >= 64:  # a batch of many different geometries: keep the cache small
        _GEOMETRY_OF_TEXT.clear()
    _GEOMETRY_OF_TEXT[text] = geometry
    return geometry


def sidecar_path(csv_path) -> Path:
    """``STEM.tongs.json`` beside ``STEM.csv``."""
    return Path(os.fsdecode(os.fspath(csv_path))).with_suffix(".tongs.json")


def resolve_tongs(csv_path, tongs_flag=None) -> tuple[TongGeometry, str]:
    """The geometry that applies to a recording, and where it came from.

    Args:
        csv_path: the recording ``STEM.csv``.
        tongs_flag: the file given by ``--tongs``, or None.

    Returns:
        ``(geometry, source)`` with source ``"flag"`` (``tongs_flag`` given),
        ``"sidecar"`` (``STEM.tongs.json`` exists beside the recording) or
        ``"default"`` (:data:`DEFAULT_TONGS`).

    Raises:
        RecognizeError: the chosen file is unreadable or invalid.
    """
    if tongs_flag is not None:
        return load_tongs(tongs_flag), "flag"
    try:
        sidecar = sidecar_path(csv_path)
        found = sidecar.is_file()
    except (OSError, ValueError):  # a name with no stem, or one the OS cannot look up
        found = False
    if found:
        return load_tongs(sidecar), "sidecar"
    return DEFAULT_TONGS, "default"
