"""Candidate.once: what the checks and metrics derive from a plan (the pull cone, the turn in the
hand, the hand's turn) is derived once, equals a fresh derivation, and a candidate changed by
dataclasses.replace derives its own."""

from dataclasses import replace

import numpy as np
from candidates import door_candidate

from execute.checks.pull_cone import derive_cone, derive_turn_in_hand, plan_cone, turn_in_hand


def test_the_kept_cone_and_turn_equal_a_fresh_derivation_and_are_derived_once(panda):
    candidate = door_candidate(panda)
    cone, turn = plan_cone(candidate), turn_in_hand(candidate)
    fresh_cone, fresh_turn = derive_cone(candidate), derive_turn_in_hand(candidate)
    np.testing.assert_array_equal(turn, fresh_turn)
    np.testing.assert_array_equal(cone.angle, fresh_cone.angle)
    np.testing.assert_array_equal(cone.turning, fresh_cone.turning)
    assert (cone.sweep, cone.mu) == (fresh_cone.sweep, fresh_cone.mu)
    assert plan_cone(candidate) is cone and turn_in_hand(candidate) is turn


def test_a_replaced_candidate_derives_its_own(panda):
    candidate = door_candidate(panda)
    turn = turn_in_hand(candidate)
    R_handle = candidate.problem.btask.R_handle
    with_handle = R_handle @ R_handle[0].T @ candidate.fine.R[0]   # the hand turns with the handle
    changed = replace(candidate, fine=replace(candidate.fine, R=with_handle))
    np.testing.assert_array_equal(turn_in_hand(changed), derive_turn_in_hand(changed))
    assert np.ptp(turn) > 1.0 and np.ptp(turn_in_hand(changed)) < 1e-6   # the still hand's 90 deg, then none


def test_the_kept_hand_turn_equals_a_fresh_one_and_the_metrics_report_it(panda):
    from execute.checks.slip_hand import derive_slip_axis_turn, slip_axis_turn
    from execute.metrics import slip_metrics

    candidate = door_candidate(panda)
    turn, axis = slip_axis_turn(candidate)
    fresh_turn, fresh_axis = derive_slip_axis_turn(candidate)
    np.testing.assert_array_equal(turn, fresh_turn)
    np.testing.assert_array_equal(axis, fresh_axis)
    assert slip_metrics(candidate)["hand_turn_deg"] == float(np.degrees(np.ptp(fresh_turn)))
