"""``slipkit view RESULT.json TRAJ.json [TRAJ.json ...] [--html FILE]``.

Draws the recognized task and each trajectory's arm side by side in meshcat
(see :mod:`slipkit.viewer`). Live (the default): a meshcat server on
127.0.0.1 only, whose URL is printed, until Ctrl-C. ``--html FILE``: one
self-contained page that opens from disk with no server, written whole or
not at all.
"""

from __future__ import annotations

import argparse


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
    from slipkit.core.validation import read_json
    from slipkit.viewer.show import demonstration_of, view

    demonstration = None
    if args.recording:
        from recognize.readers.recording import read_recording

        demonstration = demonstration_of(read_recording(args.recording, args.tongs))
    view(read_json(args.result), [read_json(path) for path in args.trajectories], html=args.html,
         seconds=args.seconds, demonstration=demonstration, title=f"slipkit view: {args.result}",
         result_source=args.result, trajectory_sources=args.trajectories)
    return 0
