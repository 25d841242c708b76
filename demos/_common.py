"""What the teaching demos share: their two flags, and showing the comparison.

Each demo is ``python demos/NAME.py [--html FILE] [--lesson FILE] [--seconds S]``:
without ``--html`` or ``--lesson`` the scene is served live on 127.0.0.1 until
Ctrl-C (or S seconds); ``--lesson`` writes the demo's lesson page
(:mod:`slipkit.viewer.lesson`).
"""

from __future__ import annotations

import argparse
import os

import slipkit
from slipkit.cli.lesson import write_lesson_file
from slipkit.viewer.show import Report, demonstration_of
from slipkit.viewer.sources import Sources

#: Recordings shipped with the demos (their licence beside them).
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")


def parse(explanation: str) -> argparse.Namespace:
    """The demo's flags; prints ``explanation`` (the demo's docstring) first."""
    parser = argparse.ArgumentParser(description=explanation.strip().splitlines()[0])
    parser.add_argument("--html", metavar="FILE", help="write the page here instead of serving it live")
    parser.add_argument("--lesson", metavar="FILE", help="write the lesson page here (the demonstration explained)")
    parser.add_argument("--seconds", type=float, metavar="S", help="serve for S seconds only")
    args = parser.parse_args()
    print(explanation.strip() + "\n", flush=True)
    return args


def show(args, result, comparison, recording, title: str, recognition=None) -> None:
    """Print the comparison table and show both plans side by side (and write the lesson)."""
    print(comparison, flush=True)
    trajectories = [trajectory.to_dict() for trajectory in comparison.trajectories.values()]
    if args.lesson:
        written = write_lesson_file(args.lesson, result, trajectories, recognition=recognition, recording=recording,
                                    title=f"slipkit lesson: {title}", sources=Sources(str(recording.path)),
                                    comparison=comparison.summary())
        print(written, flush=True)
        if not args.html:
            return
    slipkit.view(result, trajectories, html=args.html, seconds=args.seconds,
                 demonstration=demonstration_of(recording), title=title,
                 report=Report(Sources(trajectories=[f"<{t['strategy']} plan>" for t in trajectories])))
