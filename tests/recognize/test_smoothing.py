"""Tests of recognize.smoothing: the local quadratic and its noise gain."""

import numpy as np
import pytest

from recognize.smoothing import evaluation_rows, local_quadratic

WINDOW_S = 0.2


def quadratic(t, t0=1.3):
    tau = t - t0
    return np.column_stack([0.4 + 0.3 * tau - 0.7 * tau**2, -2.0 + 0.05 * tau**2, np.full_like(t, 0.25)])


def polyfit_centre(t, y, valid, window_s, i):
    """Value at t[i] of the least-squares quadratic over the valid samples within ±window/2 (numpy)."""
    inside = valid & (np.abs(t - t[i]) <= 0.5 * window_s + 1e-12)
    design = np.vander(t[inside] - t[i], 3)
    coefficients = np.linalg.lstsq(design, y[inside], rcond=None)[0]
    variance_gain = np.linalg.inv(design.T @ design)[2, 2]
    return coefficients[2], np.sqrt(variance_gain)


@pytest.mark.parametrize("rate_hz", [20.0, 100.0, 200.0])
def test_a_quadratic_passes_unchanged(rate_hz):
    t = np.arange(0.0, 5.0, 1.0 / rate_hz)
    y = quadratic(t)
    smoothed, gain = local_quadratic(t, y, np.ones(len(t), bool), WINDOW_S)
    np.testing.assert_allclose(smoothed, y, atol=1e-9)
    assert np.all((gain > 0) & (gain <= 1))


def test_irregular_sampling_with_gaps_still_exact():
    rng = np.random.default_rng(0)
    t = np.sort(rng.uniform(0.0, 4.0, 600))
    valid = rng.uniform(size=600) > 0.2
    y = quadratic(t)
    smoothed, _ = local_quadratic(t, y, valid, WINDOW_S)
    np.testing.assert_allclose(smoothed[valid], y[valid], atol=1e-8)
    assert np.all(np.isnan(smoothed[~valid]))


def test_matches_numpy_least_squares_and_variance():
    rng = np.random.default_rng(1)
    t = np.cumsum(rng.uniform(0.004, 0.016, 400))
    y = rng.normal(size=(400, 2))
    valid = rng.uniform(size=400) > 0.1
    at = np.arange(0, 400, 7)
    smoothed, gain = local_quadratic(t, y, valid, WINDOW_S, at)
    assert smoothed.shape == (len(at), 2) and gain.shape == (len(at),)
    for k, i in enumerate(at):
        if not valid[i]:
            assert np.all(np.isnan(smoothed[k]))
            continue
        expected, expected_gain = polyfit_centre(t, y, valid, WINDOW_S, i)
        np.testing.assert_allclose(smoothed[k], expected, atol=1e-7)
        np.testing.assert_allclose(gain[k], expected_gain, rtol=1e-6)


def test_invalid_rows_are_nan_and_not_used():
    t = np.arange(0.0, 2.0, 0.01)
    y = quadratic(t)
    valid = np.ones(len(t), bool)
    valid[[50, 51, 120]] = False
    corrupted = y.copy()
    corrupted[[50, 51, 120]] = [1e3, -1e3, 7.0]  # garbage (not NaN) on rows marked invalid
    smoothed, _ = local_quadratic(t, corrupted, valid, WINDOW_S)
    assert np.all(np.isnan(smoothed[[50, 51, 120]]))
    np.testing.assert_allclose(smoothed[valid], y[valid], atol=1e-9)
    # NaN in an invalid row must not leak into its neighbours either.
    with_nan = y.copy()
    with_nan[[50, 51, 120]] = np.nan
    smoothed_nan, _ = local_quadratic(t, with_nan, valid, WINDOW_S)
    np.testing.assert_allclose(smoothed_nan[valid], y[valid], atol=1e-9)


def test_too_few_valid_samples_give_the_raw_value():
    t = np.arange(0.0, 1.0, 0.05)  # 20 Hz: about 5 samples in a 0.2 s window
    rng = np.random.default_rng(2)
    y = rng.normal(size=(len(t), 1))
    valid = np.zeros(len(t), bool)
    valid[[3, 4, 10]] = True  # no window holds 4 valid samples
    smoothed, gain = local_quadratic(t, y, valid, WINDOW_S)
    np.testing.assert_array_equal(smoothed[valid], y[valid])
    np.testing.assert_array_equal(gain, 1.0)


