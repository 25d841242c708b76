"""``slipkit rollout RESULT.json TRAJ.json``: try a planned trajectory in contact physics (MuJoCo).

``[-o ROLLOUT.json] [--json] [--mode hand|arm] [--sweep-grip] [--grip-scale K]``
and the planner's grip assumptions (``--load-force``, ``--handle-torque``,
``--handle-radius``, ``--mu``) when the plan was made with others.

Exit status: 0 when the rollout succeeds, 1 when it fails (the verdict says
why; ``-o`` is still written), 2 on a user error (one line) or when MuJoCo is
not installed (``pip install 'slipkit[physics]'``). ``--sweep-grip`` exits 0
once the sweep is done.
"""

from __future__ import annotations

import json
import math
import sys


def register(subparsers) -> None:
    from slipkit.cli.command_help import add_command

    parser = add_command(
        subparsers, "rollout", help="try a trajectory in MuJoCo against its mechanism (slipkit[physics])",
        description="Run a planned trajectory in contact physics against the mechanism its result "
                    "describes, and say whether the handle really did what the plan promised.",
        examples=[("slipkit rollout door.result.json door.slip.json",
                   "the slip plan tried with its own grip force: a summary and the verdict"),
                  ("slipkit rollout door.result.json door.slip.json --grip-scale 5 --json",
                   "the same with five times the grip, as one JSON object"),
                  ("slipkit rollout door.result.json door.rigid.json --sweep-grip",
                   "the grip at which the grasp holds, measured against the planner's formula")])
    parser.add_argument("result", metavar="RESULT.json", help="recognition result (contract §3)")
    parser.add_argument("trajectory", metavar="TRAJ.json", help="planned trajectory (contract §4)")
    parser.add_argument("-o", "--output", metavar="ROLLOUT.json",
                        help="write the rollout (figures, verdict and time series) here")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the summary")
    parser.add_argument("--mode", choices=("hand", "arm"), default="hand",
                        help="hand: the hand follows the planned tool pose (default); arm: the whole arm "
                             "tracks the planned joints")
    parser.add_argument("--sweep-grip", action="store_true",
                        help="run the plan at a range of grip forces and measure the grip window")
    parser.add_argument("--grip-scale", type=float, default=1.0, metavar="K",
                        help="multiply the trajectory's grip force by K (default 1: as written)")
    for flag, key, text in (("--load-force", "load_force_N", "force the mechanism resists with at the handle, N"),
                            ("--handle-torque", "handle_torque_Nm", "couple the plan allows for turning the "
                                                                    "handle in the fingers, N·m"),
                            ("--handle-radius", "handle_radius_m", "handle radius, m"),
                            ("--mu", "mu", "pad friction coefficient")):
        parser.add_argument(flag, type=float, dest=key, metavar="X",
                            help=f"{text} (default: the planner's, or the plan's own mu)")
    parser.set_defaults(func=run)


def _settings(args):
    from execute.exceptions import ExecuteError
    from execute.physics.settings import RolloutSettings

    changes = {}
    for key in ("load_force_N", "handle_torque_Nm", "handle_radius_m", "mu"):
        value = getattr(args, key)
        if value is not None:
            if not (math.isfinite(value) and value > 0):
                flag = "--" + key.rsplit("_", 1)[0].replace("_", "-") if key != "mu" else "--mu"
                raise ExecuteError(f"{flag} {value!r}: expected a positive number", key=key)
            changes[key] = value
    return RolloutSettings(**changes)


def run(args) -> int:
    from execute.physics.sweep import sweep_grip, sweep_summary
    from execute.physics.trial import rollout
    from slipkit.core.files import json_ready, write_json_atomically
    from slipkit.core.validation import read_json

    if args.output is not None and not args.output.strip():
        from slipkit.core.errors import SlipkitError
        raise SlipkitError("-o '': expected a file name", key="output")
    result, trajectory = read_json(args.result), read_json(args.trajectory)
    settings = _settings(args)
    if args.sweep_grip:
        sweep = sweep_grip(result, trajectory, args.mode, settings, source=args.result,
                           trajectory_source=args.trajectory)
        if args.output:
            write_json_atomically(args.output, json_ready(sweep))
        print(json.dumps(json_ready(sweep)) if args.json else sweep_summary(sweep))
        return 0
    answer = rollout(result, trajectory, args.mode, settings, grip_scale=args.grip_scale,
                     source=args.result, trajectory_source=args.trajectory)
    if args.output:
        answer.write(args.output)
    if args.json:
        print(json.dumps(answer.to_dict(series=False)))
    else:
        print(answer.summary())
        if args.output:
            print(f"wrote {args.output}", file=sys.stderr)
    return 0 if answer.success else 1
