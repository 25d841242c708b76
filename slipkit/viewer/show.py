"""The viewer's entry points: :func:`view` (live, or a page) and :func:`export_html`.

Live: a meshcat server on 127.0.0.1 only, whose URL is printed, until Ctrl-C
or ``seconds``; the server is gone when the call returns, however it returns.
Page: meshcat's static export, one self-contained HTML file that opens from
disk with no server, written whole or not at all; making it starts no server
either (:mod:`slipkit.viewer.recorder`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import sys
import time

from slipkit.core.result import Result, as_result
from slipkit.core.validation import check_trajectory
from slipkit.viewer.exceptions import ViewerError
from slipkit.viewer.scene import TongPath
from slipkit.viewer.sources import Sources


@dataclasses.dataclass(frozen=True)
class Report:
    """How :func:`view` talks about its work: ``sources`` (names for messages),
    ``stream`` (where the URL or the written page is reported; default: stdout),
    ``progress`` (reports the slow steps: ``progress.step(text)`` is a context
    manager; ``slipkit.cli.demo.Progress`` prints them)."""

    sources: Sources = dataclasses.field(default_factory=Sources)
    stream: object = None
    progress: object = None


def view(result: Result | dict, trajectories: list, *, html: str | None = None, seconds: float | None = None,
         demonstration: TongPath | None = None, title: str = "slipkit", rollouts: dict | None = None,
         report: Report | None = None) -> None:
    """Show ``result`` and each of ``trajectories`` side by side, animated.

    Args:
        result: a recognition :class:`~slipkit.core.result.Result`, or its
            dictionary (contract §3).
        trajectories: ``execute.Trajectory`` objects or their dictionaries
            (contract §4), drawn side by side.
        html: write this page instead of serving live.
        seconds: serve for this long, then stop (default: until Ctrl-C).
        demonstration: the tong path to draw (a :class:`~slipkit.viewer.scene.TongPath`,
            e.g. :func:`demonstration_of` a recording; default: the result's ``demonstration``).
        title: the page's title.
        rollouts: strategy -> a ``slipkit rollout -o`` dict: the simulated handle and
            hand drawn over that strategy's plan (:mod:`slipkit.viewer.rollout_view`).
        report: names for messages, where to report and the slow steps' progress
            (:class:`Report`; default: ``result``, ``<trajectory 0>``..., stdout, none).
    """
    from slipkit.viewer import compose, export
    from slipkit.viewer.server import LoopbackServer

    report = report or Report()
    stream, progress, result_source = report.stream or sys.stdout, report.progress, report.sources.result
    sources = Sources(result_source, report.sources.trajectories
                      or [f"<trajectory {k}>" for k in range(len(trajectories))])
    result = as_result(result, result_source)
    # A Trajectory (execute) is drawn from its JSON form; the view does not import execute.
    trajectories = [t.to_dict() if hasattr(t, "to_dict") else t for t in trajectories]
    for trajectory, source in zip(trajectories, sources.trajectories):
        check_trajectory(trajectory, source)

    def step(text):
        return progress.step(text) if progress is not None else contextlib.nullcontext()

    if html:
        from slipkit.viewer.recorder import recording_visualizer

        visualizer = recording_visualizer()  # the page needs no server
        with step("building the scene (arm meshes, animation)"):
            layout = compose.build_scene(visualizer, result, trajectories, sources, demonstration, rollouts)
        with step(f"writing {html}"):
            export.write_page(html, export.static_page(visualizer, title))
        print(f"wrote {html} ({', '.join(t['strategy'] for t in trajectories)}; "
              f"animation {layout.duration_s:.1f} s): open it in a browser", file=stream)
        return
    with LoopbackServer() as server:
        with step("building the scene (arm meshes, animation)"):
            compose.build_scene(server.visualizer, result, trajectories, sources, demonstration, rollouts)
        print(f"meshcat: open {server.web_url} (serving on 127.0.0.1 only; Ctrl-C to stop)",
              file=stream, flush=True)
        _serve(server, seconds)


def export_html(path: str, result: Result | dict, trajectories: list, **options) -> None:
    """Write the scene of :func:`view` to the page ``path`` (whole or not at all),
    silently unless ``report.stream`` is given; ``options`` are :func:`view`'s keyword arguments."""
    report = options.get("report") or Report()
    if report.stream is None:
        options["report"] = dataclasses.replace(report, stream=io.StringIO())
    view(result, trajectories, html=path, **options)


def demonstration_of(recording) -> TongPath:
    """The tong path of a ``recognize.Recording``, for drawing (rows a dropout
    left without a grasp point are not drawn)."""
    import numpy as np

    rows = np.all(np.isfinite(recording.position), axis=1)
    quaternions = None if recording.quaternion is None else recording.quaternion[rows]
    return TongPath(positions=recording.position[rows], quaternions=quaternions,
                         tong_p_grasp=None if quaternions is None
                         else np.asarray(recording.geometry.grasp_point, float), t=recording.t[rows])


def _serve(server, seconds: float | None) -> None:
    """Keep the server up until Ctrl-C (or ``seconds``); the caller's ``with`` stops it."""
    deadline = None if seconds is None else time.monotonic() + seconds
    try:
        while deadline is None or time.monotonic() < deadline:
            if server.process.poll() is not None:
                raise ViewerError(f"meshcat server: stopped unexpectedly (exit status {server.process.returncode})")
            time.sleep(0.2)
    except KeyboardInterrupt:
        pass
