"""How sure a recognition is: the runner-up of each decision and its margin.

``base_margin`` (``recognize.base_tests``): log10 of how far the statistic
that decided the base lay from its threshold; 0.3 is a factor of two.
``interaction_margin``: log10 of the odds of the chosen interaction against
the runner-up (the most probable other interaction; equal ones: the one
with fewer degrees of freedom) in the final probabilities (product of
residual and friction evidence, paper §IV); 0.3 is twice as probable. A
result is ``ambiguous`` when the base margin is below
``settings.ambiguous_margin``, or the interaction margin is and the runner-up
is not a more general model than the chosen one: a more general model (slip
against rigid, free against both) explains whatever its special case
explains, so its tie is the selection's preference for the simpler model at
work, not ambiguity. The planner still plans an ambiguous result, and says so.
"""

from __future__ import annotations

import numpy as np

from slipkit.core.vocabulary import INTERACTIONS

PROBABILITY_FLOOR = 1e-9  # odds against an impossible runner-up stay finite


def confidence(base_decision, interaction: str | None, probabilities: dict | None, settings) -> dict:
    runner_up = margin = None
    close = False
    if interaction is not None and probabilities is not None:
        others = [m for m in INTERACTIONS if m != interaction]  # simplest first: ties go to it
        runner_up = max(others, key=lambda m: probabilities[m] * (1.0 + 1e-9 * (len(others) - others.index(m))))
        margin = float(np.log10(max(probabilities[interaction], PROBABILITY_FLOOR)
                                / max(probabilities[runner_up], PROBABILITY_FLOOR)))
        more_general = INTERACTIONS.index(runner_up) > INTERACTIONS.index(interaction)
        close = margin < settings.ambiguous_margin and not more_general
    ambiguous = base_decision.margin < settings.ambiguous_margin or close
    return {"ambiguous": bool(ambiguous), "base_runner_up": base_decision.runner_up,
            "interaction_runner_up": runner_up, "base_margin": float(base_decision.margin),
            "interaction_margin": margin}
