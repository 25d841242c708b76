"""``slipkit plan`` and ``slipkit compare``: a recognition result to a joint trajectory.

``slipkit plan RESULT.json --robot NAME --strategy rigid|slip|free [-o TRAJ.json]``
(contract section 5). ``--strategy both`` (or ``slipkit compare``) plans every
strategy from one base placement and prints the comparison table; with ``-o``
it writes the recommended strategy's trajectory; when none is feasible, the
recognized interaction's (else the first applicable one's), with ``feasible: false``.

Robots: ``--robot NAME`` takes the tuned arms (panda, ur5, xarm7) and any
other example-robot-data model; ``--urdf FILE --tool-frame NAME [--srdf FILE]
[--package-dir DIR] [--slip-axis X Y Z]`` the user's own. Output:
``--format json|csv|ros`` for ``-o`` (:mod:`execute.export`) and ``--bag OUT``
for a ROS 2 bag. Environment: ``--no-environment`` and the size flags of
:class:`execute.environment.EnvironmentSettings`.

Exit status: 0 when the written/printed plan is feasible, 1 when the arm cannot
follow the path (the trajectory is still written, with ``feasible: false`` and
``infeasible`` saying where and why), 2 on a user error.
"""

from __future__ import annotations

import json
import math
import sys

from slipkit.cli.arm_flags import arm_from_args, default_notes
from slipkit.cli.command_help import add_command, option_groups
from slipkit.cli.result_input import ambiguity_warning, read_result

STRATEGY_CHOICES = ("rigid", "slip", "free", "both")


def _add_common(parser, strategy: bool) -> None:
    """The options of ``plan`` (``strategy``: with ``--strategy``) and ``compare``, in their groups."""
    groups = option_groups(parser, ("task", "arm", "limits", "environment", "grip", "output"))
    parser.add_argument("result", metavar="RESULT.json",
                        help="recognition result (slipkit recognize --json output, one result)")
    if strategy:
        groups.task.add_argument("--strategy", choices=STRATEGY_CHOICES,
                                 help="rigid, slip, free, or both (compare); default: the "
                                      "recognized interaction")
    groups.arm.add_argument("--robot", default="panda", metavar="NAME", help="arm to plan for (default: panda): "
                            "panda, ur5, xarm7 (tuned) or another example-robot-data arm")
    groups.arm.add_argument("--urdf", metavar="FILE", help="plan for this URDF instead of --robot "
                            "(with --tool-frame)")
    groups.arm.add_argument("--tool-frame", metavar="NAME", help="frame of the held point (--urdf; "
                            "or another frame of an example-robot-data model)")
    groups.arm.add_argument("--srdf", metavar="FILE", help="the URDF's SRDF (self-collision pairs, "
                            "reference posture)")
    groups.arm.add_argument("--package-dir", action="append", default=[], metavar="DIR",
                            help="where package:// paths of the URDF resolve (repeatable)")
    groups.arm.add_argument("--slip-axis", nargs=3, type=float, metavar=("X", "Y", "Z"),
                            help="the gripper's slip axis in the tool frame (--urdf; default x)")
    groups.arm.add_argument("--tool-offset", nargs=3, type=float, metavar=("X", "Y", "Z"),
                            help="the held point in the tool frame, m, for a bare flange (e.g. 0 0 0.15: a "
                                 "gripper 0.15 m long); a stand-in gripper is modelled and drawn")
    groups.arm.add_argument("--tool-rpy", nargs=3, type=float, metavar=("R", "P", "Y"),
                            help="with --tool-offset: the tool axes turned by roll, pitch, yaw (deg)")
    groups.limits.add_argument("--max-acceleration", nargs="+", type=float, metavar="A",
                               help="joint acceleration limits, rad/s^2 (one for all joints, or one "
                                    "per joint) instead of the arm's documented ones")
    groups.limits.add_argument("--max-grip-force", type=float, metavar="N",
                               help="the gripper's continuous grip-force rating instead of the arm's")
    groups.output.add_argument("-o", "--output", metavar="FILE",
                               help="write the trajectory here (in --format: JSON, CSV or ROS YAML)")
    groups.output.add_argument("--format", choices=("json", "csv", "ros", "moveit"),
                               help="-o format (default: from -o's extension, .json, .csv, .yaml): json "
                                    "(contract), csv, ros (one trajectory_msgs/JointTrajectory as YAML) "
                                    "or moveit (moveit_msgs/DisplayTrajectory as YAML)")
    groups.output.add_argument("--bag", metavar="OUT", help="also write a ROS 2 bag (a new folder): the "
                               "trajectory, the grip force, /tf_static, feasibility in its metadata")
    groups.output.add_argument("--stamp", type=float, metavar="SECONDS",
                               help="start time of the ROS outputs, s since the Unix epoch (default: "
                                    "now for --bag, 0 = on receipt in YAML)")
    groups.output.add_argument("--physics", action="store_true",
                               help="compare: also try each feasible plan in MuJoCo (slipkit[physics]) and "
                                    "recommend only strategies that succeed there")
    groups.environment.add_argument("--no-environment", action="store_true",
                                    help="do not model the door, drawer, cabinet or surface")
    for flag, key, text, default in ENVIRONMENT_FLAGS:
        groups.environment.add_argument(flag, type=float, metavar="M", dest=key,
                                        help=f"{text} (default {default:g} m)")
    groups.task.add_argument("--range", nargs=2, metavar=("START", "END"),
                             help="coordinate range instead of the demonstrated one: degrees for "
                                  "axial, metres for prismatic, U,V metres for planar")
    groups.task.add_argument("--duration", type=float, metavar="S",
                             help="duration (s) of the --range motion (minimum-jerk profile)")
    groups.task.add_argument("--rate", type=float, default=100.0, metavar="HZ",
                             help="trajectory sample rate (default 100)")
    groups.arm.add_argument("--base-position", nargs=3, type=float, metavar=("X", "Y", "Z"),
                            help="place the arm's base here (world, m) instead of searching")
    groups.arm.add_argument("--base-yaw", type=float, metavar="DEG",
                            help="base rotation about the world's up with --base-position (deg, default 0)")
    groups.arm.add_argument("--up", nargs=3, type=float, metavar=("X", "Y", "Z"),
                            help="the world's up in the recording's frame (default: the result's "
                                 "'up', else 0 0 1): the base stands upright in it")
    groups.limits.add_argument("--max-time-scale", type=float, default=10.0, metavar="S",
                               help="slowest allowed, as a multiple of the demonstrated time (default 10)")
    groups.grip.add_argument("--mu", type=float, metavar="MU",
                             help="friction coefficient for the grip force (default: the recognized "
                                  "mu_k of a slip demonstration; a rigid one's ratio is only a lower "
                                  "bound: max(bound, 0.58))")
    groups.grip.add_argument("--handle-radius", type=float, default=0.015, metavar="M",
                             help="handle radius for the grip force (default 0.015 m)")
    groups.grip.add_argument("--load-force", type=float, default=10.0, metavar="N",
                             help="force the grasp passes to the handle (default 10 N)")
    groups.output.add_argument("--json", action="store_true", help="print the trajectory JSON to stdout")
    groups.task.add_argument("--model", choices=("recognized", "runner-up"), default="recognized",
                             help="plan the recognized model (default) or the runner-up of an ambiguous result")


