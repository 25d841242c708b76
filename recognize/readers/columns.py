"""The checks every recording's columns pass, wherever they come from (a CSV's
text, in-memory arrays, a ROS bag): the rules of contract §1 as
:mod:`recognize.readers.recording` states them.

A column set is a dict of column name -> (N,) float array, NaN = missing; ``rows``
holds the row number (1-based, header = row 0) of each element, for messages.
"""

from __future__ import annotations

import numpy as np

from recognize.exceptions import RecognizeError
from recognize.readers.tongs import MAX_ABS_VALUE
from slipkit.core.validation import MAX_COORDINATE_M
from slipkit.core.vocabulary import FORCE_COLUMNS, MOMENT_COLUMNS, PAD_COLUMNS, POSITION_COLUMNS, QUATERNION_COLUMNS, TIME_COLUMN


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
    first_bad = None  # (index, column, value)
    for column, values in columns.items():
        bad = ~np.isnan(values) & ~(np.abs(values) <= MAX_ABS_VALUE)
        if bad.any():
            index = int(np.argmax(bad))
            if first_bad is None or index < first_bad[0]:
                first_bad = (index, column, values[index])
    if first_bad is not None:
        index, column, value = first_bad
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
    values = np.stack([columns[column] for column in names], axis=1)
    values[np.isnan(values).any(axis=1)] = np.nan
    return values
