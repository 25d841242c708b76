"""``slipkit view RESULT.json TRAJ.json [TRAJ.json ...] [--html FILE]``.

Draws the recognized task and each trajectory's arm side by side in meshcat
(see :mod:`slipkit.viewer`). Live (the default): a meshcat server on
127.0.0.1 only, whose URL is printed, until Ctrl-C. ``--html FILE``: one
self-contained page that opens from disk with no server, written whole or
not at all.
"""

from __future__ import annotations

import argparse
import math

from slipkit.cli.command_help import add_command


def register(subparsers) -> None:
    parser = add_command(
        subparsers, "view", help="show a result and its trajectories in the browser (meshcat)",
        description="Show the recognized constraint, the demonstration and each trajectory's "
                    "arm side by side in meshcat, animated.",
        examples=[("slipkit view door.result.json door.rigid.json door.slip.json",
                   "two plans side by side, live on 127.0.0.1 until Ctrl-C"),
                  ("slipkit view door.result.json door.rigid.json --html door.html",
                   "the same as one page that opens from disk"),
                  ("slipkit view door.result.json door.slip.json --rollout door.slip.rollout.json",
                   "the slip plan with the handle and hand as MuJoCo moved them (slipkit rollout -o)")])
    parser.add_argument("result", metavar="RESULT.json", help="recognition result (slipkit recognize)")
    parser.add_argument("trajectories", metavar="TRAJ.json", nargs="+", help="joint trajectories (slipkit plan)")
    parser.add_argument("--recording", metavar="REC.csv",
                        help="draw the demonstration from this recording (default: from the result)")
    parser.add_argument("--tongs", metavar="FILE", help="tong geometry for --recording")
    parser.add_argument("--rollout", metavar="ROLLOUT.json", action="append", default=[],
                        help="draw this rollout (slipkit rollout -o) over the plan of its strategy (repeatable)")
    add_output_arguments(parser)
    parser.set_defaults(func=run)


def add_output_arguments(parser: argparse.ArgumentParser) -> None:
    """``--html`` and ``--seconds``, shared with ``slipkit demo``."""
    parser.add_argument("--html", metavar="FILE",
                        help="write one self-contained page (opens from disk, no server) instead of serving")
    parser.add_argument("--seconds", type=float, metavar="S",
                        help="serve for S seconds, then stop (default: until Ctrl-C)")


def check_output_arguments(args: argparse.Namespace) -> None:
    """Before any work: ``--html`` can be written (``--html ''`` is an error, not a live
    server), ``--seconds`` is a positive number of seconds."""
    from slipkit.core.errors import SlipkitError
    from slipkit.core.files import check_output_option

    check_output_option("--html", args.html)
    if args.seconds is not None and not (math.isfinite(args.seconds) and args.seconds > 0):
        raise SlipkitError(f"--seconds {args.seconds:g}: must be a positive number of seconds", key="--seconds")


def run(args) -> int:
    from slipkit.core.validation import read_json
    from slipkit.viewer.exceptions import ViewerError
    from slipkit.viewer.rollout_view import rollout_poses
    from slipkit.viewer.show import Report, demonstration_of, view
    from slipkit.viewer.sources import Sources

    check_output_arguments(args)
    demonstration = None
    if args.recording:
        from recognize.readers.recording import read_recording

        demonstration = demonstration_of(read_recording(args.recording, args.tongs))
    trajectories = [read_json(path) for path in args.trajectories]
    rollouts = {}
    for path in args.rollout:
        rollout = read_json(path)
        rollout_poses(rollout, path)
        if rollout.get("strategy") not in [trajectory.get("strategy") for trajectory in trajectories]:
            raise ViewerError(f"{path}: key 'strategy': {rollout.get('strategy')!r} is not the strategy of "
                              "any trajectory given", file=path, key="strategy")
        rollouts[rollout["strategy"]] = rollout
    view(read_json(args.result), trajectories, html=args.html,
         seconds=args.seconds, demonstration=demonstration, title=f"slipkit view: {args.result}",
         rollouts=rollouts, report=Report(Sources(args.result, args.trajectories)))
    return 0
