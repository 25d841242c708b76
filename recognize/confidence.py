"""How sure a recognition is: the probability that each decision is right.

The two decisions of the hierarchy each have a runner-up and a margin:

- the base: ``base_margin`` (``recognize.base_tests``) is log10 of how far
  the statistic that decided it lay from its threshold; the runner-up is the
  model on the other side of that test;
- the interaction: ``interaction_margin`` is log10 of the odds of the chosen
  interaction against the runner-up (the most probable other one; equal ones:
  fewer degrees of freedom first) in the final probabilities (residuals,
  friction and the tongs' turn, ``recognize.selection``).

A margin is not a probability: the base tests' thresholds and the count-based
likelihoods of the paper (eq. MS) are not calibrated, and a margin means more
from some statistics than from others (a planar patch's width a factor two
beyond its threshold is sure, an arc's sagitta a factor two beyond the wobble
is not). Each margin is turned into the probability that the runner-up is the
right answer by a logistic curve in the margin,

    P(runner-up) = 1 / (1 + 10^(offset + slope * margin)),

one curve for the plane test, one per statistic that decided an arc
(``base_tests.TESTS``) and one for how surely a line excludes the widest door
(``line_vs_arc.hinge_exclusion``), and one per evidence that decided the
interaction (friction from the pads, the tongs'
turn, residuals alone), fitted by maximum likelihood (with one right and one
wrong answer at margin 0 as a prior, so that a statistic that was never wrong
is not trusted without end) on simulated sets with the real-world phenomena:
approach and release, wobble, tracker lag and scale, doors opened 8-15 deg,
rails bent 4-7 deg; never on the sets the benchmark reports
(``benchmarks/calibration.py`` prints the fit, the reliability table and the
flags; its figures are in docs/recognition.md). ``probability`` is the
probability that the whole answer is right, the product of the two
decisions' (they are made on different evidence). A result is ``ambiguous``
when either runner-up is more probable than ``ambiguous_probability`` (the
stated risk a user should look at), and always on a tie (margin 0: the answer
was the tie-break's). The planner still plans an ambiguous result, says so,
and can plan the runner-up.
"""

from __future__ import annotations

import numpy as np

from slipkit.core.vocabulary import INTERACTIONS

PROBABILITY_FLOOR = 1e-9  # odds against an impossible runner-up stay finite
TIE_MARGIN = 1e-9  # log10 odds below this are a tie
# (offset, slope) per deciding statistic and per interaction evidence: the output of
# `python benchmarks/calibration.py --per-set 40 --seed 4242` (see the module docstring).
ARC_CURVES = {"significance": (0.0, 3.0), "shape": (0.39, 2.47), "hinge": (-0.99, 5.68), "kink": (0.01, 12.16)}
PLANE_CURVE = (0.0, 30.0)
EXCLUSION_CURVE = (0.97, 1.43)
INTERACTION_CURVES = {"friction": (0.23, 0.62), "turn": (-1.1, 3.04), "residual": (0.0, 3.0)}


def runner_up_probability(margin: float, curve: tuple[float, float]) -> float:
    """P(the runner-up is right) for a decision won by ``margin`` (log10) on
    the calibrated ``curve`` = (offset, slope)."""
    offset, slope = curve
    return float(1.0 / (1.0 + 10.0 ** min(max(float(offset + slope * margin), -300.0), 300.0)))


def base_runner_up_risk(base_decision) -> tuple[float, str]:
    """P(the base is wrong) and the likelier other base. The base passes two
    tests (``recognize.base_tests``): line against arc, whose score is its
    deciding statistic's (``line_vs_arc.deciding``), and the path against the
    plane; each has its curve. A planar answer is wrong when the plane test
    is; a line or an arc when either test is (they are on different evidence)."""
    statistics = base_decision.statistics
    if "line_vs_arc" not in statistics:  # a decision made by hand (tests, old results)
        return runner_up_probability(base_decision.margin, PLANE_CURVE), base_decision.runner_up
    arc, plane = statistics["line_vs_arc"], statistics["path_vs_plane"]
    plane_risk = runner_up_probability(abs(plane["score"]), PLANE_CURVE)
    if base_decision.base == "planar":
        return plane_risk, base_decision.runner_up
    if base_decision.base == "prismatic" and arc.get("hinge_exclusion") is not None:
        # A line is as sure as a door would have shown (signed: a door hidden in the noise is likely).
        arc_risk = runner_up_probability(arc["hinge_exclusion"], EXCLUSION_CURVE)
    else:
        arc_risk = runner_up_probability(abs(arc["score"]), ARC_CURVES[arc["deciding"]])
    other = "prismatic" if base_decision.base == "axial" else "axial"
    return 1.0 - (1.0 - arc_risk) * (1.0 - plane_risk), other if arc_risk >= plane_risk else "planar"


def _interaction_runner_up(interaction, probabilities):
    others = [m for m in INTERACTIONS if m != interaction]  # simplest first: ties go to it
    runner_up = max(others, key=lambda m: probabilities[m] * (1.0 + 1e-9 * (len(others) - others.index(m))))
    margin = float(np.log10(max(probabilities[interaction], PROBABILITY_FLOOR)
                            / max(probabilities[runner_up], PROBABILITY_FLOOR)))
    return runner_up, margin


def confidence(base_decision, interaction: str | None, probabilities: dict | None, settings,
               evidence: str = "residual") -> dict:
    """The result's ``confidence`` (see the module docstring); ``evidence``:
    what decided the interaction, one of ``INTERACTION_CURVES``."""
    base_risk, base_runner_up = base_runner_up_risk(base_decision)
    tie = base_decision.margin < TIE_MARGIN
    runner_up = margin = interaction_risk = None
    if interaction is not None and probabilities is not None:
        runner_up, margin = _interaction_runner_up(interaction, probabilities)
        interaction_risk = runner_up_probability(margin, INTERACTION_CURVES[evidence])
        tie = tie or margin < TIE_MARGIN
    risks = [base_risk] + ([interaction_risk] if interaction_risk is not None else [])
    ambiguous = tie or max(risks) > settings.ambiguous_probability
    return {"ambiguous": bool(ambiguous), "base_runner_up": base_runner_up,
            "interaction_runner_up": runner_up, "base_margin": float(base_decision.margin),
            "interaction_margin": margin, "probability": float(np.prod([1.0 - r for r in risks])),
            "base_runner_up_probability": base_risk, "interaction_runner_up_probability": interaction_risk,
            "base_test": base_decision.test, "interaction_evidence": evidence if interaction is not None else None,
            "tie": bool(tie)}
