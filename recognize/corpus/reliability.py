"""How well a corpus's stated confidence matches its accuracy: the
reliability table and diagram (predicted probability of the answer being
right, ``confidence.probability``, against the fraction observed right), and
where the ambiguous flag fell.

A recording counts when its base is labelled; it is right when neither its
base nor its labelled interaction is a miss (``recognize.corpus.evaluation``).
"""

from __future__ import annotations

import io

import numpy as np

EDGES = (0.0, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99, 1.0)


def reliability(rows: list) -> dict:
    """``bins`` (low, high, n, mean predicted, observed) over ``EDGES``, and
    the flag counts: ``right``, ``right_flagged``, ``wrong``, ``wrong_unflagged``."""
    scored = [row for row in rows if row["base_ok"] is not None and row.get("probability") is not None]
    predicted = np.array([row["probability"] for row in scored], float)
    right = np.array([not row["miss"] for row in scored], bool)
    flagged = np.array([bool(row.get("ambiguous")) for row in scored], bool)
    bins = []
    for k, (low, high) in enumerate(zip(EDGES[:-1], EDGES[1:])):
        inside = (predicted >= low) & ((predicted < high) if k < len(EDGES) - 2 else (predicted <= high))
        if inside.any():
            bins.append({"low": low, "high": high, "n": int(inside.sum()),
                         "predicted": float(predicted[inside].mean()), "observed": float(right[inside].mean())})
    return {"bins": bins, "right": int(right.sum()), "right_flagged": int((right & flagged).sum()),
            "wrong": int((~right).sum()), "wrong_unflagged": int((~right & ~flagged).sum())}


def reliability_png(table: dict) -> bytes:
    """The reliability diagram: observed against predicted accuracy per bin
    (marker area by count), with the diagonal a calibrated recognizer keeps to."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, ax = plt.subplots(figsize=(4.2, 4.0))
    ax.plot([0, 1], [0, 1], color="#999", linestyle="--", linewidth=1, label="calibrated")
    bins = table["bins"]
    if bins:
        ax.scatter([b["predicted"] for b in bins], [b["observed"] for b in bins],
                   s=[30 + 8 * np.sqrt(b["n"]) ** 2 / max(1, len(bins)) for b in bins], color="#1f5fa8",
                   label="recordings (area: count)", zorder=3)
        ax.plot([b["predicted"] for b in bins], [b["observed"] for b in bins], color="#1f5fa8", linewidth=1)
    ax.set_xlim(0, 1.02)
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("predicted probability of being right")
    ax.set_ylabel("observed fraction right")
    ax.set_title("reliability", fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    figure.tight_layout()
    stream = io.BytesIO()
    figure.savefig(stream, format="png", dpi=110)
    plt.close(figure)
    return stream.getvalue()
