"""execute.physics.compare: the recommendation made only among strategies that succeed in physics."""

from __future__ import annotations

from dataclasses import dataclass

from execute.physics.compare import with_physics
from execute.trajectory import Trajectory


@dataclass
class Comparison:
    trajectories: dict
    applicable: tuple


def called_feasible(plan: dict) -> Trajectory:
    """``plan`` as the planner called it before it kept the pull's cone (execute.pull_cone):
    the toaster's slip plan, feasible but for the cone."""
    assert all(f["why"].startswith("the pull on the turning handle") for f in plan["infeasible"])
    return Trajectory.from_dict({**plan, "feasible": True, "infeasible": []})


def test_a_strategy_that_fails_in_physics_is_not_recommended(toaster):
    trajectories = {"rigid": Trajectory.from_dict(toaster["rigid"]), "slip": called_feasible(toaster["slip"])}
    physics = with_physics(Comparison(trajectories, ("rigid", "slip")), toaster["result"])
    # the planner alone would recommend slip (what the person did); its rollout loses the handle
    assert not physics.rollouts["slip"].success and physics.rollouts["rigid"].success
    assert physics.recommended == "rigid"
    assert "slip fails in physics" in physics.reason
    text = physics.text(["rigid", "slip"])
    assert "FAILS" in text and "recommended with physics: rigid" in text
    assert physics.to_dict()["rollouts"]["slip"]["success"] is False


def test_none_is_recommended_when_every_plan_fails_in_physics(toaster):
    only_slip = {"slip": called_feasible(toaster["slip"])}
    physics = with_physics(Comparison(only_slip, ("slip",)), toaster["result"])
    assert physics.recommended is None and "no feasible strategy succeeds in physics" in physics.reason
