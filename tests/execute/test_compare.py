"""Comparing strategies from one placement: the table and the recommendation."""


import numpy as np
import pinocchio as pin
import pytest
from conftest import PULL_BAR_STANDOFF_M, SLIP_DOOR

from execute.compare import applicable_strategies, compare
from execute.environment import EnvironmentSettings
from execute.planner import PlanSettings
from robots.arms import load_arm


@pytest.fixture(scope="module")
def comparison(door_result):
    return compare(door_result(duration=2.0), load_arm("panda"))


@pytest.fixture(scope="module")
def slip_door_comparison(door_result):
    """A door slip can open (conftest.SLIP_DOOR, on a pull bar)."""
    settings = PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=PULL_BAR_STANDOFF_M))
    return compare(door_result(duration=2.0, **SLIP_DOOR), load_arm("panda"), settings)


def test_all_strategies_share_one_base_placement(comparison):
    bases = [tr.world_T_base for tr in comparison.trajectories.values()]
    assert all(np.allclose(b.homogeneous, bases[0].homogeneous) for b in bases)
    assert set(comparison.trajectories) == {"rigid", "slip", "free"}


def test_table_rows_come_from_the_trajectories(comparison):
    text = str(comparison)
    rows = dict(comparison.rows())
    for strategy, trajectory in comparison.trajectories.items():
        turn = trajectory.metrics.get("hand_turn_deg")   # none where no start was found
        assert rows["hand turn (deg)"][strategy] == ("-" if turn is None else f"{turn:.1f}")
    assert rows["hand turn (deg)"]["rigid"] == "90.0"
    # A slip result: free is planned and shown, but not offered, and the table says why.
    assert text.splitlines()[0].split()[-1] == "free*" and "n/a" not in text
    assert "*free: planned to compare, never recommended: a handle held across the fingers" in text


def test_recommends_the_demonstrated_slip_when_feasible(slip_door_comparison):
    assert slip_door_comparison.recommended == "slip" and "what the person did" in slip_door_comparison.reason


def test_a_door_slip_cannot_open_gets_rigid_and_says_why(comparison):
    """The 90 deg door sweeps the pull 90 deg past a still hand's finger travel, beyond
    2 atan(mu) = 60 deg (physics loses a still hand's grasp, tests/execute/physics/test_pull_cone.py):
    the slip hand must turn by the cone's schedule, and the handle turn 2 alpha in the fingers, so
    the door leaf 5 cm behind the handle swings into the Panda's hand from every grasp the cone
    allows; before issue 16's first change, slip was recommended here."""
    why = ("every grasp that keeps the pull on the turning handle within the friction cone puts panda_")
    assert not comparison.trajectories["slip"].feasible
    assert comparison.trajectories["slip"].infeasible_reason.startswith(why)
    assert "against the door leaf" in comparison.trajectories["slip"].infeasible_reason
    assert comparison.recommended == "rigid" and comparison.reason.endswith("slip infeasible")
    assert comparison.reason.startswith("feasible, the only one that is")  # not a margin it never weighed
    assert f"slip: infeasible: {why}" in str(comparison)


def test_the_recommendation_says_the_pace_as_it_is():
    from execute.compare import pace_text

    assert pace_text(1.0) == pace_text(1.004) == "at the demonstrated pace"   # never "1.00x slower"
    assert pace_text(1.5) == "taking 1.50 times the demonstrated time"


def test_recommendation_names_the_pace(slip_door_comparison):
    comparison = slip_door_comparison
    chosen = comparison.trajectories[comparison.recommended]
    assert f"{chosen.time_scale:.2f}" != "1.00" or "at the demonstrated pace" in comparison.reason
    assert "slower than demonstrated" not in comparison.reason
    # The slip recommendation says whose turn it is compared with.
    turns = {s: round(tr.metrics["hand_turn_deg"]) for s, tr in comparison.trajectories.items()}
    assert f"the hand turns {turns['slip']} deg, where rigid turns it {turns['rigid']} deg" in comparison.reason


def test_infeasible_everywhere_recommends_nothing(door_result):
    settings = PlanSettings(world_T_base=pin.SE3(np.eye(3), np.array([5.0, 0, 0])))
    result = compare(door_result(duration=1.0), load_arm("panda"), settings)
    assert result.recommended is None and "no applicable strategy" in result.reason
    assert applicable_strategies(None) == ("rigid", "slip", "free")



def test_a_strategy_infeasible_everywhere_does_not_cost_the_others_their_placement(monkeypatch, door_result):
    """Placements planned in turn: none makes rigid and slip both feasible (slip on a door it
    cannot open); the comparison keeps the first from which the most are, not the first tried."""
    from types import SimpleNamespace

    import execute.compare as module

    feasible_at = {0: set(), 1: {"rigid"}, 2: set()}       # placement index -> feasible strategies

    def fake_plan_task(task, cache, strategy, world_T_base, *args, **kwargs):
        return SimpleNamespace(feasible=strategy in feasible_at[world_T_base], time_scale=1.0,
                               metrics={"placement": world_T_base, "joint_limit_margin_min_rad": 0.1,
                                        "hand_turn_deg": 0.0})

    monkeypatch.setattr(module, "placements", lambda *args, **kwargs: iter([(i, {}) for i in range(3)]))
    monkeypatch.setattr(module, "plan_task", fake_plan_task)
    monkeypatch.setattr(module, "checked_against_result", lambda trajectory, *args: trajectory)
    comparison = compare(door_result(duration=1.0), load_arm("panda"), strategies=("rigid", "slip"))
    assert {s: tr.metrics["placement"] for s, tr in comparison.trajectories.items()} == {"rigid": 1, "slip": 1}
    assert comparison.recommended == "rigid"


def test_a_recommendation_the_pace_decides_says_so(comparison):
    """Two feasible plans, only one within 5 % of the faster pace and not the demonstrated one: the
    reason is the pace, with the other's, not the joint-limit margin (which was never weighed)."""
    from dataclasses import replace

    from execute.compare import recommend

    rigid = comparison.trajectories["rigid"]
    slow = replace(rigid, strategy="slip", time_scale=1.38)
    choice, reason = recommend({"rigid": replace(rigid, time_scale=1.01), "slip": slow}, ("rigid", "slip"), "free")
    assert choice == "rigid"
    assert reason.startswith("feasible, it keeps the demonstrated pace best (slip taking 1.38 times the demonstrated time)")
    assert "margin" not in reason
