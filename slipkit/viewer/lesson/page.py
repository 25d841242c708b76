"""The lesson as one HTML page: every script, style and datum inside it.

The page is meshcat's viewer script (from the meshcat wheel, as in its own
static export), the scene's drawing commands, the lesson's data as JSON, and
this package's ``lesson.css``, ``plot.js``, ``grip.js``, ``scene.js``,
``steps.js`` and ``lesson.js``.
Nothing is fetched: it opens from ``file://`` with the network off. The
commands are replayed synchronously by ``lesson.js`` (meshcat's own page
replays them through ``fetch`` of data URLs, whose end a script cannot see).
"""

from __future__ import annotations

import html
import json
import os
from importlib import resources

from slipkit.core.files import write_text_atomically
from slipkit.viewer.exceptions import ViewerError

ASSETS = ("plot.js", "grip.js", "scene.js", "steps.js", "lesson.js")


def asset(name: str) -> str:
    """A file shipped with this package (its JavaScript and CSS)."""
    return resources.files("slipkit.viewer.lesson").joinpath(name).read_text(encoding="utf-8")


def meshcat_script() -> str:
    from meshcat.servers import zmqserver

    with open(os.path.join(zmqserver.VIEWER_ROOT, "main.min.js"), encoding="utf-8") as stream:
        return stream.read()


def script_json(value) -> str:
    """JSON safe inside a ``<script>`` element (no ``</`` can close it)."""
    return json.dumps(value, allow_nan=False, separators=(",", ":")).replace("</", "<\\/")


def lesson_page(lesson: dict) -> str:
    """The page for ``lesson`` (:func:`slipkit.viewer.lesson.build.lesson_data`)."""
    title = html.escape(lesson["title"])
    scripts = "\n".join(f"<script>\n{asset(name)}\n</script>" for name in ASSETS)
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>
{asset("lesson.css")}
</style>
</head>
<body>
<header><h1>{title}</h1><p id="summary"></p></header>
<main>
<section id="stage">
  <div id="scene-column">
    <div id="meshcat-pane"></div>
    <p id="scene-caption"></p>
    <div id="time-controls">
      <button id="play" type="button" aria-label="play">Play</button>
      <input id="time" type="range" aria-label="time (s)">
      <output id="time-readout" for="time"></output>
    </div>
    <ul id="legend"></ul>
  </div>
  <div id="decision"><h2>How slipkit decided</h2><div id="steps"></div></div>
</section>
<section id="evidence"><h2>The evidence over time</h2><p class="lead" id="evidence-lead"></p>
  <div id="evidence-panels" class="panels"></div></section>
<section id="grip"><h2>Rigid against slip: how hard to squeeze</h2><p class="lead" id="grip-lead"></p>
  <p id="recommendation"></p>
  <div id="grip-controls">
    <label for="mu">friction coefficient &mu; <output id="mu-readout" for="mu"></output></label>
    <input id="mu" type="range" min="0.05" max="1.5" step="any">
    <label for="force">grip force N <output id="force-readout" for="force"></output></label>
    <input id="force" type="range" min="0" step="any">
  </div>
  <div id="verdicts"></div>
  <div id="plan-panels" class="panels"></div></section>
</main>
<footer id="footer"></footer>
<script>
{meshcat_script()}
</script>
<script id="slipkit-lesson" type="application/json">{script_json(lesson)}</script>
{scripts}
</body>
</html>
"""


def write_page(path: str, text: str) -> None:
    """Write ``text`` to ``path`` whole or not at all."""
    write_text_atomically(path, text, ViewerError)
