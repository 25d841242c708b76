"""``slipkit view RESULT.json TRAJ.json [TRAJ.json ...] [--html FILE]``.

Draws the recognized task and each trajectory's arm side by side in meshcat
(see :mod:`execute.view.compose`). Live (the default): a meshcat server on
127.0.0.1 only, whose URL is printed, until Ctrl-C. ``--html FILE``: one
self-contained page that opens from disk with no server, written whole or
not at all.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import time


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "view", help="show a result and its trajectories in the browser (meshcat)",
        description="Show the recognized constraint, the demonstration and each trajectory's "
                    "arm side by side in meshcat, animated.")
    parser.add_argument("result", metavar="RESULT.json", help="recognition result (slipkit recognize)")
    parser.add_argument("trajectories", metavar="TRAJ.json", nargs="+", help="joint trajectories (slipkit plan)")
    parser.add_argument("--recording", metavar="REC.csv",
                        help="draw the demonstration from this recording (default: from the result)")
    parser.add_argument("--tongs", metavar="FILE", help="tong geometry for --recording")
    add_output_arguments(parser)
    parser.set_defaults(func=run)


def add_output_arguments(parser: argparse.ArgumentParser) -> None:
    """``--html`` and ``--seconds``, shared with ``slipkit demo``."""
    parser.add_argument("--html", metavar="FILE",
                        help="write one self-contained page (opens from disk, no server) instead of serving")
    parser.add_argument("--seconds", type=float, metavar="S",
                        help="serve for S seconds, then stop (default: until Ctrl-C)")


def run(args) -> int:
    from execute.view import inputs

    result = inputs.check_result(inputs.read_json(args.result), args.result)
    trajectories = [inputs.check_trajectory(inputs.read_json(path), path) for path in args.trajectories]
    demonstration = None
    if args.recording:
        demonstration = demonstration_from_recording(args.recording, args.tongs)
    show(result, trajectories, args.trajectories, args.result, demonstration, args.html, args.seconds,
         title=f"slipkit view: {args.result}")
    return 0


def demonstration_from_recording(path: str, tongs: str | None):
    """The tong path of a recording, for drawing."""
    from recognize.recording import read_recording

    return demonstration_of(read_recording(path, tongs))


def demonstration_of(recording):
    """A :class:`execute.view.scene.Demonstration` from a ``recognize.recording.Recording``."""
    import numpy as np

    from execute.view.scene import Demonstration

    # Rows a dropout left without a grasp point are not drawn.
    rows = np.all(np.isfinite(recording.position), axis=1)
    quaternions = None if recording.quaternion is None else recording.quaternion[rows]
    return Demonstration(positions=recording.position[rows], quaternions=quaternions,
                         tong_p_grasp=None if quaternions is None
                         else np.asarray(recording.geometry.grasp_point, float))


def show(result, trajectories, sources, result_source, demonstration, html_path, seconds, title,
         stream=None, progress=None) -> None:
    """Build the scene, then write ``html_path`` or serve it live on 127.0.0.1.

    ``progress``: an ``execute.cli_demo.Progress`` to report the slow steps on.
    """
    stream = stream or sys.stdout
    from execute.view import compose, export
    from execute.view.server import LoopbackServer

    def step(text):
        return progress.step(text) if progress is not None else contextlib.nullcontext()

    with LoopbackServer() as server:
        with step("building the scene (arm meshes, animation)"):
            layout = compose.build_scene(server.visualizer, result, trajectories, sources, result_source,
                                         demonstration)
        if html_path:
            with step(f"writing {html_path}"):
                export.write_page(html_path, export.static_page(server.visualizer, title))
            print(f"wrote {html_path} ({', '.join(t['strategy'] for t in trajectories)}; "
                  f"animation {layout.duration_s:.1f} s): open it in a browser", file=stream)
            return
        print(f"meshcat: open {server.web_url} (serving on 127.0.0.1 only; Ctrl-C to stop)",
              file=stream, flush=True)
        serve(server, seconds)


def serve(server, seconds: float | None) -> None:
    """Keep the server up until Ctrl-C (or ``seconds``); the caller's ``with`` stops it."""
    deadline = None if seconds is None else time.monotonic() + seconds
    try:
        while deadline is None or time.monotonic() < deadline:
            if server.process.poll() is not None:
                from execute.exceptions import ExecuteError
                raise ExecuteError(f"meshcat server: stopped unexpectedly (exit status {server.process.returncode})")
            time.sleep(0.2)
    except KeyboardInterrupt:
        pass
