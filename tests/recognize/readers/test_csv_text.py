"""Tests of recognize.readers.csv_text: the recording CSV's text to columns and back."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from recognize.exceptions import RecognizeError
from recognize.readers.csv_text import _parse_fast, _parse_slow, columns_csv_text, parse_csv_columns

ODD_CELLS = ["", "nan", "NaN", " ", "inf", "-inf", "1e400", "1e308", "-1e300"]
NUMBER_TEXT = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**15), 10**15).map(str),
    st.sampled_from(ODD_CELLS),
    st.text(alphabet=" \t0123456789eE+-.naifNAIF", max_size=6),
)


@settings(max_examples=200, deadline=None)
@given(cells=st.lists(st.lists(NUMBER_TEXT, min_size=3, max_size=3), min_size=1, max_size=5))
def test_fast_and_slow_cell_parsers_agree(cells):
    lines = [",".join(row) for row in cells]
    fast = _parse_fast(lines, [0, 2])
    if fast is None:
        return
    slow = _parse_slow(lines, [0, 2], ["a", "b", "c"], list(range(1, len(lines) + 1)), "f")
    np.testing.assert_array_equal(fast, slow)


def test_parse_keeps_only_known_columns():
    columns, rows = parse_csv_columns("t,x,y,z,extra\n0,1,2,3,hello\n\n1,4,5,6,x\n", "f.csv")
    assert sorted(columns) == ["t", "x", "y", "z"]
    np.testing.assert_array_equal(rows, [1, 3])
    np.testing.assert_array_equal(columns["z"], [3.0, 6.0])
    assert not math.isnan(columns["t"][1])


def test_a_file_as_written_and_one_with_blank_lines_read_alike():
    """The whole-file check of a clean file and the line-by-line one of a file with blank lines."""
    clean = "t,x,y,z\n0,1,2,3\n1,4,5,6\n2,7,8,9\n"
    gapped = "t,x,y,z\n0,1,2,3\n  \n1,4,5,6\n\n2,7,8,9\n\n"
    columns, rows = parse_csv_columns(clean, "clean.csv")
    again, gapped_rows = parse_csv_columns(gapped, "gapped.csv")
    np.testing.assert_array_equal(rows, [1, 2, 3])
    np.testing.assert_array_equal(gapped_rows, [1, 3, 5])
    for name in "txyz":
        np.testing.assert_array_equal(columns[name], again[name])
    np.testing.assert_array_equal(columns["y"], [2.0, 5.0, 8.0])


def test_written_columns_read_back_to_the_same_floats():
    rng = np.random.default_rng(4)
    t = np.cumsum(rng.uniform(1e-3, 1e-2, 30))
    x = rng.normal(0.0, 1.0, 30) * 10.0 ** rng.integers(-9, 9, 30)  # every digit matters
    x[[3, 17]] = np.nan
    columns = {"y": rng.normal(size=30), "t": t, "x": x, "z": np.zeros(30), "extra": np.ones(30)}
    text = columns_csv_text(columns)
    assert text.splitlines()[0] == "t,x,y,z"  # the known columns, in contract order
    again, rows = parse_csv_columns(text, "back.csv")
    assert sorted(again) == ["t", "x", "y", "z"]
    for name in again:
        np.testing.assert_array_equal(again[name], columns[name])  # bit for bit, NaN where NaN
    np.testing.assert_array_equal(rows, np.arange(1, 31))


@pytest.mark.parametrize("text, message", [
    ("t,x,y,z\n0,1,2\n", "f.csv: row 1: 3 fields, the header has 4"),
    ("t,x,t,y,z\n0,1,0,2,3\n", "f.csv: duplicate column 't' in the header"),
    ("t,x,y,z\n0,1,2,abc\n", "f.csv: row 1: column 'z' is not a number: 'abc'"),
    ("t,x,y\n0,1,2\n", "f.csv: missing required column 'z'"),
    ("t,x,y,z\n\n\n", "f.csv: no data rows"),
    ("t,x,y,z\n", "f.csv: no data rows"),
    ("t,x,y,z\n0,1,2,3\n1,2,3,4,5\n", "f.csv: row 2: 5 fields, the header has 4"),
    ("t,x,y,z\n0,1,2,3\n \n2,1,2\n", "f.csv: row 3: 3 fields, the header has 4"),
    (" \n", "f.csv: empty file"),
])
def test_a_bad_text_is_refused_in_one_line_naming_the_row_and_column(text, message):
    with pytest.raises(RecognizeError) as caught:
        parse_csv_columns(text, "f.csv")
    assert str(caught.value) == message
