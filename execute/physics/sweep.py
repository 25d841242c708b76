"""The grip window measured: run one plan at a range of grip forces.

The plan's own ``grip_force_N`` profile is scaled by a factor ``s``; the
measured force of a run is ``s`` times the profile's mean. Two boundaries are
found, each first bracketed on a geometric grid of factors and then refined by
bisection (the outcome is taken to be monotonic in the grip):

- **holding**: the least grip at which the grasp is not lost;
- **turning** (slip and free plans): the least grip at which turning the handle
  in the fingers takes more couple than the plan allows (the handle locks).

Both are set against :mod:`execute.physics.formulas` as ratios (measured /
formula); ``None`` where the boundary lies outside the grid.
"""

from __future__ import annotations

import numpy as np

#: Factors on the plan's grip force that bracket the boundaries.
GRID = (0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0)


def _boundary(outcome, grid, bisections: int) -> float | None:
    """The least factor at which ``outcome(factor)`` is True (between grid points, refined)."""
    values = [outcome(s) for s in grid]
    index = next((k for k, value in enumerate(values) if value), None)
    if index is None:
        return None
    if index == 0:
        return float(grid[0])
    low, high = grid[index - 1], grid[index]
    for _ in range(bisections):
        middle = float(np.sqrt(low * high))
        low, high = (low, middle) if outcome(middle) else (middle, high)
    return float(np.sqrt(low * high))


def sweep_grip(result: dict, trajectory: dict, mode: str = "hand", settings=None, grid=GRID,
               bisections: int = 4, source: str = "result", trajectory_source: str = "trajectory") -> dict:
    """Holding and turning forces measured on ``trajectory``, against the formulas (JSON-ready dict)."""
    from execute.physics.formulas import window
    from execute.physics.planned import planned_motion
    from execute.physics.settings import RolloutSettings, resolved
    from execute.physics.trial import rollout

    settings = settings or RolloutSettings()
    runs: dict[float, dict] = {}          # factor -> rollout dict; the first one measures the creep
    order: list[float] = []

    def run(factor: float) -> dict:
        if factor not in runs:
            answer = rollout(result, trajectory, mode, settings, grip_scale=factor, measure_creep=not runs,
                             source=source, trajectory_source=trajectory_source)
            runs[factor] = answer.to_dict(series=False)
            order.append(factor)
        return runs[factor]

    motion = planned_motion(trajectory, trajectory_source)
    mean_grip = float(np.mean(motion.grip_force_N))
    formula = window(resolved(settings, motion.mu))
    holding = _boundary(lambda s: not run(s)["grasp_lost"], grid, bisections)
    turning = None
    if motion.strategy != "rigid":
        turning = _boundary(lambda s: run(s)["couple_Nm"]["p95"] > run(s)["couple_Nm"]["allowed"],
                            grid, bisections)
    first = runs[order[0]]

    def measured(factor):
        return None if factor is None else factor * mean_grip

    out = {"strategy": motion.strategy, "mode": mode, "plan_grip_mean_N": mean_grip,
           "holding_N": measured(holding), "turning_N": measured(turning),
           "formula_holding_N": formula["holding_N"], "formula_turning_N": formula["turning_N"],
           "creep": first["creep"],
           "runs": [{"factor": s, "grip_mean_N": s * mean_grip, "success": runs[s]["success"],
                     "grasp_lost": runs[s]["grasp_lost"], "couple_p95_Nm": runs[s]["couple_Nm"]["p95"]}
                    for s in sorted(runs)]}
    out["holding_ratio"] = None if holding is None else out["holding_N"] / formula["holding_N"]
    out["turning_ratio"] = None if turning is None else out["turning_N"] / formula["turning_N"]
    out["mechanism"] = first["mechanism"]["name"]
    return out


def sweep_summary(sweep: dict) -> str:
    """The sweep in a few lines: both boundaries against the formulas."""
    def line(label, key):
        measured, formula = sweep[f"{key}_N"], sweep[f"formula_{key}_N"]
        if measured is None:
            return f"  {label}: not found between x{GRID[0]:g} and x{GRID[-1]:g} of the plan's grip " \
                   f"(formula {formula:.1f} N)"
        return f"  {label}: {measured:.1f} N measured, {formula:.1f} N by the formula (ratio {sweep[f'{key}_ratio']:.2f})"

    lines = [f"grip sweep: {sweep['strategy']} plan, {sweep['mechanism']}, {sweep['mode']} mode, "
             f"plan's grip {sweep['plan_grip_mean_N']:.1f} N on average, {len(sweep['runs'])} runs",
             line("holding (below it the grasp is lost)", "holding")]
    if sweep["strategy"] != "rigid":
        lines.append(line("turning (above it the handle locks)", "turning"))
    runs = ", ".join(f"x{r['factor']:.3g} {'ok' if r['success'] else ('lost' if r['grasp_lost'] else 'fail')}"
                     for r in sweep["runs"])
    lines.append(f"  runs: {runs}")
    return "\n".join(lines)