#: (flag, execute.environment.EnvironmentSettings field, help, its default): the
#: defaults are written out so that ``slipkit --help`` loads no numpy
#: (tests/cli/test_plan.py checks them against the settings).
ENVIRONMENT_FLAGS = (
    ("--leaf-height", "leaf_half_height_m", "door leaf above and below the handle", 0.3),
    ("--handle-standoff", "handle_standoff_m", "handle axis to the door, drawer front or surface",
     0.05),
    ("--cabinet-size", "cabinet_half_m", "cabinet face around the rail", 0.4),
    ("--surface-margin", "surface_margin_m", "surface beyond the demonstrated patch", 0.15),
    ("--clearance", "clearance_m", "least distance from the arm to the environment", 0.01),
)


#: ``plan`` and ``compare``'s usage line: argparse's lists every option.
USAGE = "slipkit {} RESULT.json [--robot NAME | --urdf FILE --tool-frame NAME] {}[-o FILE] [options]"


def register(subparsers) -> None:
    plan_parser = add_command(
        subparsers, "plan", help="plan a joint trajectory from a recognition result",
        description="Plan a joint trajectory (rigid grasp, controlled slip, or free "
                    "orientation) for a recognition result.",
        usage=USAGE.format("plan", "[--strategy rigid|slip|free|both] "),
        examples=[("slipkit plan door.result.json -o door.json",
                   "the recognized interaction on the Panda, written as contract JSON"),
                  ("slipkit plan door.result.json --robot ur5 --strategy slip -o door.csv --format csv",
                   "a slipping grasp on the UR5, as a CSV of joint positions"),
                  ("slipkit plan door.result.json --urdf arm.urdf --tool-frame tool0 --tool-offset 0 0 0.15",
                   "your own arm from its URDF, holding 0.15 m out along the flange's z")])
    _add_common(plan_parser, strategy=True)
    plan_parser.set_defaults(func=run)
    compare_parser = add_command(
        subparsers, "compare", help="plan every strategy and compare them",
        description="Plan rigid, slip and free from one base placement and print a table.",
        usage=USAGE.format("compare", ""),
        examples=[("slipkit compare door.result.json", "rigid, slip and free on the Panda, side by side"),
                  ("slipkit compare door.result.json --robot xarm7 -o best.json",
                   "on the xArm7, the recommended plan written")])
    _add_common(compare_parser, strategy=False)
    compare_parser.set_defaults(func=run, strategy="both")


