"""Tests of recognize.column_statistics against numpy's median and percentile."""

import numpy as np
import pytest

from recognize.column_statistics import column_medians, column_percentiles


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
