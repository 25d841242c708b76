"""The decision in steps, in plain sentences for a student.

Read from a result dict only (contract §3 and the extras of
``docs/architecture.md``: ``evidence.base_tests``, ``evidence.interaction_counts``,
``probabilities_residual``, ``probabilities_friction``, ``friction``,
``confidence``, ``settings``). A key the result lacks makes its sentence
say so instead of guessing. Each step is ``{"title", "sentences", "numbers"}``,
``numbers`` a list of ``[label, value]`` pairs shown beside the sentences.
"""

from __future__ import annotations

from slipkit.core.vocabulary import INTERACTIONS

BASE_WORDS = {"axial": "a hinge (axial: the grasp point moves on a circle)",
              "prismatic": "a rail (prismatic: the grasp point moves on a line)",
              "planar": "a plane (planar: the grasp point moves over a surface)"}
INTERACTION_WORDS = {"rigid": "rigid: the handle turned with the hand",
                     "slip": "slip: the handle turned between the tong pads, about one axis",
                     "free": "free: the handle turned any way in the grasp, like a ball joint"}


def factor(margin) -> str:
    """A log10 margin as a plain factor ("6.7 times")."""
    if not isinstance(margin, (int, float)):
        return "unknown"
    value = 10.0 ** float(margin)
    return f"{value:.0f} times" if value >= 10 else f"{value:.1f} times"


def decision_steps(result: dict) -> list[dict]:
    """The three steps: base, interaction, confidence."""
    return [base_step(result), interaction_step(result), confidence_step(result)]


def base_step(result: dict) -> dict:
    base = result.get("base")
    tests = (result.get("evidence") or {}).get("base_tests") or {}
    settings = result.get("settings") or {}
    arc, plane = tests.get("line_vs_arc"), tests.get("path_vs_plane")
    sentences = [f"First the base: what did the handle move on? slipkit chose {BASE_WORDS.get(base, base)}."]
    numbers = []
    if arc:
        sagitta_ratio = settings.get("arc_sagitta_ratio", 3.0)
        won = arc.get("score", 0) > 0
        sentences.append(
            ("An arc explains the path better than a line can, beyond the recording's own noise: "
             if won else "A line explains the path as well as an arc does, given the recording's noise: ")
            + f"F = {arc['F']:.3g} against {arc['F_critical']:.3g} allowed, the arc bulges "
            f"{1e3 * arc['sagitta_m']:.1f} mm from its chord (it must exceed {sagitta_ratio:g} x the slow wobble, "
            f"{1e3 * arc['slow_residual_m']:.1f} mm) and it turns {arc['turn_deg']:.0f} deg.")
        numbers += [["F-test (arc vs line)", f"{arc['F']:.3g} > {arc['F_critical']:.3g}" if arc["F"] > arc["F_critical"]
                     else f"{arc['F']:.3g} <= {arc['F_critical']:.3g}"],
                    ["sagitta", f"{1e3 * arc['sagitta_m']:.1f} mm"], ["turn", f"{arc['turn_deg']:.0f} deg"]]
    if plane:
        won = plane.get("score", 0) > 0
        sentences.append(
            f"The path spreads {1e3 * plane['width_m']:.1f} mm sideways within its plane; a planar base needs more "
            f"than {1e3 * plane['needed_m']:.1f} mm, so " + ("it uses the plane's second dimension." if won
                                                              else "one path (line or arc) is enough."))
        numbers.append(["sideways spread", f"{1e3 * plane['width_m']:.1f} mm (plane needs {1e3 * plane['needed_m']:.1f})"])
    if not tests:
        sentences.append("This result does not record the base tests that decided.")
    runner_up = (result.get("confidence") or {}).get("base_runner_up")
    if runner_up:
        sentences.append(f"Runner-up: {runner_up}, on the other side of the test that decided.")
        numbers.append(["runner-up", str(runner_up)])
    return {"title": "1. Base articulation", "sentences": sentences, "numbers": numbers}


def interaction_step(result: dict) -> dict:
    interaction = result.get("interaction")
    residual = result.get("probabilities_residual")
    friction = result.get("probabilities_friction")
    combined = result.get("probabilities")
    counts = (result.get("evidence") or {}).get("interaction_counts") or {}
    sentences = [f"Then the interaction, on that base: {INTERACTION_WORDS.get(interaction, interaction)}."]
    if counts:
        misses = ", ".join(f"{m} {counts[m].get('total', 0):g}" for m in INTERACTIONS if m in counts)
        sentences.append(f"Residual evidence: how many samples each model misses beyond the error levels "
                         f"(orientation, position, moment): {misses}. Fewer misses, more probable: P = 1/(misses + 1).")
    friction_stats = result.get("friction") or {}
    if friction and isinstance(friction_stats.get("mu_k_median"), (int, float)):
        expected = (result.get("settings") or {}).get("mu_k", 0.58)
        sentences.append(
            f"Friction evidence: the pads measured a friction-to-grip ratio of {friction_stats['mu_k_median']:.2f} "
            f"(median). Pads sliding on a handle give about {expected:.2f} (slip's curve); a firm grip gives any "
            f"value (rigid's flat curve); a loose one about 0 (free).")
    elif not friction:
        sentences.append("No friction evidence (no pad forces): the residuals decide alone.")
    if combined:
        best = max(combined, key=combined.get)
        sentences.append(f"The product of both decides: {best} with P = {combined[best]:.2f}.")
    bars = {"residual": residual, "friction": friction, "combined": combined}
    return {"title": "2. Interaction", "sentences": sentences, "numbers": [], "bars": bars}


def confidence_step(result: dict) -> dict:
    confidence = result.get("confidence")
    if not confidence:
        return {"title": "3. Confidence", "sentences": ["This result records no confidence."], "numbers": []}
    sentences = [f"How sure is it? The deciding base test passed with a factor of {factor(confidence.get('base_margin'))} "
                 f"to spare (runner-up {confidence.get('base_runner_up')})."]
    if confidence.get("interaction_runner_up"):
        sentences.append(f"The interaction is {factor(confidence.get('interaction_margin'))} as probable as the "
                         f"runner-up, {confidence['interaction_runner_up']}.")
    sentences.append("Ambiguous: one of the two margins is below a factor of 2, check before trusting it."
                     if confidence.get("ambiguous") else "Not ambiguous: both margins are above a factor of 2.")
    numbers = [["base margin", factor(confidence.get("base_margin"))],
               ["interaction margin", factor(confidence.get("interaction_margin"))],
               ["ambiguous", "yes" if confidence.get("ambiguous") else "no"]]
    return {"title": "3. Confidence", "sentences": sentences, "numbers": numbers}
