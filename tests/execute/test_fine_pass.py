"""The fine pass: its poses and errors are those of its joint path by independent FK; the path meets the
knots' QP steps; where samples miss, refinement adds knots; without the full-rate pass it stops short."""

import math
from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
from candidates import door_candidate

from execute.fine_pass import fine_pass


@pytest.fixture(scope="module")
def candidate(panda):
    return door_candidate(panda, environment=False)


def test_poses_and_errors_are_those_of_the_joint_path(candidate, panda):
    fine, btask = candidate.fine, candidate.problem.btask
    data = panda.model.createData()
    for k in range(0, len(fine.Q), 37):
        pin.framesForwardKinematics(panda.model, data, fine.Q[k])
        tool = data.oMf[panda.tool_frame_id]
        assert np.allclose(fine.P[k], tool.translation, atol=1e-12)
        assert np.allclose(fine.R[k], tool.rotation, atol=1e-12)
        assert fine.position_error[k] == pytest.approx(np.linalg.norm(tool.translation - btask.positions[k]))
    assert fine.position_error.max() <= 2e-3 and fine.orientation_error.max() <= math.radians(1.0)


def test_the_path_passes_through_the_qp_steps_at_the_knots(candidate):
    fine = candidate.fine
    assert fine.knots[0] == 0 and fine.knots[-1] == len(fine.Q) - 1 and np.all(np.diff(fine.knots) > 0)
    assert np.allclose(fine.Q[fine.knots], fine.tracked.Q, atol=1e-12)
    assert fine.qp_steps >= len(fine.knots) - 1
    assert fine.limited.shape == (len(fine.Q),)


def test_tighter_tolerances_refine_the_knots(candidate):
    problem = candidate.problem
    tight = replace(problem.settings, position_tol=0.2e-3)
    tight_problem = replace(problem, settings=tight)   # its ik: the solver for the tight tolerances
    full = fine_pass(tight_problem, candidate.start.q, candidate.targets, full_rate=True)
    short = fine_pass(tight_problem, candidate.start.q, candidate.targets, full_rate=False)
    assert len(full.knots) > len(candidate.fine.knots)
    assert len(short.knots) < len(short.Q)   # no QP per sample without the full-rate pass
    assert full.position_error.max() <= short.position_error.max() + 1e-12


def test_the_fine_pass_tracks_to_its_targets_where_the_arm_can_and_is_judged_by_the_tolerances(candidate):
    # The door is easy for the Panda: every sample within the tracking targets (a quarter of the
    # tolerances), by more knots than tracking to the tolerances themselves needs; those knots leave
    # samples beyond the targets that the tolerances accept, with no QP per sample.
    problem = candidate.problem
    settings = problem.settings
    fine = candidate.fine
    assert fine.position_error.max() <= settings.tracking_position_m
    assert fine.orientation_error.max() <= math.radians(settings.tracking_orientation_deg)
    loose = replace(problem, settings=replace(settings, tracking_position_m=settings.position_tol,
                                              tracking_orientation_deg=settings.orientation_tol_deg))
    old = fine_pass(loose, candidate.start.q, candidate.targets, full_rate=True)
    assert len(old.knots) < len(fine.knots) < len(fine.Q)
    assert old.position_error.max() > settings.tracking_position_m or old.orientation_error.max() > math.radians(
        settings.tracking_orientation_deg)
    assert old.position_error.max() <= settings.position_tol and old.orientation_error.max() <= math.radians(
        settings.orientation_tol_deg)
