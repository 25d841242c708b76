"""The decision in steps, in plain sentences for a student.

Read from a result dict only (contract §3 and the extras of
``docs/architecture.md``: ``evidence.base_tests``, ``evidence.interaction_counts``,
``probabilities_residual``, ``probabilities_friction``, ``friction``,
``confidence``, ``settings``). A key the result lacks makes its sentence
say so instead of guessing. Each step is ``{"title", "sentences", "numbers"}``:
two sentences, and ``numbers`` a list of ``[label, value]`` pairs shown below them.
"""

from __future__ import annotations

from slipkit.core.vocabulary import INTERACTIONS

BASE_WORDS = {"axial": "a hinge (axial: the grasp point moves on a circle)",
              "prismatic": "a rail (prismatic: the grasp point moves on a line)",
              "planar": "a plane (planar: the grasp point moves over a surface)"}
INTERACTION_WORDS = {"rigid": "rigid (the handle turned with the hand)",
                     "slip": "slip (the handle turned between the tong pads, about one axis)",
                     "free": "free (the handle turned any way in the grasp, like a ball joint)"}


def factor(margin) -> str:
    """A log10 margin as a plain factor ("6.7")."""
    if not isinstance(margin, (int, float)):
        return "unknown"
    value = 10.0 ** float(margin)
    return f"{value:.0f}" if value >= 10 else f"{value:.1f}"


def decision_steps(result: dict) -> list[dict]:
    """The three steps: base, interaction, confidence."""
    return [base_step(result), interaction_step(result), confidence_step(result)]


def base_step(result: dict) -> dict:
    """What the handle moved on: the base tests' verdict in two sentences, their numbers apart."""
    base = result.get("base")
    tests = (result.get("evidence") or {}).get("base_tests") or {}
    sagitta_ratio = (result.get("settings") or {}).get("arc_sagitta_ratio", 3.0)
    arc, plane = tests.get("line_vs_arc"), tests.get("path_vs_plane")
    sentences = [f"What did the handle move on? slipkit chose {BASE_WORDS.get(base, base)}."]
    numbers = []
    reasons = []
    if arc:
        reasons.append(("an arc explains the path better than a line can, beyond the recording's own noise"
                        if arc.get("score", 0) > 0 else "a line explains the path as well as an arc, given the noise")
                       + f" (F = {arc['F']:.3g} against {arc['F_critical']:.3g} allowed; the arc bulges "
                       f"{1e3 * arc['sagitta_m']:.1f} mm and turns {arc['turn_deg']:.0f} deg)")
        numbers += [["F-test, arc against line", f"{arc['F']:.3g} (line allowed up to {arc['F_critical']:.3g})"],
                    ["sagitta", f"{1e3 * arc['sagitta_m']:.1f} mm (needs {sagitta_ratio:g} x the wobble, "
                                f"{1e3 * arc['slow_residual_m']:.1f} mm)"],
                    ["turn", f"{arc['turn_deg']:.0f} deg"]]
    if plane:
        reasons.append(f"the path spreads {1e3 * plane['width_m']:.1f} mm sideways, "
                       + ("more" if plane.get("score", 0) > 0 else "less")
                       + f" than the {1e3 * plane['needed_m']:.1f} mm a plane needs")
        numbers.append(["sideways spread", f"{1e3 * plane['width_m']:.1f} mm (a plane needs {1e3 * plane['needed_m']:.1f})"])
    sentences.append(("Because " + " and ".join(reasons) + ".") if reasons
                     else "This result does not record the base tests that decided.")
    runner_up = (result.get("confidence") or {}).get("base_runner_up")
    if runner_up:
        numbers.append(["runner-up", str(runner_up)])
    return {"title": "1. Base articulation", "sentences": sentences, "numbers": numbers}


def interaction_step(result: dict) -> dict:
    """How the handle sat in the tongs: the residual and friction evidence, then their product."""
    interaction = result.get("interaction")
    friction = result.get("probabilities_friction")
    combined = result.get("probabilities")
    counts = (result.get("evidence") or {}).get("interaction_counts") or {}
    friction_stats = result.get("friction") or {}
    expected = (result.get("settings") or {}).get("mu_k", 0.58)
    words = str(INTERACTION_WORDS.get(interaction, interaction))
    sentences = [f"Then, on that base, how did the handle sit in the tongs? {words[:1].upper() + words[1:]}."]
    evidence = []
    if counts:
        evidence.append("the models' misses beyond the error levels (" + ", ".join(
            f"{m} {counts[m].get('total', 0):g}" for m in INTERACTIONS if m in counts) + "; fewer is better)")
    if friction and isinstance(friction_stats.get("mu_k_median"), (int, float)):
        evidence.append(f"the pads' friction-to-grip ratio ({friction_stats['mu_k_median']:.2f}; sliding pads give "
                        f"about {expected:.2f}, a firm grip anything, a loose one 0)")
    best = max(combined, key=combined.get) if combined else None
    verdict = f"{best} with P = {combined[best]:.2f}" if best else "no probabilities recorded"
    sentences.append(("Weighed by " + " and by ".join(evidence) if evidence else "No evidence recorded")
                     + f", the product decides: {verdict}."
                     + ("" if friction else " (No pad forces: the residuals decide alone.)"))
    numbers = [["median friction ratio", f"{friction_stats['mu_k_median']:.2f} (samples {friction_stats.get('samples')})"]
               ] if isinstance(friction_stats.get("mu_k_median"), (int, float)) else []
    bars = {"residual": result.get("probabilities_residual"), "friction": friction, "combined": combined}
    return {"title": "2. Interaction", "sentences": sentences, "numbers": numbers, "bars": bars}


def confidence_step(result: dict) -> dict:
    """How sure: both margins as plain factors, ambiguous or not."""
    confidence = result.get("confidence")
    if not confidence:
        return {"title": "3. Confidence", "sentences": ["This result records no confidence."], "numbers": []}
    first = f"The deciding base test cleared its threshold by a factor of {factor(confidence.get('base_margin'))}"
    if confidence.get("interaction_runner_up"):
        first += (f", and {result.get('interaction')} is {factor(confidence.get('interaction_margin'))} times as probable "
                  f"as the runner-up, {confidence['interaction_runner_up']}")
    sentences = [first + ".",
                 "Ambiguous: a margin is below a factor of 2; check before trusting it." if confidence.get("ambiguous")
                 else "Not ambiguous: both margins are above a factor of 2."]
    numbers = [["base margin", f"a factor of {factor(confidence.get('base_margin'))}"],
               ["interaction margin", f"a factor of {factor(confidence.get('interaction_margin'))}"],
               ["ambiguous", "yes" if confidence.get("ambiguous") else "no"]]
    return {"title": "3. Confidence", "sentences": sentences, "numbers": numbers}
