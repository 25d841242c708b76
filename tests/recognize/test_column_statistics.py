"""Tests of recognize.column_statistics against numpy's median and percentile."""

import numpy as np
import pytest

from recognize.column_statistics import column_medians, column_percentiles, finite_rows, row_medians_in_place


@pytest.mark.parametrize("rows", [1, 2, 3, 10, 11, 500, 501])
def test_column_medians_are_numpys(rows):
    values = np.random.default_rng(rows).normal(size=(rows, 3)) * [1.0, 1e-3, 1e6]
    np.testing.assert_array_equal(column_medians(values), np.median(values, axis=0))


@pytest.mark.parametrize("rows", [1, 2, 7, 100, 999])
def test_column_percentiles_are_numpys(rows):
    values = np.random.default_rng(rows).standard_cauchy(size=(rows, 4))
    qs = [0, 1, 25, 50, 90, 99, 100]
    np.testing.assert_allclose(column_percentiles(values, qs), np.percentile(values, qs, axis=0),
                               rtol=1e-13, atol=1e-13)


def test_ties_and_order_do_not_matter():
    values = np.array([[3.0, 1.0], [1.0, 1.0], [2.0, 1.0], [2.0, 5.0]])
    np.testing.assert_array_equal(column_medians(values), [2.0, 1.0])
    np.testing.assert_array_equal(column_medians(values[::-1]), [2.0, 1.0])
    np.testing.assert_allclose(column_percentiles(values, [1, 99]), np.percentile(values, [1, 99], axis=0))


def test_finite_rows_are_the_rows_without_nan_or_infinity():
    rng = np.random.default_rng(3)
    values = rng.normal(size=(200, 3, 3)) * 1e12  # the readers' largest magnitude
    flat = values.reshape(200, 9)
    for row, column, bad in [(0, 0, np.nan), (5, 8, np.inf), (6, 4, -np.inf), (199, 2, np.nan)]:
        flat[row, column] = bad
    flat[7, :2] = [np.inf, -np.inf]  # opposite infinities: a NaN sum
    expected = np.all(np.isfinite(flat), axis=1)
    np.testing.assert_array_equal(finite_rows(values), expected)
    np.testing.assert_array_equal(finite_rows(flat), expected)
    np.testing.assert_array_equal(finite_rows(flat[::2, 1:4]), np.all(np.isfinite(flat[::2, 1:4]), axis=1))
    assert finite_rows(np.zeros((0, 3))).shape == (0,)


@pytest.mark.parametrize("shape", [(1, 7), (4, 10), (9, 1001)])
def test_row_medians_are_numpys_and_column_medians_leave_their_input_alone(shape):
    rows = np.random.default_rng(shape[1]).normal(size=shape)
    expected = np.median(rows, axis=1)
    column = rows[:1].T.copy()  # (N, 1): its transpose is contiguous already, so it must be copied
    kept = column.copy()
    np.testing.assert_array_equal(column_medians(column), np.median(kept, axis=0))
    np.testing.assert_array_equal(column, kept)
    np.testing.assert_array_equal(row_medians_in_place(rows), expected)