def derivation_note(result, args) -> str | None:
    """One line when planning a ``--range`` needs what the result does not give (a
    result with only the contract's keys): an axial one's angle-0 direction."""
    from execute.task import derived_zero_direction

    zero = derived_zero_direction(result)
    if zero is None or args.range is None:
        return None
    return (f"slipkit plan: note: {args.result}: no parameters.zero_direction: the --range angles count from "
            f"[{', '.join(f'{value:.3f}' for value in zero)}] (perpendicular to the axis)")


def parse_range(values: list[str], base: str):
    """``--range START END`` in the constraint's coordinate: (rad, rad) for axial
    (given in degrees), (m, m) for prismatic, two (u, v) pairs in m for planar
    (given as ``U,V``)."""
    from execute.exceptions import ExecuteError

    def numbers(text: str) -> tuple[float, ...]:
        try:
            parsed = tuple(float(part) for part in text.split(","))
        except ValueError:
            raise ExecuteError(f"--range: not a number: {text!r}", key="--range") from None
        if not all(math.isfinite(value) for value in parsed):
            raise ExecuteError(f"--range: not a finite number: {text!r}", key="--range")
        return parsed

    ends = [numbers(text) for text in values]
    if base == "planar":
        if any(len(end) != 2 for end in ends):
            raise ExecuteError(f"--range: a planar range is two U,V pairs in metres, got {' '.join(values)}",
                               key="--range")
        return tuple(ends)
    if any(len(end) != 1 for end in ends):
        raise ExecuteError(f"--range: an {base} range is two numbers, got {' '.join(values)}", key="--range")
    start, end = ends[0][0], ends[1][0]
    return (math.radians(start), math.radians(end)) if base == "axial" else (start, end)


def settings_from_args(args, result):
    import dataclasses

    import numpy as np
    import pinocchio as pin

    from execute.environment import EnvironmentSettings
    from execute.exceptions import ExecuteError
    from execute.grip import GripSettings
    from execute.placement import upright_rotation
    from execute.settings import PlanSettings
    from execute.task import world_up

    if (args.range is None) != (args.duration is None):
        raise ExecuteError("--range and --duration go together: give both or neither")
    coordinate_range = None
    if args.range is not None:
        coordinate_range = parse_range(args.range, result.base)
    world_T_base = None
    if args.base_yaw is not None and args.base_position is None:
        raise ExecuteError("--base-yaw goes with --base-position X Y Z (without it the placement is searched)",
                           key="--base-yaw")
    if args.base_position is not None:
        yaw = 0.0 if args.base_yaw is None else args.base_yaw
        if not all(math.isfinite(value) for value in [*args.base_position, yaw]):
            raise ExecuteError(f"--base-position/--base-yaw: not finite numbers: {args.base_position} {yaw}",
                               key="--base-position")
        if not all(abs(value) <= 1e3 for value in args.base_position):
            raise ExecuteError(f"--base-position {args.base_position}: beyond 1000 m", key="--base-position")
        up = world_up(result, args.result)
        world_T_base = pin.SE3(upright_rotation(up, math.radians(yaw)), np.array(args.base_position, dtype=float))
    for name in ("rate", "max_time_scale", "handle_radius", "load_force"):
        value = getattr(args, name)
        if not (value > 0 and math.isfinite(value)):
            raise ExecuteError(f"--{name.replace('_', '-')} must be positive: {value}")
    if args.max_time_scale < 1:
        raise ExecuteError(f"--max-time-scale must be at least 1: {args.max_time_scale}")
    if args.mu is not None and not (args.mu > 0 and math.isfinite(args.mu)):
        raise ExecuteError(f"--mu must be positive: {args.mu}")
    grip = GripSettings(handle_radius_m=args.handle_radius, load_force_N=args.load_force,
                        mu=args.mu)
    sizes = {}
    for flag, key, _, _ in ENVIRONMENT_FLAGS:
        value = getattr(args, key)
        if value is not None:
            if not (value >= 0 and math.isfinite(value)):
                raise ExecuteError(f"{flag} must be a non-negative length in m: {value}", key=flag)
            sizes[key] = value
    return PlanSettings(rate_hz=args.rate, coordinate_range=coordinate_range,
                       duration=args.duration, world_T_base=world_T_base,
                       max_time_scale=args.max_time_scale, grip=grip,
                       environment=not args.no_environment,
                       environment_settings=dataclasses.replace(EnvironmentSettings(), **sizes))


