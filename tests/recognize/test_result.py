"""Tests of recognize.result: the numbers it derives for the result's extras."""

import numpy as np
import pytest

from recognize.result import _rms_rows


def test_rms_of_each_row_over_its_finite_entries():
    rng = np.random.default_rng(2)
    rows = rng.normal(size=(4, 50))
    rows[1, ::3] = np.nan
    rows[2] = np.nan
    got = _rms_rows(rows)
    for row, value in zip(rows, got):
        finite = row[np.isfinite(row)]
        if finite.size == 0:
            assert value is None
        else:
            assert value == pytest.approx(np.sqrt(np.mean(finite**2)), rel=1e-14)
    assert isinstance(got[0], float)
