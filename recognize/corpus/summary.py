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
    duration = demo["t"][-1] - demo["t"][0]
    if demo["coordinate_kind"] == "angle_rad":
        out.append(f"  demonstrated: {_course(np.degrees(values), 'deg', '.1f', 1.0)} in {duration:.2f} s")
    elif demo["coordinate_kind"] == "travel_m":
        out.append(f"  demonstrated: {_course(values, 'm', '.3f', 0.005)} in {duration:.2f} s")
    else:
        span = values.max(axis=0) - values.min(axis=0)
        out.append(f"  demonstrated: a {span[0]:.3f} x {span[1]:.3f} m patch in {demo['t'][-1] - demo['t'][0]:.2f} s")
    return out


def _course(values: np.ndarray, unit: str, fmt: str, turn_back: float) -> str:
    """Where a one-coordinate demonstration starts, turns back (when it goes further than
    its end by more than ``turn_back``) and ends, and how far it travelled in all."""
    start, end = values[0], values[-1]
    farthest = values[np.argmax(np.abs(values - start))]
    way = f" by way of {_signed(farthest, fmt)}" if abs(farthest - end) > turn_back else ""
    travelled = float(np.abs(np.diff(values)).sum())
    return f"from {_signed(start, fmt)} to {_signed(end, fmt)} {unit}{way} ({travelled:{fmt}} {unit} travelled)"


def _signed(value: float, fmt: str) -> str:
    """``value`` with its sign, a rounding-level one shown as +0 (the angle at the first
    inlier is zero by construction, give or take 1e-16 of either sign)."""
    text = f"{value:+{fmt}}"
    return "+" + text[1:] if float(text) == 0.0 else text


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
    parts = [f"P(right) {c['probability']:.2f}",
             f"base runner-up {c['base_runner_up']} {c['base_runner_up_probability']:.2f}"]
    if c["interaction_margin"] is not None:
        parts.append(f"interaction runner-up {c['interaction_runner_up']} {c['interaction_runner_up_probability']:.2f}")
    stated = result.get("settings", {}).get("ambiguous_probability", 0.1)
    out.append(f"  confidence: {'AMBIGUOUS' if c['ambiguous'] else 'clear'}; " + "; ".join(parts)
               + f" (ambiguous above {stated:g}" + (", and decided by a tie" if c.get("tie") else ", or on a tie") + ")")
    return out


def _tracker(result) -> list[str]:
    tracker = result["evidence"].get("tracker")
    if not tracker or tracker.get("lag_s") is None:
        return []
    scale, lag_ms = tracker["scale"], round(tracker["lag_s"] * 1e3)
    tolerance = (result.get("settings") or {}).get("tracker_scale_tolerance", 0.15)
    if abs(scale - 1.0) <= tolerance:   # recognize.tracker: the tracker's own error, allowed for
        reading = f"as a firmly held handle does, within {tolerance:g} of 1 (the tracker's scale error)"
    elif scale < 1.0:
        reading = "less than the door: the handle turned in the grasp (slip)"
    else:
        reading = "more than the door: the hand turned the handle beyond the door's rotation"
    timing = ("in step with" if lag_ms == 0 else
              f"{abs(lag_ms)} ms {'behind' if lag_ms > 0 else 'ahead of'}")
    return [f"  tracker: the tongs turned {scale:.3f} times the door's angle, {reading}; their orientation "
            f"{timing} the positions; it departs from the door's turn by {np.degrees(tracker['departure_p95_rad']):.1f} "
            f"deg (95th percentile), from the fitted lag and scale by {np.degrees(tracker['residual_rad']):.1f} deg RMS"]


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
                   f"vs slow residual {arc['slow_residual_m'] * 1e3:.1f} mm, turn {arc['turn_deg']:.0f} deg, "
                   f"radius {arc.get('radius_m', float('nan')):.2f} m"
                   + (f", tongs turn with it (score {arc['hand_score']:.2f})" if arc.get("hand_score") is not None
                      else "") + f", decided by {arc.get('deciding', 'significance')}; "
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
