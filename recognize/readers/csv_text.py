"""The recording CSV's text (contract §1) to columns and back.

:func:`parse_csv_columns` reads the text into the known columns (rows, fields and
cells as :mod:`recognize.readers.recording` states the rules); numpy's C parser
reads a clean file, and a cell-by-cell pass names the first bad cell.
:func:`columns_csv_text` writes columns so that reading them back gives the same floats.
"""

from __future__ import annotations

import re
import warnings
from operator import itemgetter, methodcaller

import numpy as np

from recognize.exceptions import RecognizeError
from recognize.readers.columns import check_column_set
from slipkit.core.vocabulary import KNOWN_COLUMNS

_NUMBER = re.compile(
    r"[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|nan|inf|infinity)",
    re.IGNORECASE | re.ASCII,
)



def _parse_cell(cell: str) -> float:
    """A cell's value: NaN when empty or blank; ValueError when not a number."""
    text = cell.strip()
    if not text:
        return np.nan
    if not _NUMBER.fullmatch(text):
        raise ValueError(text)
    return float(text)


def _fill_empty_fields(text: str) -> str:
    """Text with every empty field written ``nan`` (blank fields are left to the slow path)."""
    # str.replace is C-fast; a pass over ",," fills every other field of a run of empty ones.
    text = "\n" + text + "\n"
    for empty, filled in (("\n,", "\nnan,"), (",\n", ",nan\n")):
        text = text.replace(empty, filled)
    while ",," in text:
        text = text.replace(",,", ",nan,")
    return text[1:-1]


def _loadtxt(lines: list, indices: list | None, width: int | None = None) -> np.ndarray | None:
    """The ``indices`` columns (None: every one, ``width`` of them) of ``lines``, or
    None when numpy's parser refuses a cell or skips a line."""
    if not lines:
        return None
    try:
        with warnings.catch_warnings():  # "input contained no data": only blank lines, which the caller names
            warnings.simplefilter("ignore", UserWarning)
            values = np.loadtxt(lines, delimiter=",", comments=None, usecols=indices, ndmin=2, dtype=float)
    except ValueError:
        return None
    return values if values.shape == (len(lines), width or len(indices)) else None


def _parse_fast(lines: list, indices: list) -> np.ndarray | None:
    """(rows, columns) values through numpy's C parser, or None when it refuses a cell.

    Empty cells are filled in only after a first refusal: scanning for them costs as
    much as parsing a clean file.
    """
    values = _loadtxt(lines, indices)
    if values is None:
        values = _loadtxt(_fill_empty_fields("\n".join(lines)).split("\n"), indices)
    return values


def _parse_slow(lines: list, indices: list, header: list, rows: list, name: str) -> np.ndarray:
    """(rows, columns) values cell by cell, raising on the first bad cell."""
    values = np.empty((len(lines), len(indices)))
    pick = itemgetter(*indices) if len(indices) > 1 else (lambda fields: (fields[indices[0]],))
    for i, line in enumerate(lines):
        for k, cell in enumerate(pick(line.split(","))):
            try:
                values[i, k] = _parse_cell(cell)
            except ValueError:
                shown = cell.strip()
                shown = shown if len(shown) <= 40 else shown[:37] + "..."
                raise RecognizeError(
                    f"{name}: row {rows[i]}: column '{header[indices[k]]}' is not a number: {shown!r}",
                    file=name, row=int(rows[i]), key=header[indices[k]]
                ) from None
    return values


def _data_lines(lines: list, commas: int, name: str) -> tuple:
    """``(rows, data)``: the row number and text of each data line (blank lines left
    out), after checking that each has ``commas`` commas, as the header."""
    body = lines[1:]
    # A file as written (no blank line, every line as wide as the header) in one C-level
    # pass over the lines: a line with ``commas`` >= 1 commas is not blank.
    counts = np.fromiter(map(methodcaller("count", ","), body), dtype=np.int64, count=len(body))
    if body and commas and np.all(counts == commas):
        return range(1, len(lines)), body
    numbered = [(row, line) for row, line in enumerate(lines) if row and line.strip()]
    if not numbered:
        raise RecognizeError(f"{name}: no data rows", file=name)
    for row, line in numbered:
        if line.count(",") != commas:
            raise RecognizeError(f"{name}: row {row}: {line.count(',') + 1} fields, the header has {commas + 1}",
                                 file=name, row=int(row))
    return [row for row, _ in numbered], [line for _, line in numbered]


def parse_csv_columns(text: str, name: str) -> tuple[dict, np.ndarray]:
    """The known columns of a recording CSV text, and the row number of each value.

    Args:
        text: the whole file.
        name: the file, for messages.

    Returns:
        ``(columns, rows)``: column name -> (N,) float array (NaN = missing), and
        (N,) the row number (1-based, header = row 0) of each data line.

    Raises:
        RecognizeError: empty text, no data rows, duplicate or missing columns,
            incomplete groups, a row of the wrong width, a cell that is not a number.
    """
    if not text or text.isspace():  # (strip() would copy the whole text)
        raise RecognizeError(f"{name}: empty file", file=name)
    lines = text.splitlines()
    header = [column.strip() for column in lines[0].split(",")]
    seen = set()
    for column in header:
        if column and column in seen:
            raise RecognizeError(f"{name}: duplicate column {column!r} in the header", file=name)
        seen.add(column)
    check_column_set(seen, name)
    indices = [index for index, column in enumerate(header) if column in KNOWN_COLUMNS]
    values = None
    if len(indices) == len(header):
        # Every column is read: numpy's parser refuses a line as wide as no other and
        # skips blank ones, so a table of as many rows as lines and as many columns as the
        # header means a file as written, every check of the lines done.
        rows, values = np.arange(1, len(lines)), _loadtxt(lines[1:], None, len(header))
    if values is None:
        rows, data = _data_lines(lines, len(header) - 1, name)
        values = _parse_fast(data, indices)
        if values is None:
            values = _parse_slow(data, indices, header, rows, name)
    by_column = values.T.copy()  # each column contiguous, all in one block
    columns = {header[index]: by_column[k] for k, index in enumerate(indices)}
    return columns, np.asarray(rows)  # (np.arange where it can: asarray walks a range in Python)



def columns_csv_text(columns: dict) -> str:
    """Recording CSV text (contract §1) of ``columns``, the known ones in contract order.

    Every value is written with 17 significant digits, so reading the text back gives
    the same floats; missing values are written ``nan``.
    """
    names = [column for column in KNOWN_COLUMNS if column in columns]
    table = np.char.mod("%.17g", np.column_stack([np.asarray(columns[name], dtype=float) for name in names]))
    return "\n".join([",".join(names)] + [",".join(row) for row in table]) + "\n"
