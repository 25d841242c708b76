"""A tong recording (contract §1) turned into world-frame grasp poses and wrenches.

Frames and units: world = the motion-capture frame; tong frame and pad sensor frames as
in :mod:`recognize.readers.tongs`. SI units throughout (s, m, N, N·m).

Reading rules, beyond the contract:

- Rows are numbered from 1 for the first data row (the header is row 0), counting every
  line of the file, so "row N" is line N + 1 in an editor. Blank lines are skipped.
- Every data row has as many comma-separated fields as the header (no quoting). Header names are
  stripped of surrounding whitespace and compared case-sensitively; a name may appear
  only once (empty names are ignored like unknown ones).
- A cell is a decimal number (``1``, ``-2.5e-3``, ``nan``; surrounding whitespace
  allowed), or empty / ``nan``: missing. A number must be finite and of magnitude at
  most :data:`~recognize.readers.tongs.MAX_ABS_VALUE`.
- A group of columns (position, orientation, the twelve pad columns, net force, net
  moment) is missing in a row when any of its cells there is missing; its other cells
  are then ignored in that row, never filled in.
- ``t`` is present in every row and strictly increasing.
- ``x``, ``y``, ``z`` are within 1000 m of the origin (``MAX_COORDINATE_M``).
- Quaternions are renormalised; one shorter than :data:`MIN_QUATERNION_NORM` is missing;
  signs are flipped so that ``q·q_prev >= 0`` along the rows that have one.
- Without orientation columns the tracked point (``x, y, z``) is the grasp point and the
  geometry's ``grasp_point`` is ignored. With them, a row lacking orientation has no
  grasp position, unless ``grasp_point`` is zero.
- Net wrench: from the pads when the recording has pad and orientation columns (any
  ``fx … mz`` columns are then ignored, and :attr:`Recording.notes` says so); else from
  the ``fx … mz`` columns; else none. Pads without orientation still give grip and
  friction forces, but no net wrench (it cannot be put in the world frame).
- At least :data:`MIN_POSE_SAMPLES` rows must have a complete pose (grasp position, and
  orientation when the recording has orientation columns).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from recognize.column_statistics import finite_rows
from recognize.exceptions import RecognizeError
from recognize.readers.columns import check_column_set, check_positions, check_values, group
from recognize.readers.csv_text import parse_csv_columns
from recognize.readers.pads import grip_and_friction_forces, net_wrench_at_grasp
from recognize.readers.tongs import TongGeometry, display_name, geometry_from_dict, read_text, resolve_tongs
from slipkit.core.rotations import matrices_from_quaternions
from slipkit.core.vocabulary import (
    FORCE_COLUMNS,
    KNOWN_COLUMNS,
    MOMENT_COLUMNS,
    PAD_COLUMNS,
    POSITION_COLUMNS,
    QUATERNION_COLUMNS,
    TIME_COLUMN,
)

#: Fewest rows with a complete pose that a recording must have.
MIN_POSE_SAMPLES = 10

#: Grip force (N) below which mu_k = F_f / F_g is not computed (NaN): a tong that
#: barely touches gives no usable friction coefficient.
MIN_GRIP_FORCE_N = 0.5

#: A quaternion shorter than this is a missing sample, not a rotation.
MIN_QUATERNION_NORM = 1e-6


@dataclass(frozen=True, eq=False)
class Recording:
    """One demonstration segment in the world frame.

    The arrays are the recording's own: treat them as read-only (they are left
    writeable because scipy's ``Rotation.apply`` refuses read-only arrays).
    Recordings compare and hash by identity (``eq=False``): arrays have no single truth value.

    Attributes:
        path: the source, for messages.
        geometry: the tongs used.
        geometry_source: ``"flag"``, ``"sidecar"`` or ``"default"``.
        t: (N,) time, s, strictly increasing.
        position: (N, 3) grasp point in the world frame, m; NaN row = missing.
        quaternion: (N, 4) world_q_tong ``[qx, qy, qz, qw]``, unit, sign-continuous;
            NaN row = missing; None without orientation columns.
        force: (N, 3) net force on the object at the grasp point, world, N; or None.
        moment: (N, 3) net moment on the object about the grasp point, world, N·m; or None.
        grip_force: (N,) F_g of eq. kinetic1, N; None without pad columns.
        friction_force: (N,) F_f of eq. kinetic1, N; None without pad columns.
        wrench_source: ``"pads"``, ``"net"`` (the ``fx … mz`` columns) or None.
        notes: remarks on how the recording was read (columns ignored, and why).
        up: the world's up in the recording's frame, (3,), where the source says it
            (a ROS bag's frame, ``slipkit recognize --up``); None: not known (the
            contract's CSV names no frame). Recognition passes it to the result.
    """

    path: str
    geometry: TongGeometry
    geometry_source: str
    t: np.ndarray
    position: np.ndarray
    quaternion: np.ndarray | None
    force: np.ndarray | None
    moment: np.ndarray | None
    grip_force: np.ndarray | None
    friction_force: np.ndarray | None
    wrench_source: str | None = None
    notes: tuple[str, ...] = ()
    up: np.ndarray | None = None

    @cached_property
    def world_R_tong(self) -> np.ndarray | None:
        """(N, 3, 3) the tongs' rotations of ``quaternion`` (NaN rows where missing), or
        None without orientation; the reader's own, which placed the grasp point, where
        it made them (the recording is immutable: they are made once)."""
        return None if self.quaternion is None else matrices_from_quaternions(self.quaternion)

    @property
    def mu_k(self) -> np.ndarray | None:
        """(N,) F_f / F_g; NaN where F_g < :data:`MIN_GRIP_FORCE_N` or missing; None without pads."""
        if self.grip_force is None:
            return None
        grip_force = np.where(self.grip_force >= MIN_GRIP_FORCE_N, self.grip_force, np.nan)
        return self.friction_force / grip_force

    @property
    def evidence_available(self) -> tuple[str, ...]:
        """The kinds of evidence with at least one sample, among
        ``("position", "orientation", "force", "moment", "pads")``."""
        arrays = {
            "position": self.position,
            "orientation": self.quaternion,
            "force": self.force,
            "moment": self.moment,
            "pads": self.grip_force,
        }
        # The first row settles it for most recordings (a scan of every row only where it is missing).
        return tuple(
            kind for kind, values in arrays.items()
            if values is not None and len(values) and (np.isfinite(values[0]).any() or np.isfinite(values).any())
        )


def _continuous_unit_quaternions(quaternion: np.ndarray) -> np.ndarray:
    """Renormalise, mark near-zero ones missing (NaN), flip signs so that q·q_prev >= 0."""
    # No overflow or harmful underflow: components are within MAX_ABS_VALUE (check_values),
    # and squares of ones too small to matter make a norm below MIN_QUATERNION_NORM anyway.
    norm = np.sqrt(np.einsum("ij,ij->i", quaternion, quaternion))
    valid = norm >= MIN_QUATERNION_NORM  # False for NaN rows too
    every = bool(valid.all())  # (most recordings: no rows to pick and put back)
    unit = quaternion / (norm if every else np.where(valid, norm, 1.0))[:, None]
    kept = unit if every else unit[valid]
    if len(kept) > 1:
        flips = np.einsum("ij,ij->i", kept[1:], kept[:-1]) < 0.0
        signs = np.cumprod(np.where(flips, -1.0, 1.0))
        kept[1:] *= signs[:, None]
    if every:
        return kept
    result = np.full_like(quaternion, np.nan)
    result[valid] = kept
    return result


def _grasp_pose(columns: dict, geometry: TongGeometry, notes: list):
    """(position, quaternion, world_R_tong) of the grasp point; the last two None without orientation."""
    tong_position = group(columns, POSITION_COLUMNS)
    grasp_point = geometry.grasp_point
    if QUATERNION_COLUMNS[0] not in columns:
        if np.any(grasp_point != 0.0):
            notes.append("no orientation columns: the tracked point is the grasp point (grasp_point ignored)")
        return tong_position, None, None
    quaternion = _continuous_unit_quaternions(group(columns, QUATERNION_COLUMNS))
    world_R_tong = matrices_from_quaternions(quaternion)
    if np.all(grasp_point == 0.0):  # the tracked point itself: placed even without orientation
        return tong_position, quaternion, world_R_tong
    # One matrix-vector product over the stacked rows: a stack of 3 x 3 products costs ten times more.
    world_grasp_offset = (world_R_tong.reshape(-1, 3) @ grasp_point).reshape(-1, 3)
    return tong_position + world_grasp_offset, quaternion, world_R_tong


def _wrenches(columns: dict, geometry: TongGeometry, world_R_tong, notes: list) -> dict:
    """Net force and moment (world, at the grasp point), grip and friction forces, wrench source."""
    result = dict(force=None, moment=None, grip_force=None, friction_force=None, wrench_source=None)
    has_pads = PAD_COLUMNS[0] in columns
    has_net = FORCE_COLUMNS[0] in columns
    if has_pads:
        pads = group(columns, PAD_COLUMNS)
        left_wrench, right_wrench = pads[:, :6], pads[:, 6:]
        result["grip_force"], result["friction_force"] = grip_and_friction_forces(left_wrench, right_wrench, geometry)
    if has_pads and world_R_tong is not None:
        result["force"], result["moment"] = net_wrench_at_grasp(world_R_tong, left_wrench, right_wrench, geometry)
        result["wrench_source"] = "pads"
        if has_net:
            notes.append("net wrench columns fx ... mz ignored: the pad wrenches give the net wrench")
    elif has_net:
        result["force"] = group(columns, FORCE_COLUMNS)
        if MOMENT_COLUMNS[0] in columns:
            result["moment"] = group(columns, MOMENT_COLUMNS)
        result["wrench_source"] = "net"
        if has_pads:
            notes.append("pad wrenches give grip and friction only (no orientation); net wrench from fx ... mz")
    elif has_pads:
        notes.append("pad wrenches give grip and friction only: without orientation there is no net wrench")
    return result


def _check_pose_count(position: np.ndarray, quaternion, name: str) -> None:
    complete = finite_rows(position)
    if quaternion is not None:
        complete &= finite_rows(quaternion)
    count = int(complete.sum())
    if count < MIN_POSE_SAMPLES:
        what = "position" if quaternion is None else "position and orientation"
        raise RecognizeError(
            f"{name}: only {count} row{'' if count == 1 else 's'} with a complete pose ({what}); "
            f"at least {MIN_POSE_SAMPLES} are needed",
            file=name
        )


def _build_recording(columns: dict, geometry: TongGeometry, geometry_source: str, name: str, rows) -> Recording:
    """The checks and conversion shared by the CSV reader and in-memory columns."""
    check_column_set(columns, name)
    check_values(columns, name, rows)
    check_positions(columns, name, rows)
    notes = []
    position, quaternion, world_R_tong = _grasp_pose(columns, geometry, notes)
    _check_pose_count(position, quaternion, name)
    recording = Recording(
        path=name,
        geometry=geometry,
        geometry_source=geometry_source,
        t=columns[TIME_COLUMN].copy(),
        position=position,
        quaternion=quaternion,
        **_wrenches(columns, geometry, world_R_tong, notes),
        notes=tuple(notes),
    )
    if world_R_tong is not None:  # made already for the grasp point: the cached property's value
        recording.__dict__["world_R_tong"] = world_R_tong
    return recording


def recording_from_columns(
    columns: dict, geometry, path: str = "<memory>", *, geometry_source: str = "flag"
) -> Recording:
    """A :class:`Recording` from in-memory columns, with the same checks as the CSV reader.

    Args:
        columns: column name (contract §1) -> 1-D array of floats, NaN = missing; unknown
            names are ignored. Row N of messages is element N - 1.
        geometry: a :class:`TongGeometry`, or its contract §2 dictionary.
        path: the name used in messages.
        geometry_source: recorded as :attr:`Recording.geometry_source`.

    Raises:
        RecognizeError: any violation of the reading rules (see the module docstring).
    """
    name = display_name(path)
    if not isinstance(geometry, TongGeometry):
        geometry = geometry_from_dict(geometry, name)
    arrays = {}
    for column in KNOWN_COLUMNS:
        if column not in columns:
            continue
        try:
            values = np.array(columns[column], dtype=float)
        except (TypeError, ValueError):
            raise RecognizeError(f"{name}: column '{column}' is not numeric", file=name, key=column) from None
        if values.ndim != 1:
            raise RecognizeError(f"{name}: column '{column}': expected a 1-D array, got shape {values.shape}", file=name, key=column)
        arrays[column] = values
    lengths = {len(values) for values in arrays.values()}
    if len(lengths) > 1:
        shapes = ", ".join(f"{column}: {len(values)}" for column, values in arrays.items())
        raise RecognizeError(f"{name}: columns differ in length ({shapes})", file=name)
    check_column_set(arrays, name)
    if lengths == {0}:
        raise RecognizeError(f"{name}: no data rows", file=name)
    rows = np.arange(1, len(arrays[TIME_COLUMN]) + 1)
    return _build_recording(arrays, geometry, geometry_source, name, rows)


def read_recording(path, tongs=None) -> Recording:
    """Read a recording CSV (contract §1) into a :class:`Recording`.

    Args:
        path: the CSV file.
        tongs: None (use ``STEM.tongs.json`` beside the file when present, else
            :data:`~recognize.readers.tongs.DEFAULT_TONGS`), a geometry file (``--tongs``), or
            a :class:`TongGeometry`; the last two are recorded as source ``"flag"``.

    Raises:
        RecognizeError: the file or its geometry is unusable; one line naming the file
            and the row, column or key at fault (rows as in the module docstring).
    """
    name = display_name(path)
    text = read_text(path, "recording")
    if isinstance(tongs, TongGeometry):
        geometry, source = tongs, "flag"
    else:
        geometry, source = resolve_tongs(path, tongs)
    columns, rows = parse_csv_columns(text, name)
    return _build_recording(columns, geometry, source, name, rows)
