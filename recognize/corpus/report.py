"""The evaluation of a corpus as one HTML page (``slipkit evaluate --report OUT.html``).

The page holds the figures, the confusion matrix as an embedded PNG (a data URI, so
the page needs no file of its own), the per-source table, the misses with their
runner-up, and one row per recording linking its evidence plot (``recognize.plot``),
which lives beside the page. Written whole or not at all.
"""

from __future__ import annotations

import base64
import html
import io

import numpy as np

from recognize.corpus.reliability import reliability_png
from slipkit.core.files import write_text_atomically


def confusion_png(confusion: dict) -> bytes:
    """The confusion matrix (rows truth, columns recognized) drawn as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    labels, counts = confusion["labels"], np.array(confusion["counts"])
    size = 1.2 + 0.55 * len(labels)
    figure = Figure(figsize=(size + 1.0, size), layout="constrained")
    ax = figure.subplots()
    ax.imshow(counts, cmap="Blues", vmin=0)
    for (i, j), count in np.ndenumerate(counts):
        if count:
            ax.text(j, i, str(count), ha="center", va="center", fontsize=8,
                    color="white" if count > counts.max() / 2 else "black")
    ax.set_xticks(range(len(labels)), labels, rotation=60, ha="right", fontsize=7)
    ax.set_yticks(range(len(labels)), labels, fontsize=7)
    ax.set_xlabel("recognized")
    ax.set_ylabel("truth")
    stream = io.BytesIO()
    figure.savefig(stream, format="png", dpi=110)
    return stream.getvalue()


def _number(value, digits: int = 3, scale: float = 1.0) -> str:
    return "–" if value is None else f"{value * scale:.{digits}f}"


def _table(header: list, rows: list) -> str:
    head = "".join(f"<th>{html.escape(str(cell))}</th>" for cell in header)
    body = "".join("<tr>" + "".join(f"<td>{cell}</td>" for cell in row) + "</tr>" for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _runner_up(row) -> str:
    second = row.get("runner_up")
    if not second:
        return ""
    if "probability" in second:
        return html.escape(f"{second['label']} (P {second['probability']:.2f})")
    return html.escape(f"{second['label']} ({second['exceedances']} vs {second['chosen_exceedances']} exceedances)")


def _error_text(statistics, unit: str, scale: float = 1.0) -> str:
    if statistics is None:
        return "–"
    return (f"median {statistics['median'] * scale:.2f} {unit}, p90 {statistics['p90'] * scale:.2f}, "
            f"max {statistics['max'] * scale:.2f} (n {statistics['n']})")


def report_html(figures: dict, title: str, evidence: dict[str, str]) -> str:
    """The page's text. ``evidence``: stem -> the evidence plot's address relative to the page."""
    esc = html.escape
    summary = _table(["recordings", "base accuracy", "overall accuracy", "slip TPR", "axis error",
                      "centre error"],
                     [[figures["n"], _number(figures["base_accuracy"]),
                       f"{_number(figures['overall_accuracy'])} (of {figures['interaction_labelled']})",
                       f"{_number(figures['slip_tpr'])} (of {figures['slip_labelled']})",
                       _error_text(figures["axis_error_deg"], "deg"),
                       _error_text(figures["centre_error_m"], "mm", 1e3)]])
    sources = _table(["source", "n", "base accuracy", "overall accuracy", "slip TPR"],
                     [[esc(source), s["n"], _number(s["base_accuracy"]), _number(s["overall_accuracy"]),
                       _number(s["slip_tpr"])] for source, s in figures["per_source"].items()])
    misses = _table(["recording", "truth", "recognized", "runner-up"],
                    [[esc(m["stem"]), esc(m["truth"] or ""), esc(m["recognized"]), _runner_up(m)]
                     for m in figures["misses"]]) if figures["misses"] else "<p>none</p>"
    rows = []
    for row in figures["recordings"]:
        plot = evidence.get(row["stem"])
        link = f'<a href="{esc(plot, quote=True)}">evidence</a>' if plot else ""
        mark = "miss" if row["miss"] else "ok"
        p = row["probabilities"]
        rows.append([esc(row["stem"]), esc(row["source"]), esc(row["truth"] or "unlabelled"), esc(row["recognized"]),
                     f'<span class="{mark}">{mark}</span>',
                     "" if p is None else esc(" / ".join(f"{p[m]:.2f}" for m in ("rigid", "slip", "free"))),
                     _number(row["axis_error_deg"], 2), _number(row["centre_error_m"], 1, 1e3), _runner_up(row), link])
    recordings = _table(["recording", "source", "truth", "recognized", "", "P rigid / slip / free",
                         "axis error (deg)", "centre error (mm)", "runner-up", "plot"], rows)
    picture = base64.b64encode(confusion_png(figures["confusion"])).decode("ascii")
    table = figures["reliability"]
    diagram = base64.b64encode(reliability_png(table)).decode("ascii")
    calibration = _table(["predicted", "recordings", "mean predicted", "observed"],
                         [[f"{b['low']:.2f}-{b['high']:.2f}", b["n"], _number(b["predicted"]), _number(b["observed"])]
                          for b in table["bins"]])
    flags = (f"<p>flagged ambiguous: {table['right_flagged']} of {table['right']} right answers; "
             f"not flagged: {table['wrong_unflagged']} of {table['wrong']} wrong ones</p>")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{esc(title)}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; }} table {{ border-collapse: collapse; margin-bottom: 1.5em; }}
td, th {{ border: 1px solid #ccc; padding: 0.2em 0.6em; font-size: 0.9em; text-align: left; }}
.miss {{ color: #b00; font-weight: bold; }} .ok {{ color: #070; }}
</style></head><body>
<h1>{esc(title)}</h1>
{summary}
<h2>Confusion matrix (rows truth)</h2>
<img alt="confusion matrix" src="data:image/png;base64,{picture}">
<h2>Reliability (predicted probability of being right against the observed accuracy)</h2>
<img alt="reliability diagram" src="data:image/png;base64,{diagram}">
{calibration}
{flags}
<h2>Per source</h2>
{sources}
<h2>Misses</h2>
{misses}
<h2>Recordings</h2>
{recordings}
</body></html>
"""


def write_report(path, figures: dict, title: str, evidence: dict[str, str]) -> None:
    """Write the page to ``path``, whole or not at all."""
    write_text_atomically(path, report_html(figures, title, evidence))