def summary_line(trajectory) -> str:
    """The one line ``slipkit plan`` prints about a trajectory."""
    from execute.compare import pace_text

    m = trajectory.metrics
    if not trajectory.feasible:
        return (f"{trajectory.strategy} on {trajectory.robot}: INFEASIBLE: "
                f"{trajectory.infeasible_reason}")
    return (f"{trajectory.strategy} on {trajectory.robot}: feasible; {len(trajectory.t)} samples "
            f"over {trajectory.t[-1]:.2f} s ({pace_text(trajectory.time_scale)}); largest error "
            f"{m['position_error_max_mm']:.3f} mm in position, {m['orientation_rule_error_max_deg']:.3f} deg "
            f"in orientation; the hand turns {m['hand_turn_deg']:.1f} deg; planned in "
            f"{m['planning_time_s'] * 1e3:.1f} ms")


def strategy_written_when_none_feasible(comparison, interaction) -> str:
    """The strategy whose (infeasible) trajectory ``--strategy both -o`` writes when
    none is feasible: the recognized interaction, else the first applicable one."""
    if interaction in comparison.trajectories:
        return interaction
    return next(iter(comparison.applicable or comparison.trajectories))


def run(args) -> int:
    from dataclasses import replace

    from execute.compare import compare
    from execute.exceptions import ExecuteError
    from execute.planner import plan
    from slipkit.cli.plan_outputs import output_plan, write_outputs
    from slipkit.core.files import check_new_folder, check_output_option
    from slipkit.core.result import checked_up

    check_output_option("-o", args.output, ExecuteError)
    check_new_folder("--bag", args.bag, ExecuteError)
    result = read_result(args.result)
    if args.up is not None:  # checked now, not after the arm is loaded
        result = replace(result, up=checked_up(args.up, "--up", key=None))
    warning = ambiguity_warning(result, args.result)
    if warning and args.model == "recognized":
        print(warning, file=sys.stderr, flush=True)
    if args.model == "runner-up":
        from recognize.exceptions import RecognizeError
        from recognize.runner_up import runner_up_result
        from slipkit.core.result import Result

        try:
            runner_up = runner_up_result(result.to_dict())
        except RecognizeError as error:
            raise ExecuteError(f"{args.result}: --model runner-up: {error}", file=args.result) from None
        result = Result.from_dict(runner_up, args.result)
        print(f"slipkit plan: planning the runner-up {result.base}/{result.interaction} of "
              f"{runner_up['runner_up_of']}", file=sys.stderr, flush=True)
    note = derivation_note(result, args)
    if note:
        print(note, file=sys.stderr, flush=True)
    strategy = args.strategy or result.interaction
    if strategy is None:
        raise ExecuteError(f"{args.result}: no interaction recognized: give --strategy")
    outputs = output_plan(args, strategy)
    arm = arm_from_args(args)
    for note in default_notes(arm, args):
        print(f"slipkit {args.command}: note: {note}", file=sys.stderr, flush=True)
    plan_settings = settings_from_args(args, result)
    if strategy == "both":
        comparison = compare(result, arm, plan_settings, source=args.result)
        print(comparison)
        # The recommended strategy; when none is feasible, the recognized one (else the
        # first applicable), written with feasible false and why.
        fallback = strategy_written_when_none_feasible(comparison, result.interaction)
        recommended = comparison.recommended
        if args.physics:
            from execute.physics.compare import with_physics

            physics = with_physics(comparison, result, source=args.result)
            print(physics.text(list(comparison.trajectories)))
            recommended = physics.recommended
        chosen = recommended or fallback
        applicable = comparison.applicable or list(comparison.trajectories)  # a file per applicable one
        trajectories = {s: t for s, t in comparison.trajectories.items() if s in applicable or s == chosen}
    else:
        chosen, trajectories = strategy, {strategy: plan(result, arm, strategy, plan_settings, source=args.result)}
        print(summary_line(trajectories[chosen]), file=sys.stderr if args.json else sys.stdout)
    trajectory = trajectories[chosen]
    write_outputs(args, arm, outputs, chosen, trajectories)
    if args.json:
        json.dump(trajectory.to_dict(), sys.stdout)
        sys.stdout.write("\n")
    return 0 if trajectory.feasible else 1
