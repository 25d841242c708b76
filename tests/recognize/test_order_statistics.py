"""recognize.order_statistics against numpy's percentile."""

import numpy as np
import pytest

from recognize import order_statistics


@pytest.mark.parametrize("size", [1, 2, 7, 100, 101, 1001])
def test_percentiles_are_numpys(size):
    rng = np.random.default_rng(size)
    values = rng.normal(size=size)
    values[rng.integers(size)] = values[0]  # a tie
    qs = [0.0, 2.0, 25.0, 50.0, 75.0, 95.0, 98.0, 100.0]
    got = order_statistics.percentiles(values, qs)
    np.testing.assert_allclose(got, np.percentile(values, qs), rtol=1e-15, atol=1e-15)
    assert [order_statistics.percentile(values, q) for q in qs] == got
    assert all(isinstance(value, float) for value in got)


def test_the_values_are_left_as_they_were():
    values = np.array([3.0, 1.0, 2.0])
    assert order_statistics.percentiles(values, (50,)) == [2.0]
    np.testing.assert_array_equal(values, [3.0, 1.0, 2.0])


@pytest.mark.parametrize("n", [1, 2, 7, 100, 1001])
def test_one_percentile_or_several_in_any_sequence_are_numpys(n):
    values = np.random.default_rng(n).normal(size=n)
    for q in (0, 2, 50, 90, 95, 98, 100, np.float64(37.5)):
        assert order_statistics.percentile(values, q) == pytest.approx(np.percentile(values, q), abs=1e-15)
        assert np.ndim(order_statistics.percentile(values, q)) == 0
    for qs in ([98, 2], (1, 99, 50), np.array([25.0, 75.0])):
        np.testing.assert_allclose(order_statistics.percentiles(values, qs), np.percentile(values, qs), atol=1e-15)
    assert np.all(values == np.random.default_rng(n).normal(size=n))  # the input is left as it was
