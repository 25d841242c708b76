"""PlanSettings: frozen, its defaults the documented ones, and a plan keeps to the tolerances it is given."""

import dataclasses

import pytest
from candidates import BASE, DOOR

from execute.environment import EnvironmentSettings
from execute.grip import GripSettings
from execute.planner import plan
from execute.settings import PlanSettings


def test_defaults_are_the_documented_ones_and_settings_are_frozen():
    settings = PlanSettings()
    assert (settings.rate_hz, settings.position_tol, settings.orientation_tol_deg,
            settings.max_time_scale, settings.world_T_base) == (100.0, 2e-3, 1.0, 10.0, None)
    assert settings.grip == GripSettings() and settings.environment_settings == EnvironmentSettings()
    with pytest.raises(dataclasses.FrozenInstanceError):
        settings.position_tol = 1e-3


def test_a_plan_keeps_to_the_tolerance_it_is_given(door_result, panda):
    # the still hand: from this base the bounded slip hand meets a joint limit, and a plan that
    # fails there is not held to any tolerance
    settings = PlanSettings(world_T_base=BASE, position_tol=1e-3, orientation_tol_deg=0.5, bounded_slip=False)
    metrics = plan(door_result(**DOOR), panda, "slip", settings).metrics
    assert metrics["position_tolerance_mm"] == pytest.approx(1.0)
    assert metrics["orientation_tolerance_deg"] == pytest.approx(0.5)
    assert metrics["position_error_max_mm"] <= 1.0 and metrics["orientation_rule_error_max_deg"] <= 0.5


def test_the_rate_sets_the_samples(door_result, panda):
    trajectory = plan(door_result(**DOOR, duration=1.0), panda, "slip",
                      PlanSettings(world_T_base=BASE, rate_hz=50.0))
    assert len(trajectory.t) == 51
