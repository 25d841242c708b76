"""Tests of recognize.simulation.sensors on their own: dropouts, glitches, noise
and masking as their docstrings state them, counted here (the same effects
seen through whole demonstrations are in test_simulate.py)."""

import numpy as np
import pytest

from recognize.exceptions import RecognizeError
from recognize.simulation import sensors
from recognize.simulation.scenario import Noise


def _runs(mask):
    """Lengths of the runs of True in ``mask``."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)


@pytest.mark.parametrize("fraction", [0.0, 0.03, 0.1, 0.5])
def test_dropouts_are_the_fraction_asked_for_in_single_rows_and_short_runs(fraction):
    n = 2000
    missing = sensors.dropout_mask(n, fraction, np.random.default_rng(1))
    assert missing.dtype == bool and missing.shape == (n,)
    assert missing.sum() == round(fraction * n)
    runs = _runs(missing)
    if fraction:
        assert (runs == 1).any() and (runs > 1).any()
        assert np.median(runs) <= 8  # runs of 1-8 rows (dense dropouts merge some)
    if 0 < fraction <= 0.1:
        assert runs.max() <= 2 * 8  # sparse: at most two runs touch


def test_glitches_fall_between_two_valid_rows_that_are_no_glitch():
    rng = np.random.default_rng(2)
    missing = sensors.dropout_mask(500, 0.1, rng)
    rows = sensors.glitch_rows(missing, 30, rng)
    assert len(rows) == len(set(rows)) == 30 and np.all(np.diff(rows) > 1)  # sorted, never adjacent
    assert rows.min() >= 2 and rows.max() <= 497
    assert not missing[rows].any() and not missing[rows - 1].any() and not missing[rows + 1].any()


def test_glitches_without_room_are_refused():
    missing = np.ones(40, dtype=bool)
    missing[10:13] = False  # room for one
    assert sensors.glitch_rows(missing, 1, np.random.default_rng(0)).tolist() == [11]
    with pytest.raises(RecognizeError, match="glitches: no room for 2"):
        sensors.glitch_rows(missing, 2, np.random.default_rng(0))


def test_position_jumps_are_several_centimetres_in_all_directions():
    jumps = sensors.position_jumps(4000, np.random.default_rng(3))
    lengths = np.linalg.norm(jumps, axis=1)
    assert lengths.min() >= 0.03 and lengths.max() <= 0.08
    directions = jumps / lengths[:, None]
    np.testing.assert_allclose(directions.mean(axis=0), 0.0, atol=0.05)  # no preferred direction


def test_wrench_noise_is_the_force_or_moment_sigma_by_column_name():
    n = 20000
    columns = {name: np.full(n, 2.0) for name in ("left_fx", "left_mz", "right_fy", "right_mx", "fz", "my")}
    noisy = sensors.add_wrench_noise(columns, Noise(force_N=0.3, moment_Nm=0.01), np.random.default_rng(4))
    for name, values in noisy.items():
        sigma = 0.01 if name.split("_")[-1].startswith("m") else 0.3
        assert np.std(values) == pytest.approx(sigma, rel=0.03), name
        assert np.mean(values) == pytest.approx(2.0, abs=4 * sigma / np.sqrt(n)), name
    np.testing.assert_array_equal(columns["fz"], 2.0)  # the input is left alone


def test_masked_rows_are_nan_in_every_column_and_the_input_is_kept():
    columns = {"a": np.arange(5.0), "b": np.arange(5.0) * 2}
    missing = np.array([False, True, False, False, True])
    out = sensors.masked(columns, missing)
    for name in columns:
        assert np.isnan(out[name][missing]).all()
        np.testing.assert_array_equal(out[name][~missing], columns[name][~missing])
    assert not np.isnan(columns["a"]).any()
