"""execute.physics.sweep: the grip window measured against the planner's formulas."""

from __future__ import annotations

import pytest

from execute.physics.formulas import holding_force_N, turning_force_N
from execute.physics.sweep import _boundary, sweep_grip


def test_the_boundary_is_the_least_factor_that_passes():
    calls = []

    def outcome(factor):
        calls.append(factor)
        return factor >= 0.7

    found = _boundary(outcome, (0.1, 0.5, 1.0, 2.0), bisections=8)
    assert found == pytest.approx(0.7, rel=0.01)
    assert _boundary(lambda factor: False, (0.1, 1.0), 3) is None
    assert _boundary(lambda factor: True, (0.1, 1.0), 3) == 0.1


def test_the_formulas_are_the_planners():
    # execute.grip: N_slip = s f_t / (2 mu), N_turn = sqrt(f_t^2 + (tau / r)^2) / (2 mu)
    import numpy as np

    from execute.grip import GripSettings, grip_profile

    settings = GripSettings(mu=0.6, handle_mass_kg=0.0)
    t = np.linspace(0, 1, 11)
    profile = grip_profile("slip", t, np.zeros((11, 3)), None, settings)
    assert profile.force_N[0] == pytest.approx(settings.safety_factor * holding_force_N(10.0, 0.6))
    assert profile.turn_limit_N[0] == pytest.approx(turning_force_N(10.0, 0.3, 0.015, 0.6))


def test_the_rigid_toaster_plan_holds_above_the_formulas_holding_force(toaster):
    """A rigid grasp of the door passes the 10 N load by friction: the grasp holds
    from about f_t / (2 mu) up (the planner's formula, without its safety factor)."""
    sweep = sweep_grip(toaster["result"], toaster["rigid"], grid=(0.2, 0.5, 1.0), bisections=2)
    assert 0.8 <= sweep["holding_ratio"] <= 1.25
    assert sweep["turning_N"] is None                   # a rigid plan has no turning boundary
    assert sweep["creep"]["speed_mm_s"] < 0.1
    lost = [run for run in sweep["runs"] if run["grasp_lost"]]
    assert lost and max(run["factor"] for run in lost) < min(r["factor"] for r in sweep["runs"] if not r["grasp_lost"])