def test_noise_reduction_matches_the_reported_gain():
    """Monte Carlo: the standard deviation of smoothed white noise is the gain."""
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 2.0, 0.01)
    valid = np.ones(len(t), bool)
    valid[rng.choice(len(t), 30, replace=False)] = False
    at = np.array([0, 1, 5, 40, 100, 150, 198, 199])
    at = at[valid[at]]
    trials = 4000
    noise = rng.normal(size=(len(t), trials))
    smoothed, gain = local_quadratic(t, noise, valid, WINDOW_S, at)
    measured = smoothed.std(axis=1)
    # The standard error of a standard deviation from n trials is sigma / sqrt(2n) (~1.1 %).
    np.testing.assert_allclose(measured, gain, rtol=0.05)
    # In the interior, ~20 samples: about sqrt(9/(4*20)) for a centred quadratic; far below 1.
    assert np.all(gain[(t[at] > 0.2) & (t[at] < 1.8)] < 0.45)
    # At the ends the window is one-sided: the extrapolated centre is noisier.
    assert gain[0] > gain[len(at) // 2]


def test_long_recording_stays_exact():
    """Two minutes at 200 Hz: the window sums must not lose the quadratic to rounding."""
    t = np.arange(0.0, 120.0, 1.0 / 200.0)
    tau = t - 60.0
    y = np.column_stack([0.5 + 0.01 * tau - 1e-4 * tau**2, 0.2 - 0.004 * tau, np.full_like(t, 1.5)])  # m
    window_s = 0.203  # window edges between samples: 41 samples in every interior window
    smoothed, gain = local_quadratic(t, y, np.ones(len(t), bool), window_s)
    np.testing.assert_allclose(smoothed, y, atol=1e-9)
    interior = slice(40, -40)
    # Every interior gain is the same, about 0.23 (numpy's value for 41 samples).
    _, expected = polyfit_centre(t, y[:, 0], np.ones(len(t), bool), window_s, len(t) // 2)
    np.testing.assert_allclose(gain[interior], expected, rtol=1e-6)


def test_evaluation_rows_every_quarter_window():
    t = np.arange(0.0, 5.0, 0.005)  # 200 Hz, window 0.2 s: every 0.05 s = 10 samples
    rows = evaluation_rows(t, WINDOW_S)
    np.testing.assert_array_equal(rows, np.r_[np.arange(0, 1000, 10), 999])  # the last sample too


@pytest.mark.parametrize("rate_hz, duration_s", [(10.0, 3.0), (20.0, 5.0), (12.5, 6.0), (20.0, 2.5)])
def test_evaluation_rows_every_sample_when_slow(rate_hz, duration_s):
    # At or below 20 Hz a quarter window (0.05 s) is no more than one sample: every sample counts,
    # none skipped by rounding of the grid times (times as the simulator makes them).
    t = np.arange(int(round(duration_s * rate_hz)) + 1) / rate_hz
    np.testing.assert_array_equal(evaluation_rows(t, WINDOW_S), np.arange(len(t)))


def test_evaluation_rows_irregular_times_are_spread():
    rng = np.random.default_rng(4)
    t = np.sort(rng.uniform(0.0, 10.0, 3000))
    rows = evaluation_rows(t, WINDOW_S)
    assert np.all(np.diff(rows) > 0) and rows[0] == 0 and rows[-1] <= len(t) - 1
    spacing = np.diff(t[rows])
    assert np.median(spacing) == pytest.approx(0.05, rel=0.1)
    assert spacing.max() < 0.1


@pytest.mark.parametrize("every, offset", [(10, 0), (10, 5), (2, 0), (3, 1)])
def test_evaluation_rows_are_rows_with_data_even_when_gaps_fall_on_the_grid(every, offset):
    """Blanks on every 10th row at 200 Hz are the grid itself: the nearest rows with
    data are taken instead, still one every quarter window."""
    t = np.arange(0.0, 5.0, 0.005)
    valid = np.ones(len(t), dtype=bool)
    valid[offset::every] = False
    rows = evaluation_rows(t, WINDOW_S, valid)
    assert valid[rows].all() and np.all(np.diff(rows) > 0)
    spacing = np.diff(t[rows])
    assert np.median(spacing) == pytest.approx(0.05, rel=0.11) and spacing.max() < 0.06
    assert len(rows) == pytest.approx(len(evaluation_rows(t, WINDOW_S)), abs=2)


def test_evaluation_rows_without_rows_with_data():
    t = np.arange(0.0, 1.0, 0.005)
    assert len(evaluation_rows(t, WINDOW_S, np.zeros(len(t), dtype=bool))) == 0
