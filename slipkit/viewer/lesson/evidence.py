"""The evidence behind a recognition, as numbers the lesson page plots (paper Fig. 4).

From a :class:`recognize.recognizer.Recognition` (read by its attributes:
``residuals`` model key -> channel -> per-sample values at ``t``, ``mu_k``
per recording row, ``settings``) and the recording's times:

- residuals over time, per model and channel, in the units a student reads
  (position mm, orientation deg, moment N m, force ratio), with the error
  level the recognizer used (``result["evidence"]["thresholds"]``);
- the friction-to-grip ratio mu_k = F_f / F_g over time, its histogram
  (density) and the three interaction models' weight curves (slip: Gaussian
  at the expected mu_k; free: Gaussian at 0; rigid: uniform; each times its
  prior, :func:`recognize.plot.friction_weight_curves`).

Without a recognition (a page made from a result file) only what the result
holds is given, and ``missing`` says why the curves are absent.
"""

from __future__ import annotations

import numpy as np

from slipkit.core.vocabulary import BASES, INTERACTIONS

MAX_POINTS = 800        # per plotted series: the page stays small and quick
HISTOGRAM_BINS = 40

#: channel -> (threshold key in result["evidence"]["thresholds"], factor to display units, unit)
CHANNELS = {
    "position": ("position_m", 1e3, "mm"),
    "orientation": ("orientation_rad", float(np.degrees(1.0)), "deg"),
    "moment": ("moment_Nm", 1.0, "N m"),
    "force": ("force_ratio", 1.0, "share of the force"),
}


def finite_list(values, digits: int = 5) -> list:
    """Values rounded to ``digits`` significant digits, NaN and infinities as None (JSON null)."""
    values = np.asarray(values, float)
    rounded = [float(f"{v:.{digits}g}") if np.isfinite(v) else None for v in values.ravel()]
    return rounded


def thinned(n: int, limit: int = MAX_POINTS) -> np.ndarray:
    """At most ``limit`` evenly spread rows of ``n``, the first and last kept."""
    return np.unique(np.linspace(0, n - 1, min(n, limit)).round().astype(int))


def evidence_data(result: dict, recognition=None, recording_t=None) -> dict:
    """What the page's evidence panels draw (see the module docstring)."""
    evidence = result.get("evidence") or {}
    thresholds = evidence.get("thresholds") or {}
    data = {"engaged": _engaged(result), "levels": {}, "residuals": None, "friction": None, "missing": [],
            "base": result.get("base"), "interaction": result.get("interaction")}
    for channel, (key, factor, unit) in CHANNELS.items():
        if isinstance(thresholds.get(key), (int, float)):
            data["levels"][channel] = {"value": float(thresholds[key]) * factor, "unit": unit}
    if recognition is None:
        data["missing"].append("This page was made from a result file, which keeps no per-sample evidence: "
                               "make the lesson from the recording (slipkit lesson REC.csv) to see it over time.")
        return data
    data["residuals"] = _residuals(recognition)
    data["friction"] = _friction(result, recognition, recording_t)
    if data["friction"] is None:
        data["missing"].append("This recording has no pad forces: there is no friction evidence, and the "
                               "interaction was decided by the residuals alone.")
    return data


def _engaged(result: dict):
    engaged = result.get("engaged")
    if isinstance(engaged, dict) and all(isinstance(engaged.get(k), (int, float)) for k in ("t_start", "t_end")):
        return [float(engaged["t_start"]), float(engaged["t_end"]), str(engaged.get("method", ""))]
    return None


def _residuals(recognition) -> dict:
    """``{"t": [...], "series": {model: {channel: [display units]}}}``, thinned."""
    t = np.asarray(recognition.t, float)
    rows = thinned(len(t))
    series = {}
    for model, channels in recognition.residuals.items():
        series[model] = {}
        for channel, (_, factor, _) in CHANNELS.items():
            values = channels.get(channel)
            if values is not None and np.any(np.isfinite(values)):
                series[model][channel] = finite_list(factor * np.abs(np.asarray(values, float))[rows], 4)
    return {"t": finite_list(t[rows], 6), "series": series,
            "models": [f"{b}/{i}" for b in BASES for i in INTERACTIONS]}


def _friction(result: dict, recognition, recording_t) -> dict | None:
    """mu_k over time, its histogram and the models' weight curves; None without pads."""
    from recognize.plot import friction_weight_curves

    if recognition.mu_k is None or recording_t is None:
        return None
    mu = np.asarray(recognition.mu_k, float)
    t = np.asarray(recording_t, float)
    valid = np.isfinite(mu)
    if not valid.any() or len(t) != len(mu):
        return None
    settings = recognition.settings
    upper = max(1.5 * settings.mu_k, float(np.percentile(mu[valid], 99.5)) * 1.05)
    low = min(0.0, float(mu[valid].min()))
    density, edges = np.histogram(mu[valid], bins=HISTOGRAM_BINS, range=(low, upper), density=True)
    grid = np.linspace(0.0, upper, 200)
    curves = friction_weight_curves(grid, settings)
    rows = thinned(len(t))
    return {"t": finite_list(t[rows], 6), "mu": finite_list(mu[rows], 4),
            "edges": finite_list(edges, 5), "density": finite_list(density, 5),
            "grid": finite_list(grid, 4), "curves": {m: finite_list(curves[m], 5) for m in INTERACTIONS},
            "mu_k_expected": float(settings.mu_k), "samples": int(valid.sum()),
            "median": float(np.median(mu[valid])),
            "probabilities": result.get("probabilities_friction")}
