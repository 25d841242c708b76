"""Plan several strategies for one result from the same base placement, and compare them.

Which strategies are applicable: ``rigid`` and ``slip`` always (a parallel
gripper can hold a cylindrical handle firmly or let it roll), ``free`` only when
the recognized interaction is ``free`` or unknown (the handle then turns in
every direction, a knob or a pivoting grasp, which a cylinder held across the
fingers does not allow). All three are planned and shown; the recommendation is
made among the applicable ones:

1. only feasible plans (a slip plan is feasible only where the pull on the turning handle
   stays within atan(mu) of the finger travel, :mod:`execute.pull_cone`: for a door
   opening more than 2 atan(mu), or a crank, the slip hand turns by the cone's schedule,
   :mod:`execute.slip_schedule`, and is refused where that hand meets the door leaf);
2. the one that keeps the demonstrated pace best (smallest time scale, within 5 %);
3. then the demonstrated interaction, if it is among them;
4. then the largest joint-limit margin.

The base placement they share is chosen for all of them (:func:`shared_placement`):
every strategy is planned from each of the search's first ``placement_attempts``
placements, and the one where the most applicable strategies are feasible and the
slowest of them keeps the demonstrated pace best (within 5 %), then the largest
joint-limit margin, is kept. The table shows that placement's plans; the line under
it what the others came to.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from execute.constraint_check import checked_against_result
from execute.exceptions import ExecuteError
from execute.placement import placements
from execute.planner import plan_task, prepare
from execute.planner_cache import PlannerCache
from execute.settings import PlanSettings
from slipkit.core.result import Result
from slipkit.core.vocabulary import STRATEGIES


@dataclass
class Comparison:
    trajectories: dict          # strategy -> Trajectory
    applicable: tuple
    recommended: str | None
    reason: str
    placement_time_s: float
    placements: list            # PlacementSummary per base placement planned, in the order planned
    chosen: int                 # the index of the shared one (shared_placement)

    def rows(self):
        """(label, {strategy: text}) rows of the table."""
        def cell(trajectory, key, fmt, scale=1.0):
            value = trajectory.metrics.get(key)
            return "-" if value is None else fmt.format(value * scale)

        def grip(trajectory):
            g = trajectory.metrics.get("grip_force_N")
            return "-" if not g else f"{g['min_N']:.1f}-{g['max_N']:.1f}"

        rows = [
            ("feasible", lambda tr: "yes" if tr.feasible else "NO"),
            ("position error max (mm)", lambda tr: cell(tr, "position_error_max_mm", "{:.3f}")),
            ("orientation error max (deg)",
             lambda tr: cell(tr, "orientation_rule_error_max_deg", "{:.3f}")),
            ("hand turn (deg)", lambda tr: cell(tr, "hand_turn_deg", "{:.1f}")),
            ("joint path length (rad)", lambda tr: cell(tr, "joint_path_length_rad", "{:.2f}")),
            ("peak joint speed / limit", lambda tr: cell(tr, "peak_speed_fraction", "{:.2f}")),
            ("time scale", lambda tr: cell(tr, "time_scale", "{:.2f}")),
            ("joint-limit margin min (rad)", lambda tr: cell(tr, "joint_limit_margin_min_rad", "{:.3f}")),
            ("manipulability min", lambda tr: cell(tr, "manipulability_min", "{:.4f}")),
            ("grip force (N)", grip),
            ("planning time (ms)", lambda tr: cell(tr, "planning_time_s", "{:.1f}", 1e3)),
        ]
        return [(label, {s: f(tr) for s, tr in self.trajectories.items()}) for label, f in rows]

    def summary(self) -> dict:
        """What the comparison says in words: the recommendation, why, and the shared placement."""
        return {"recommended": self.recommended, "reason": self.reason, "placement": self.placement_text()}

    def placement_text(self) -> str:
        """Which of the planned base placements the strategies share, and what the others came to."""
        if len(self.placements) == 1:
            return "one base placement planned"
        others = "; ".join(f"#{i + 1}: {p.text()}" for i, p in enumerate(self.placements)
                           if i != self.chosen)
        return (f"shared base placement #{self.chosen + 1} of {len(self.placements)} planned "
                f"({self.placements[self.chosen].text()}; {others})")

    def __str__(self) -> str:
        strategies = list(self.trajectories)
        header = ["", *[s + ("" if s in self.applicable else "*") for s in strategies]]
        table = [header] + [[label, *[cells[s] for s in strategies]] for label, cells in self.rows()]
        widths = [max(len(row[i]) for row in table) for i in range(len(header))]
        lines = ["  ".join(text.ljust(w) if i == 0 else text.rjust(w)
                           for i, (text, w) in enumerate(zip(row, widths))) for row in table]
        lines.insert(1, "  ".join("-" * w for w in widths))
        for strategy in strategies:
            if strategy not in self.applicable:
                lines.append(f"*{strategy}: planned to compare, never recommended: {NOT_APPLICABLE[strategy]}")
        for strategy, trajectory in self.trajectories.items():
            if not trajectory.feasible:
                lines.append(f"{strategy}: infeasible: {trajectory.infeasible_reason}")
        lines.append(f"placement search: {self.placement_time_s * 1e3:.0f} ms; {self.placement_text()}")
        lines.append(f"recommended: {self.recommended or 'none'}: {self.reason}")
        return "\n".join(lines)


#: Time scales within this factor of the best keep the demonstrated pace equally well.
PACE_TOLERANCE = 1.05

#: Why a strategy is not offered for a rigid or slip result (see the module docstring).
NOT_APPLICABLE = {"free": "a handle held across the fingers can turn about one axis, not every way"}


def pace_text(time_scale: float) -> str:
    """How a plan's time compares with the demonstration's, as the recommendation says it."""
    scale = f"{time_scale:.2f}"
    return "at the demonstrated pace" if scale == "1.00" else f"taking {scale} times the demonstrated time"


def applicable_strategies(interaction: str | None) -> tuple:
    return STRATEGIES if interaction in (None, "free") else ("rigid", "slip")


def recommend(trajectories: dict, applicable, interaction) -> tuple[str | None, str]:
    feasible = {s: tr for s, tr in trajectories.items() if tr.feasible and s in applicable}
    if not feasible:
        return None, "no applicable strategy is feasible for this arm and placement"
    fastest = min(tr.time_scale for tr in feasible.values())
    paced = {s: tr for s, tr in feasible.items() if tr.time_scale <= fastest * PACE_TOLERANCE}
    if interaction in paced:
        choice, why = interaction, "it is what the person did"
    elif len(feasible) == 1:
        choice, why = next(iter(paced)), "the only one that is"
    elif len(paced) == 1:  # the pace decided, not a margin it never weighed
        choice = next(iter(paced))
        slower = ", ".join(f"{s} {pace_text(tr.time_scale)}" for s, tr in feasible.items() if s != choice)
        why = f"it keeps the demonstrated pace best ({slower})"
    else:
        choice = max(paced, key=lambda s: paced[s].metrics["joint_limit_margin_min_rad"])
        why = "it keeps the largest joint-limit margin"
    chosen = paced[choice]
    parts = [f"feasible, {why}", pace_text(chosen.time_scale)]
    others = [s for s in trajectories if s != choice]
    turns = {s: trajectories[s].metrics.get("hand_turn_deg") for s in trajectories}
    if choice == "slip" and turns.get("rigid") is not None:
        parts.append(f"the hand turns {turns['slip']:.0f} deg, where rigid turns it {turns['rigid']:.0f} deg")
    infeasible = [s for s in others if not trajectories[s].feasible and s in applicable]
    if infeasible:
        parts.append(f"{', '.join(infeasible)} infeasible")
    return choice, "; ".join(parts)


def compare(result: Result | dict, arm, settings: PlanSettings | None = None, strategies=STRATEGIES,
            source: str = "result", cache: PlannerCache | None = None,
            world_T_bases=None) -> Comparison:
    """Plan ``strategies`` for ``result`` on ``arm`` from one shared base placement
    (``cache``: the arm's :class:`~execute.planner_cache.PlannerCache` to reuse).

    ``world_T_bases``: the base placements (``pin.SE3``, world frame) to choose the
    shared one among; None: ``settings.world_T_base`` where given, else the placement
    search's first ``settings.placement_attempts``. Every strategy is planned from
    each, and :func:`shared_placement` chooses.
    """
    result, settings, cache, task, environment = prepare(result, arm, settings, cache, source)
    applicable = tuple(s for s in strategies if s in applicable_strategies(task.interaction))
    if world_T_bases is not None:
        ranked = iter([(pose, {"source": "given"}) for pose in world_T_bases])
    elif settings.world_T_base is not None:
        ranked = iter([(settings.world_T_base, {"source": "given"})])
    else:
        ranked = placements(task, cache, list(applicable) or list(strategies), settings,
                            environment)
    planned, placement_s = [], 0.0
    while world_T_bases is not None or len(planned) < settings.placement_attempts:
        started = time.perf_counter()
        placed = next(ranked, None)
        placement_s += time.perf_counter() - started
        if placed is None:
            break
        world_T_base, report = placed
        planned.append({s: checked_against_result(
            plan_task(task, cache, s, world_T_base, settings, placement_s, report,
                      environment=environment), result, arm, settings) for s in strategies})
    if not planned:
        raise ExecuteError(f"{source}: no base placement to compare the strategies from")
    summaries = [PlacementSummary.of(p, applicable) for p in planned]
    chosen = shared_placement(summaries)
    trajectories = planned[chosen]
    for trajectory in trajectories.values():
        trajectory.metrics.setdefault("placement", {})["shared"] = {"planned": len(planned), "chosen": chosen}
    choice, reason = recommend(trajectories, applicable, task.interaction)
    return Comparison(trajectories, applicable, choice, reason, placement_s, summaries, chosen)


@dataclass(frozen=True)
class PlacementSummary:
    """What the applicable strategies' plans from one base placement came to."""
    time_scales: dict                 # strategy -> time scale, None where infeasible
    slowest_time_scale: float | None  # the largest of the feasible ones (None: none feasible)
    margin_rad: float | None          # the smallest joint-limit margin of the feasible ones, rad

    @classmethod
    def of(cls, trajectories: dict, applicable) -> PlacementSummary:
        scales = {s: trajectories[s].time_scale if trajectories[s].feasible else None
                  for s in applicable if s in trajectories}
        feasible = [trajectories[s] for s, scale in scales.items() if scale is not None]
        if not feasible:
            return cls(scales, None, None)
        return cls(scales, max(tr.time_scale for tr in feasible),
                   min(tr.metrics["joint_limit_margin_min_rad"] for tr in feasible))

    @property
    def feasible(self) -> int:
        return sum(scale is not None for scale in self.time_scales.values())

    def text(self) -> str:
        plans = ", ".join(f"{s} {'infeasible' if scale is None else f'{scale:.2f}x'}"
                          for s, scale in self.time_scales.items())
        return plans if self.margin_rad is None else f"{plans}, margin {self.margin_rad:.3f} rad"


def shared_placement(summaries: list[PlacementSummary]) -> int:
    """Index into ``summaries`` (one per placement planned) of the placement the
    strategies share: the most applicable strategies feasible; among those, the one whose
    slowest feasible applicable plan keeps the demonstrated pace best (the smallest largest
    time scale, within :data:`PACE_TOLERANCE`, as :func:`recommend` weighs a pace); then
    the largest smallest joint-limit margin; then the first. One base serves every plan,
    so the worst of them is what the placement costs; the order the search found them
    in does not decide."""
    most = max(s.feasible for s in summaries)
    eligible = [i for i, s in enumerate(summaries) if s.feasible == most]
    if most == 0:
        return eligible[0]
    best = min(summaries[i].slowest_time_scale for i in eligible)
    paced = [i for i in eligible if summaries[i].slowest_time_scale <= best * PACE_TOLERANCE]
    return max(paced, key=lambda i: (summaries[i].margin_rad, -i))
