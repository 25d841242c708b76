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
    # Slip is infeasible from every placement planned; that must not cost rigid its placement.
    assert len(comparison.placements) == 3
    assert all(p.time_scales["slip"] is None for p in comparison.placements)
    assert comparison.placements[comparison.chosen].time_scales["rigid"] is not None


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


def test_no_base_placement_to_compare_from_is_an_error(door_result):
    from execute.exceptions import ExecuteError

    with pytest.raises(ExecuteError, match="door: no base placement to compare the strategies from"):
        compare(door_result(duration=1.0), load_arm("panda"), source="door", world_T_bases=[])


def test_infeasible_everywhere_recommends_nothing(door_result):
    settings = PlanSettings(world_T_base=pin.SE3(np.eye(3), np.array([5.0, 0, 0])))
    result = compare(door_result(duration=1.0), load_arm("panda"), settings)
    assert result.recommended is None and "no applicable strategy" in result.reason
    assert applicable_strategies(None) == ("rigid", "slip", "free")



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


@pytest.fixture(scope="module")
def two_placements(door_result):
    """The pull-bar slip door opened in 1 s, and the placement search's first two base
    placements for rigid and slip, each planned on its own (``plan`` with the base given):
    (result, settings, [(world_T_base, {strategy: trajectory})] worse placement first)."""
    from dataclasses import replace
    from itertools import islice

    from execute.placement import placements
    from execute.planner import plan, prepare

    arm = load_arm("panda")
    settings = PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=PULL_BAR_STANDOFF_M))
    result = door_result(duration=1.0, **SLIP_DOOR)
    _, prepared, cache, task, environment = prepare(result, arm, settings, None, "door")
    found = [pose for pose, _ in islice(placements(task, cache, ["rigid", "slip"], prepared, environment), 2)]
    planned = [(pose, {s: plan(result, arm, s, replace(settings, world_T_base=pose), cache=cache)
                       for s in ("rigid", "slip")}) for pose in found]
    planned.sort(key=lambda item: -max(tr.time_scale for tr in item[1].values()))
    return result, settings, planned


def test_the_shared_placement_is_the_one_whose_slowest_plan_keeps_the_pace_best(two_placements):
    """Two real placements: from the one given first, one strategy's plan is much slower (its slowest
    plan more than 5 % slower than the other placement's slowest), so the pace, not the margin or the
    order, decides: the comparison shares the other, whichever order they come in, and its table and
    recommendation are that placement's plans and the rule applied to them."""
    from execute.compare import PACE_TOLERANCE

    result, settings, planned = two_placements
    (worse, worse_plans), (better, better_plans) = planned
    assert all(tr.feasible for _, plans in planned for tr in plans.values())
    slowest = [max(tr.time_scale for tr in plans.values()) for _, plans in planned]
    assert slowest[0] > PACE_TOLERANCE * slowest[1]          # the premise: the pace decides
    for order in ([worse, better], [better, worse]):
        comparison = compare(result, load_arm("panda"), settings, strategies=("rigid", "slip"), world_T_bases=order)
        assert comparison.chosen == order.index(better) and len(comparison.placements) == 2
        for strategy, trajectory in comparison.trajectories.items():
            assert np.allclose(trajectory.world_T_base.homogeneous, better.homogeneous)
            assert trajectory.time_scale == pytest.approx(better_plans[strategy].time_scale, rel=1e-9)
            assert trajectory.metrics["placement"]["shared"] == {"planned": 2, "chosen": comparison.chosen}
        # The recommendation follows the table: the fastest feasible plan and those within 5 % of it,
        # then the demonstrated interaction (slip) among them.
        scales = {s: tr.time_scale for s, tr in comparison.trajectories.items()}
        paced = {s for s, scale in scales.items() if scale <= PACE_TOLERANCE * min(scales.values())}
        assert comparison.recommended == ("slip" if "slip" in paced else min(scales, key=scales.get))
        rows = dict(comparison.rows())
        assert rows["time scale"] == {s: f"{scale:.2f}" for s, scale in scales.items()}
        assert f"shared base placement #{comparison.chosen + 1} of 2 planned" in str(comparison)
        assert f"rigid {worse_plans['rigid'].time_scale:.2f}x" in str(comparison)


def test_placements_equally_paced_share_the_one_with_the_larger_joint_limit_margin(two_placements):
    """Within 5 % of the best pace, the joint-limit margin decides (the same real plans, the worse
    one's time scales brought within the tolerance: a margin the pace does not weigh)."""
    from dataclasses import replace

    from execute.compare import PlacementSummary, shared_placement

    def shared(*planned):
        return shared_placement([PlacementSummary.of(p, ("rigid", "slip")) for p in planned])

    _, _, planned = two_placements
    (_, worse_plans), (_, better_plans) = planned
    margins = [min(tr.metrics["joint_limit_margin_min_rad"] for tr in plans.values()) for _, plans in planned]
    slowest = max(tr.time_scale for tr in better_plans.values())
    paced_worse = {s: replace(tr, time_scale=min(tr.time_scale, 1.04 * slowest)) for s, tr in worse_plans.items()}
    expected = 0 if margins[0] > margins[1] else 1
    assert shared(paced_worse, better_plans) == expected
    assert margins[0] != margins[1]
    # An infeasible strategy: the placement where more are feasible, whatever their pace.
    refused = {**better_plans, "slip": replace(better_plans["slip"], feasible=False)}
    assert shared(refused, worse_plans) == 1
