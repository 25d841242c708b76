"""The evidence of a recognition as a figure (``slipkit recognize --plot FILE.png``).

Left, like the paper's Fig. 4: the histogram of the per-sample kinetic
friction estimate mu_k = F_f / F_g, with the three interaction models' weight
curves (slip: Gaussian at the expected mu_k; free: Gaussian at 0; rigid:
uniform, each times its prior) and the probabilities they give. Right: the
residuals over time, per model: the position residual (mm) of the three bases,
and the orientation residual (deg) of the chosen base's three interactions,
each with its error level (dashed) from the result's ``evidence.thresholds``.
Matplotlib with the Agg backend; the PNG is written whole or not at all.
"""

from __future__ import annotations

import numpy as np

from recognize.exceptions import RecognizeError
from slipkit.core.files import write_atomically
from slipkit.core.vocabulary import BASES, INTERACTIONS

COLORS = {"rigid": "tab:green", "slip": "tab:blue", "free": "tab:red",
          "axial": "tab:orange", "prismatic": "tab:purple", "planar": "tab:brown"}


def friction_weight_curves(mu: np.ndarray, settings) -> dict[str, np.ndarray]:
    """Per-sample weight of each interaction model at friction ratios ``mu`` (paper eq. for f_x, times P(x))."""
    sigma = settings.mu_k_sigma

    def gaussian(x, mean):
        return np.exp(-0.5 * ((x - mean) / sigma) ** 2) / (sigma * np.sqrt(2.0 * np.pi))

    return {"slip": gaussian(mu, settings.mu_k) * settings.prior_slip,
            "free": gaussian(mu, 0.0) * settings.prior_free,
            "rigid": np.full_like(mu, settings.prior_rigid, dtype=float)}


def plot_evidence(recognition, png_path: str) -> None:
    """Draw ``recognition`` (a ``recognize.recognizer.Recognition``) to ``png_path``."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    result = recognition.result
    figure = Figure(figsize=(12.0, 4.8), layout="constrained")
    left, right = figure.subfigures(1, 2, width_ratios=[1.0, 1.3])
    _friction_panel(left.subplots(), recognition)
    top, bottom = right.subplots(2, 1, sharex=True)
    _residual_panels(top, bottom, recognition)
    figure.suptitle(f"recognized: {result.base}, interaction {result.interaction}"
                    + _probability_text(result.probabilities))
    _save_atomically(figure, png_path)


def _probability_text(probabilities) -> str:
    if not probabilities:
        return ""
    return "   (" + ", ".join(f"P({m}) = {probabilities[m]:.2f}" for m in INTERACTIONS if m in probabilities) + ")"


def _friction_panel(axes, recognition) -> None:
    settings = recognition.settings
    mu = None if recognition.mu_k is None else np.asarray(recognition.mu_k, float)
    mu = None if mu is None else mu[np.isfinite(mu)]
    axes.set_xlabel(r"kinetic friction estimate $\hat\mu_k = F_f / F_g$")
    if mu is None or len(mu) == 0:
        axes.text(0.5, 0.5, "no pad forces in this recording:\nno friction evidence",
                  ha="center", va="center", transform=axes.transAxes)
        axes.set_yticks([])
        return
    upper = max(1.5 * settings.mu_k, float(np.percentile(mu, 99.5)) * 1.05)
    axes.hist(mu, bins=40, range=(min(0.0, float(mu.min())), upper), density=True,
              color="0.75", edgecolor="0.5", label=r"$\hat\mu_k$ per sample")
    axes.set_ylabel("density of samples")
    curves = axes.twinx()
    grid = np.linspace(0.0, upper, 300)
    friction = recognition.result.extras.get("probabilities_friction") or {}
    for model, weight in friction_weight_curves(grid, settings).items():
        label = f"{model}" + (f": P = {friction[model]:.2f}" if model in friction else "")
        curves.plot(grid, weight, color=COLORS[model], linewidth=2, label=label)
    curves.set_ylabel("model weight per sample (times prior)")
    curves.set_ylim(bottom=0.0)
    handles = axes.get_legend_handles_labels()[0] + curves.get_legend_handles_labels()[0]
    labels = axes.get_legend_handles_labels()[1] + curves.get_legend_handles_labels()[1]
    curves.legend(handles, labels, loc="upper right", fontsize="small")
    axes.set_title(r"friction evidence (paper Fig. 4), expected $\bar\mu_k$ = " + f"{settings.mu_k:.2f}")


def _residual_panels(top, bottom, recognition) -> None:
    result = recognition.result
    t = np.asarray(recognition.t, float)
    thresholds = (result.evidence or {}).get("thresholds") or {}
    for base in BASES:
        key = f"{base}/free"
        if key in recognition.residuals:
            top.plot(t, _floored(1e3 * np.asarray(recognition.residuals[key]["position"], float)),
                     color=COLORS[base], label=base, linewidth=1.5 if base == result.base else 1.0)
    if "position_m" in thresholds:
        top.axhline(1e3 * thresholds["position_m"], color="k", linestyle="--", linewidth=1, label="error level")
    top.set_ylabel("position residual (mm)")
    top.set_yscale("log")
    top.legend(fontsize="small", loc="upper right")
    top.set_title("residuals per model")
    plotted = False
    for interaction in INTERACTIONS:
        values = recognition.residuals.get(f"{result.base}/{interaction}", {}).get("orientation")
        if values is not None and np.any(np.isfinite(values)):
            bottom.plot(t, _floored(np.degrees(np.asarray(values, float))), color=COLORS[interaction],
                        label=f"{result.base}/{interaction}")
            plotted = True
    if not plotted:
        bottom.text(0.5, 0.5, "no orientation in this recording", ha="center", va="center",
                    transform=bottom.transAxes)
    else:
        if "orientation_rad" in thresholds:
            bottom.axhline(np.degrees(thresholds["orientation_rad"]), color="k", linestyle="--", linewidth=1,
                           label="error level")
        bottom.set_yscale("log")
        bottom.legend(fontsize="small", loc="upper right")
    bottom.set_ylabel("orientation residual (deg)")
    bottom.set_xlabel("time (s)")


def _floored(values: np.ndarray, floor: float = 1e-3) -> np.ndarray:
    """Residual magnitudes for a log axis: zeros drawn at ``floor``, NaN kept as gaps."""
    return np.where(np.isnan(values), np.nan, np.maximum(np.abs(values), floor))


def _save_atomically(figure, png_path: str) -> None:
    write_atomically(png_path, lambda stream: figure.savefig(stream, format="png", dpi=110), RecognizeError)
