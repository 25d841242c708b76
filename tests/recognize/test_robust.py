"""Tests of recognize.robust: Tukey's bisquare and the robust scale."""

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.stats import norm

from recognize.robust import TUKEY_C, median, robust_scale, tukey_weights


def test_tukey_weights_closed_form():
    scale = 0.002
    x = np.linspace(-6, 6, 241)
    weights = tukey_weights(x * scale, scale)
    u = x / TUKEY_C
    expected = np.where(np.abs(u) < 1, (1 - u**2) ** 2, 0.0)
    np.testing.assert_allclose(weights, expected, atol=1e-15)
    assert tukey_weights(np.array([0.0]), scale)[0] == 1.0
    assert np.all(tukey_weights(np.array([TUKEY_C * scale * 1.0001, 0.05]), scale) == 0.0)


def test_tukey_constant_gives_95_percent_efficiency():
    """Asymptotic efficiency at the normal: E[psi']^2 / E[psi^2] with psi(x) = x w(x)."""
    c = TUKEY_C

    def psi(x):
        return x * (1 - (x / c) ** 2) ** 2

    def dpsi(x):
        return (1 - (x / c) ** 2) * (1 - 5 * (x / c) ** 2)

    mean_dpsi = quad(lambda x: dpsi(x) * norm.pdf(x), -c, c)[0]
    mean_psi2 = quad(lambda x: psi(x) ** 2 * norm.pdf(x), -c, c)[0]
    assert mean_dpsi**2 / mean_psi2 == pytest.approx(0.95, abs=0.001)


def test_robust_scale_estimates_sigma_and_ignores_outliers():
    rng = np.random.default_rng(0)
    residuals = rng.normal(scale=0.003, size=4000)
    assert robust_scale(residuals, 1e-6) == pytest.approx(0.003, rel=0.05)
    residuals[:200] = 1.0  # 5 % gross outliers
    assert robust_scale(residuals, 1e-6) == pytest.approx(0.003, rel=0.12)


def test_robust_scale_floor():
    assert robust_scale(np.zeros(10), 1e-4) == 1e-4
    assert robust_scale(np.array([]), 2e-3) == 2e-3
    assert robust_scale(np.full(5, -1.0), 1e-4) == pytest.approx(1.4826)


def test_tukey_weights_of_missing_or_infinite_residuals_are_zero():
    weights = tukey_weights(np.array([np.nan, np.inf, -np.inf, 0.0]), 0.002)
    np.testing.assert_array_equal(weights, [0.0, 0.0, 0.0, 1.0])


@pytest.mark.parametrize("n", [1, 2, 7, 10])
def test_median_and_scale_are_numpys_and_leave_the_input_alone(n):
    values = np.random.default_rng(n).normal(size=n)
    kept = values.copy()
    assert median(values) == np.median(values)
    assert robust_scale(values, 0.0) == pytest.approx(1.4826 * np.median(np.abs(values)), rel=1e-15)
    np.testing.assert_array_equal(values, kept)
