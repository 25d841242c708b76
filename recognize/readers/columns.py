"""The checks every recording's columns pass, wherever they come from (a CSV's
text, in-memory arrays, a ROS bag): the rules of contract §1 as
:mod:`recognize.readers.recording` states them.

A column set is a dict of column name -> (N,) float array, NaN = missing; ``rows``
holds the row number (1-based, header = row 0) of each element, for messages.
"""

from __future__ import annotations

import numpy as np

from recognize.column_statistics import finite_rows
from recognize.exceptions import RecognizeError
from recognize.readers.tongs import MAX_ABS_VALUE
from slipkit.core.validation import MAX_COORDINATE_M
from slipkit.core.vocabulary import FORCE_COLUMNS, MOMENT_COLUMNS, PAD_COLUMNS, POSITION_COLUMNS, QUATERNION_COLUMNS, TIME_COLUMN

#: Longest recording (s) accepted: an hour of one demonstration. Longer is a clock
#: mistake (an unset first stamp, time in ms), and its evaluation grid would not fit
#: in memory.
MAX_DURATION_S = 3600.0

#: Longest gap (s) between two rows: a tracker that lost the tongs for a minute has
#: not recorded one demonstration.
MAX_GAP_S = 60.0


def _quoted(names) -> str:
    return ", ".join(f"'{name}'" for name in names)


def check_column_set(names, name: str) -> None:
    """Required columns present, optional groups whole."""
    missing = [column for column in (TIME_COLUMN,) + POSITION_COLUMNS if column not in names]
    if missing:
        raise RecognizeError(f"{name}: missing required column{'s' if len(missing) > 1 else ''} {_quoted(missing)}", file=name)
    for group in (QUATERNION_COLUMNS, PAD_COLUMNS, FORCE_COLUMNS, MOMENT_COLUMNS):
        absent = [column for column in group if column not in names]
        if 0 < len(absent) < len(group):
            raise RecognizeError(
                f"{name}: column group {', '.join(group)} is incomplete: missing {_quoted(absent)}",
                file=name
            )
    if MOMENT_COLUMNS[0] in names and FORCE_COLUMNS[0] not in names:
        raise RecognizeError(f"{name}: columns mx, my, mz need the net force columns fx, fy, fz", file=name)


def check_values(columns: dict, name: str, rows: np.ndarray) -> None:
    """Every value NaN (missing) or finite and within MAX_ABS_VALUE; t never missing."""
    names = list(columns)
    # One comparison over every cell: NaN compares False (missing is allowed), inf True.
    bad = np.abs(np.array([columns[column] for column in names])) > MAX_ABS_VALUE  # (np.stack's wrapper costs more)
    if bad.any():
        index = int(np.argmax(bad.any(axis=0)))  # the first row with a bad cell,
        column = names[int(np.argmax(bad[:, index]))]  # its first column in the set's order
        value = columns[column][index]
        raise RecognizeError(
            f"{name}: row {rows[index]}: column '{column}' is not a finite number of magnitude "
            f"at most {MAX_ABS_VALUE:g}: {value:g}",
            file=name, row=int(rows[index]), key=column
        )
    t = columns[TIME_COLUMN]
    if np.isnan(t).any():
        index = int(np.argmax(np.isnan(t)))
        raise RecognizeError(f"{name}: row {rows[index]}: column 't' is missing (every row needs a time)", file=name, row=int(rows[index]))
    not_increasing = ~(np.diff(t) > 0)
    if not_increasing.any():
        index = int(np.argmax(not_increasing)) + 1
        raise RecognizeError(
            f"{name}: row {rows[index]}: t = {t[index]:g} does not come after the previous row's "
            f"t = {t[index - 1]:g} (t must be strictly increasing)",
            file=name, row=int(rows[index])
        )
    _check_time_span(t, name, rows)


def _check_time_span(t: np.ndarray, name: str, rows: np.ndarray) -> None:
    """Gaps within :data:`MAX_GAP_S`, the whole within :data:`MAX_DURATION_S`."""
    gaps = np.diff(t)
    if len(gaps) and gaps.max() > MAX_GAP_S:
        index = int(np.argmax(gaps > MAX_GAP_S)) + 1
        raise RecognizeError(
            f"{name}: row {rows[index]}: t = {t[index]:g} s comes {gaps[index - 1]:g} s after the previous row's "
            f"(at most {MAX_GAP_S:g} s between rows: an unset stamp, a clock reset, or two recordings in one?)",
            file=name, row=int(rows[index]), key=TIME_COLUMN)
    if len(t) and t[-1] - t[0] > MAX_DURATION_S:
        raise RecognizeError(f"{name}: the recording spans {t[-1] - t[0]:g} s; at most {MAX_DURATION_S:g} s "
                             "(time in ms, or an unset clock?)", file=name, key=TIME_COLUMN)


def check_positions(columns: dict, name: str, rows: np.ndarray) -> None:
    """Positions within :data:`~slipkit.core.validation.MAX_COORDINATE_M` of the
    origin: farther is a unit mistake (mm for m), and would only be refused later."""
    for column in POSITION_COLUMNS:
        far = np.abs(columns[column]) > MAX_COORDINATE_M
        if far.any():
            index = int(np.argmax(far))
            raise RecognizeError(f"{name}: row {rows[index]}: column '{column}' = {columns[column][index]:g} m is "
                                 f"farther than {MAX_COORDINATE_M:g} m from the origin (positions are in metres)",
                                 file=name, row=int(rows[index]), key=column)


def group(columns: dict, names) -> np.ndarray:
    """(N, k) stack of a column group; a row with any missing cell is all NaN."""
    # The columns as rows, then one transposing copy: np.stack along axis 1 writes every
    # column with a stride and costs two to three times as much.
    values = np.array([columns[column] for column in names]).T.copy()
    missing = ~finite_rows(values)
    if np.count_nonzero(missing):
        values[missing] = np.nan
    return values
