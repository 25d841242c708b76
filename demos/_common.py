"""What the teaching demos share: their two flags, and showing the comparison.

Each demo is ``python demos/NAME.py [--html FILE] [--seconds S]``: without
``--html`` the scene is served live on 127.0.0.1 until Ctrl-C (or S seconds).
"""

from __future__ import annotations

import argparse
import os

import slipkit
from slipkit.viewer.show import demonstration_of

#: Recordings shipped with the demos (their licence beside them).
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")


def parse(explanation: str) -> argparse.Namespace:
    """The demo's flags; prints ``explanation`` (the demo's docstring) first."""
    parser = argparse.ArgumentParser(description=explanation.strip().splitlines()[0])
    parser.add_argument("--html", metavar="FILE", help="write the page here instead of serving it live")
    parser.add_argument("--seconds", type=float, metavar="S", help="serve for S seconds only")
    args = parser.parse_args()
    print(explanation.strip() + "\n", flush=True)
    return args


def show(args, result, comparison, recording, title: str) -> None:
    """Print the comparison table and show both plans side by side."""
    print(comparison, flush=True)
    trajectories = [trajectory.to_dict() for trajectory in comparison.trajectories.values()]
    slipkit.view(result, trajectories, html=args.html, seconds=args.seconds,
                 demonstration=demonstration_of(recording), title=title,
                 trajectory_sources=[f"<{t['strategy']} plan>" for t in trajectories])
