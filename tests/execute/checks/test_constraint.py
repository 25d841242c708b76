"""ConstraintCheck: the first sample off the tolerances fails, with the cause; a path on them passes."""

import math
from dataclasses import replace

import numpy as np
import pytest
from candidates import door_candidate

from execute.checks.constraint import ConstraintCheck, meets_tolerances_without_step_limit


@pytest.fixture(scope="module")
def candidate(panda):
    return door_candidate(panda)


def test_a_path_within_the_tolerances_passes(candidate):
    fine = candidate.fine
    assert fine.position_error.max() <= 2e-3 and fine.orientation_error.max() <= math.radians(1.0)
    assert ConstraintCheck().failures(candidate) == []


def test_the_first_sample_off_the_path_fails_with_its_error(candidate):
    position_error = candidate.fine.position_error.copy()
    position_error[[120, 300]] = [5e-3, 9e-3]   # 5 mm and 9 mm off, against 2 mm
    off = replace(candidate, fine=replace(candidate.fine, position_error=position_error))
    [failure] = ConstraintCheck().failures(off)
    assert failure.sample == 120
    assert failure.position_error_mm == pytest.approx(5.0)
    assert failure.t == pytest.approx(candidate.t[120])
    assert failure.why  # the diagnosis's cause, in words


def test_the_orientation_off_fails_too(candidate):
    orientation_error = candidate.fine.orientation_error.copy()
    orientation_error[200] = math.radians(2.0)
    off = replace(candidate, fine=replace(candidate.fine, orientation_error=orientation_error))
    [failure] = ConstraintCheck().failures(off)
    assert failure.sample == 200 and failure.orientation_error_deg == pytest.approx(2.0)
    assert failure.why.startswith("the orientation rule")   # position within: the rule is the cause


def test_the_counterfactual_retracks_a_path_that_meets_the_tolerances(candidate):
    # The path is feasible as planned, so tracked again with no step bound it is too.
    assert meets_tolerances_without_step_limit(candidate, int(np.max(candidate.fine.knots[:5])))
