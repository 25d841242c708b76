"""A readable text summary of a recognition result (the default output of
``slipkit recognize``)."""

from __future__ import annotations

import numpy as np

from recognize.models import BASES, INTERACTIONS


def _vector(values) -> str:
    return "[" + " ".join(f"{v:+.3f}" for v in values) + "]"


def _parameters(result) -> list[str]:
    p = result["parameters"]
    lines = {
        "axial": f"  hinge axis {_vector(p.get('axis', []))}  centre {_vector(p.get('center', []))} m"
                 f"  radius {p.get('radius', float('nan')):.3f} m",
        "prismatic": f"  direction {_vector(p.get('direction', []))}  origin {_vector(p.get('origin', []))} m",
        "planar": f"  normal {_vector(p.get('normal', []))}  origin {_vector(p.get('origin', []))} m",
    }
    out = [lines[result["base"]]]
    if "slip_axis" in p:
        out.append(f"  slip axis  {_vector(p['slip_axis'])}")
    demo = result["demonstration"]
    values = np.asarray(demo["coordinate"], dtype=float)
    if demo["coordinate_kind"] == "angle_rad":
        out.append(f"  demonstrated: {np.degrees(values.min()):+.1f} to {np.degrees(values.max()):+.1f} deg "
                   f"in {demo['t'][-1] - demo['t'][0]:.2f} s")
    elif demo["coordinate_kind"] == "travel_m":
        out.append(f"  demonstrated: {values.min():+.3f} to {values.max():+.3f} m in {demo['t'][-1] - demo['t'][0]:.2f} s")
    else:
        span = values.max(axis=0) - values.min(axis=0)
        out.append(f"  demonstrated: a {span[0]:.3f} x {span[1]:.3f} m patch in {demo['t'][-1] - demo['t'][0]:.2f} s")
    return out


def _probabilities(result) -> list[str]:
    if result["interaction"] is None:
        return ["  interaction: unknown (the recording has no orientation)"]
    rows = [("P(m|D) residuals", result["probabilities_residual"]),
            ("P(m|mu_k) friction", result["probabilities_friction"]),
            ("P combined", result["probabilities"])]
    out = ["  " + " " * 20 + "".join(f"{m:>8}" for m in INTERACTIONS)]
    for name, probabilities in rows:
        cells = "   (no pad forces)" if probabilities is None else "".join(
            f"{probabilities[m]:8.3f}" for m in INTERACTIONS)
        out.append(f"  {name:<20}{cells}")
    return out


def _engaged_and_confidence(result) -> list[str]:
    engaged, c = result["engaged"], result["confidence"]
    how = {"grip": "from the grip force", "motion": "from the motion", "given": "as given",
           "whole": "the whole recording"}[engaged["method"]]
    out = [f"  engaged: {engaged['t_start']:.2f} to {engaged['t_end']:.2f} s ({how})"]
    parts = [f"base margin {c['base_margin']:.2f} over {c['base_runner_up']}"]
    if c["interaction_margin"] is not None:
        parts.append(f"interaction margin {c['interaction_margin']:.2f} over {c['interaction_runner_up']}")
    out.append(f"  confidence: {'AMBIGUOUS' if c['ambiguous'] else 'clear'}; " + "; ".join(parts)
               + " (log10 factors; < 0.3 is ambiguous)")
    return out


def _tracker(result) -> list[str]:
    tracker = result["evidence"].get("tracker")
    if not tracker or tracker.get("lag_s") is None:
        return []
    return [f"  tracker: orientation lags the positions by {tracker['lag_s'] * 1e3:.0f} ms, turns "
            f"{tracker['scale']:.3f} times the door; departs {np.degrees(tracker['departure_p95_rad']):.1f} deg "
            f"(95th percentile), {np.degrees(tracker['residual_rad']):.1f} deg RMS after lag and scale"]


def _evidence(result) -> list[str]:
    e = result["evidence"]
    noise, levels = e["noise"], e["thresholds"]
    out = [f"  evidence: {', '.join(e['available'])}" + (f"; missing {', '.join(e['missing'])}" if e["missing"] else "")]
    parts = [f"position {noise['position_m'] * 1e3:.2f} mm -> r_SE {levels['position_m'] * 1e3:.1f} mm"]
    if levels["orientation_rad"] is not None:
        parts.append(f"orientation {np.degrees(noise['orientation_rad']):.2f} deg -> q_SE "
                     f"{np.degrees(levels['orientation_rad']):.1f} deg")
    if levels["moment_Nm"] is not None:
        parts.append(f"moment -> n_SE {levels['moment_Nm']:.3f} N m")
    out.append("  noise (smoothed) " + "; ".join(parts))
    out.append(f"  {'base':<12}{'E_r>r_SE':>10}{'E_f>f_SE':>10}{'excess':>9}")
    for b in BASES:
        c = e["base_counts"][b]
        mark = "  <- chosen" if b == result["base"] else ""
        out.append(f"  {b:<12}{c['position']:>10}{c['force']:>10}{c['total']:>9.1f}{mark}")
    tests = e.get("base_tests")
    if tests:
        arc, plane = tests["line_vs_arc"], tests["path_vs_plane"]
        out.append(f"  base tests (they choose; the counts above are the paper's, for reference): arc over line "
                   f"F {arc['F']:.3g} (needs {arc['F_critical']:.3g}), sagitta {arc['sagitta_m'] * 1e3:.1f} mm "
                   f"vs slow residual {arc['slow_residual_m'] * 1e3:.1f} mm, turn {arc['turn_deg']:.0f} deg; "
                   f"plane's second dimension {plane['width_m'] * 1e3:.1f} mm (needs {plane['needed_m'] * 1e3:.1f})")
    if e["interaction_counts"]:
        out.append(f"  {'interaction':<12}{'E_r>r_SE':>10}{'E_q>q_SE':>10}{'E_n>n_SE':>10}{'excess':>9}")
        for m in INTERACTIONS:
            c = e["interaction_counts"][m]
            mark = "  <- chosen" if m == result["interaction"] else ""
            out.append(f"  {m:<12}{c['position']:>10}{c['orientation']:>10}{c['moment']:>10}{c['total']:>9.1f}{mark}")
    friction = result["friction"]
    if friction:
        out.append(f"  mu_k = F_f/F_g: median {friction['mu_k_median']:.2f} (quartiles {friction['mu_k_q25']:.2f}"
                   f"-{friction['mu_k_q75']:.2f}) over {friction['samples']} samples")
    return out


def summary(name: str, result: dict) -> str:
    """Several lines: model, parameters, probabilities, evidence table."""
    title = f"{name}: {result['base']}" + (f" / {result['interaction']}" if result["interaction"] else "")
    return "\n".join([title, *_parameters(result), *_engaged_and_confidence(result), *_probabilities(result),
                      *_evidence(result), *_tracker(result)])
