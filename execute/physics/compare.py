"""``slipkit compare --physics``: the comparison's plans tried in physics, and a recommendation
made only among the strategies that also succeed there.

Every feasible, applicable plan of a comparison (:mod:`execute.compare`) is rolled out in
hand mode (:func:`execute.physics.trial.rollout`); the table gains the verdict,
the mechanism's error and the handle's turn in the hand against the plan; the
recommendation is the comparison's own rule (:func:`execute.compare.recommend`)
applied to the strategies that succeed in physics.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class PhysicsComparison:
    rollouts: dict            # strategy -> Rollout (feasible plans only)
    recommended: str | None
    reason: str

    def rows(self, strategies) -> list:
        def cell(strategy, text):
            answer = self.rollouts.get(strategy)
            return "-" if answer is None else text(answer)

        rows = [
            ("physics (hand mode)", lambda a: "ok" if a.success else "FAILS"),
            ("mechanism error max", lambda a: f"{a.figures['coordinate']['error_max']:.3g} "
                                              f"{a.figures['coordinate']['unit']}"),
            ("handle turn in hand vs plan (deg)", lambda a: f"{a.figures['turn_in_hand_deg']['error_max']:.1f}"),
            ("grasp", lambda a: "lost" if a.figures["grasp_lost"] else "held"),
        ]
        return [(label, {s: cell(s, text) for s in strategies}) for label, text in rows]

    def text(self, strategies) -> str:
        table = [["", *strategies]] + [[label, *[cells[s] for s in strategies]] for label, cells in self.rows(strategies)]
        widths = [max(len(row[i]) for row in table) for i in range(len(table[0]))]
        lines = ["  ".join(t.ljust(w) if i == 0 else t.rjust(w) for i, (t, w) in enumerate(zip(row, widths)))
                 for row in table]
        for strategy, answer in self.rollouts.items():
            if not answer.success:
                lines.append(f"{strategy}: fails in physics: {'; '.join(answer.reasons)}")
        lines.append(f"recommended with physics: {self.recommended or 'none'}: {self.reason}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {"recommended": self.recommended, "reason": self.reason,
                "rollouts": {s: a.to_dict(series=False) for s, a in self.rollouts.items()}}


def with_physics(comparison, result: dict, settings=None, source: str = "result") -> PhysicsComparison:
    """Roll out ``comparison``'s feasible plans and recommend among those that succeed."""
    from execute.compare import recommend
    from execute.physics.trial import rollout

    rollouts = {s: rollout(result, trajectory.to_dict(), "hand", settings, source=source,
                           trajectory_source=f"<{s} plan>")
                for s, trajectory in comparison.trajectories.items()
                if trajectory.feasible and s in comparison.applicable}
    passing = {s: comparison.trajectories[s] for s, answer in rollouts.items() if answer.success}
    interaction = result.get("interaction") if isinstance(result, dict) else result.interaction
    if not passing:
        return PhysicsComparison(rollouts, None, "no feasible strategy succeeds in physics")
    choice, reason = recommend(passing, comparison.applicable, interaction)
    if choice is None:
        return PhysicsComparison(rollouts, None, "no applicable strategy succeeds in physics")
    reason += "; succeeds in physics"
    failing = [s for s in rollouts if s not in passing]
    if failing:
        reason += f"; {', '.join(failing)} fails in physics"
    return PhysicsComparison(rollouts, choice, reason)
