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

STRATEGY_CHOICES = ("rigid", "slip", "free", "both")


def _add_common(parser) -> None:
    parser.add_argument("result", metavar="RESULT.json",
                        help="recognition result (slipkit recognize --json output, one result)")
    parser.add_argument("--robot", default="panda", help="arm to plan for (default: panda): "
                        "panda, ur5, xarm7 (tuned) or any example-robot-data model")
    parser.add_argument("--urdf", metavar="FILE", help="plan for this URDF instead of --robot "
                        "(with --tool-frame)")
    parser.add_argument("--tool-frame", metavar="NAME", help="frame of the held point (--urdf; "
                        "or another frame of an example-robot-data model)")
    parser.add_argument("--srdf", metavar="FILE", help="the URDF's SRDF (self-collision pairs, "
                        "reference posture)")
    parser.add_argument("--package-dir", action="append", default=[], metavar="DIR",
                        help="where package:// paths of the URDF resolve (repeatable)")
    parser.add_argument("--slip-axis", nargs=3, type=float, metavar=("X", "Y", "Z"),
                        help="the gripper's slip axis in the tool frame (--urdf; default x)")
    parser.add_argument("--max-acceleration", nargs="+", type=float, metavar="A",
                        help="joint acceleration limits, rad/s^2 (one for all joints, or one "
                             "per joint) instead of the arm's documented ones")
    parser.add_argument("--max-grip-force", type=float, metavar="N",
                        help="the gripper's continuous grip-force rating instead of the arm's")
    parser.add_argument("-o", "--output", metavar="TRAJ.json", help="write the trajectory here")
    parser.add_argument("--format", choices=("json", "csv", "ros", "moveit"),
                        help="-o format (default: from -o's extension, .json, .csv, .yaml): json "
                             "(contract), csv, ros (one trajectory_msgs/JointTrajectory as YAML) "
                             "or moveit (moveit_msgs/DisplayTrajectory as YAML)")
    parser.add_argument("--bag", metavar="OUT", help="also write a ROS 2 bag (a new folder): the "
                        "trajectory, the grip force, /tf_static, feasibility in its metadata")
    parser.add_argument("--stamp", type=float, metavar="SECONDS",
                        help="start time of the ROS outputs, s since the Unix epoch (default: "
                             "now for --bag, 0 = on receipt in YAML)")
    parser.add_argument("--no-environment", action="store_true",
                        help="do not model the door, drawer, cabinet or surface")
    for flag, key, text, default in ENVIRONMENT_FLAGS:
        parser.add_argument(flag, type=float, metavar="M", dest=key,
                            help=f"{text} (default {default:g} m)")
    parser.add_argument("--range", nargs=2, metavar=("START", "END"),
                        help="coordinate range instead of the demonstrated one: degrees for "
                             "axial, metres for prismatic, U,V metres for planar")
    parser.add_argument("--duration", type=float, metavar="S",
                        help="duration (s) of the --range motion (minimum-jerk profile)")
    parser.add_argument("--rate", type=float, default=100.0, metavar="HZ",
                        help="trajectory sample rate (default 100)")
    parser.add_argument("--base-position", nargs=3, type=float, metavar=("X", "Y", "Z"),
                        help="place the arm's base here (world, m) instead of searching")
    parser.add_argument("--base-yaw", type=float, metavar="DEG",
                        help="base rotation about the world's up with --base-position (deg, default 0)")
    parser.add_argument("--up", nargs=3, type=float, metavar=("X", "Y", "Z"),
                        help="the world's up in the recording's frame (default: the result's "
                             "'up', else 0 0 1): the base stands upright in it")
    parser.add_argument("--max-time-scale", type=float, default=10.0, metavar="S",
                        help="slowest allowed, as a multiple of the demonstrated time (default 10)")
    parser.add_argument("--mu", type=float, metavar="MU",
                        help="friction coefficient for the grip force (default: the recognized "
                             "mu_k of a slip demonstration; a rigid one's ratio is only a lower "
                             "bound: max(bound, 0.58))")
    parser.add_argument("--handle-radius", type=float, default=0.015, metavar="M",
                        help="handle radius for the grip force (default 0.015 m)")
    parser.add_argument("--load-force", type=float, default=10.0, metavar="N",
                        help="force the grasp passes to the handle (default 10 N)")
    parser.add_argument("--json", action="store_true", help="print the trajectory JSON to stdout")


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


def register(subparsers) -> None:
    plan_parser = subparsers.add_parser(
        "plan", help="plan a joint trajectory from a recognition result",
        description="Plan a joint trajectory (rigid grasp, controlled slip, or free "
                    "orientation) for a recognition result.")
    _add_common(plan_parser)
    plan_parser.add_argument("--strategy", choices=STRATEGY_CHOICES,
                             help="rigid, slip, free, or both (compare); default: the "
                                  "recognized interaction")
    plan_parser.set_defaults(func=run)
    compare_parser = subparsers.add_parser(
        "compare", help="plan every strategy and compare them",
        description="Plan rigid, slip and free from one base placement and print a table.")
    _add_common(compare_parser)
    compare_parser.set_defaults(func=run, strategy="both")


def read_result(path: str) -> dict:
    """The one result in ``path`` (a JSON object, or JSON Lines with one result), checked."""
    from execute.exceptions import ExecuteError
    from slipkit.core.validation import check_result

    try:
        with open(path, encoding="utf-8") as stream:
            text = stream.read()
    except OSError as error:
        raise ExecuteError(f"{path}: cannot read: {error.strerror}", file=path) from None
    except UnicodeDecodeError:
        raise ExecuteError(f"{path}: not a text file (UTF-8 JSON expected)", file=path) from None
    try:
        result = json.loads(text)
    except json.JSONDecodeError as error:
        lines = [line for line in text.splitlines() if line.strip()]
        if len(lines) > 1:
            raise ExecuteError(f"{path}: holds {len(lines)} JSON lines; plan one result at a "
                               "time", file=path) from None
        raise ExecuteError(f"{path}: not valid JSON: line {error.lineno}: {error.msg}", file=path) from None
    except RecursionError:
        raise ExecuteError(f"{path}: not usable JSON: nested too deeply", file=path) from None
    if not isinstance(result, dict):
        raise ExecuteError(f"{path}: not a JSON object", file=path)
    if "error" in result:
        raise ExecuteError(f"{path}: the recognition failed: {result['error']}", file=path)
    return check_result(result, path)


def ambiguity_warning(result: dict, path: str) -> str | None:
    """One line when the result says its recognition is ambiguous (``confidence``), else None."""
    confidence = result.get("confidence")
    if not isinstance(confidence, dict) or confidence.get("ambiguous") is not True:
        return None
    settings = result.get("settings")
    threshold = settings.get("ambiguous_margin", 0.3) if isinstance(settings, dict) else 0.3
    parts = []
    for kind in ("base", "interaction"):
        runner_up, margin = confidence.get(f"{kind}_runner_up"), confidence.get(f"{kind}_margin")
        if runner_up is not None and isinstance(margin, (int, float)) and margin < threshold:
            parts.append(f"{kind} {result.get(kind)} over {runner_up} by a factor {10 ** margin:.2g}")
    return (f"slipkit plan: warning: {path}: the recognition is ambiguous ({'; '.join(parts)}): "
            "planning it anyway; check the recording, or give --strategy")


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


def settings_from_args(args, result: dict):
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
        coordinate_range = parse_range(args.range, result["base"])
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


def arm_from_args(args):
    """The arm ``args`` name: --urdf (with --tool-frame), else --robot; with the limit overrides."""
    import dataclasses

    from execute.exceptions import ExecuteError
    from robots.arms import load_arm, load_urdf_arm

    if args.urdf is not None:
        if args.tool_frame is None:
            raise ExecuteError("--urdf needs --tool-frame NAME (the frame of the held point)",
                               key="--tool-frame")
        arm = load_urdf_arm(args.urdf, args.tool_frame, args.srdf, tuple(args.package_dir),
                            args.slip_axis)
    else:
        for flag in ("srdf", "slip_axis"):
            if getattr(args, flag) is not None:
                raise ExecuteError(f"--{flag.replace('_', '-')} goes with --urdf",
                                   key=f"--{flag.replace('_', '-')}")
        arm = load_arm(args.robot, args.tool_frame)
    limits = arm.limits
    if args.max_acceleration is not None:
        values = args.max_acceleration
        if len(values) not in (1, arm.nq) or not all(v > 0 and math.isfinite(v) for v in values):
            raise ExecuteError(f"--max-acceleration: give 1 or {arm.nq} positive values, got "
                               f"{' '.join(map(str, values))}", key="--max-acceleration")
        limits = dataclasses.replace(limits, acceleration=tuple(values), jerk=None,
                                     source=f"{limits.source}; acceleration given by hand")
    if args.max_grip_force is not None:
        if not (args.max_grip_force > 0 and math.isfinite(args.max_grip_force)):
            raise ExecuteError(f"--max-grip-force must be positive: {args.max_grip_force}",
                               key="--max-grip-force")
        limits = dataclasses.replace(limits, grip_continuous_N=args.max_grip_force,
                                     grip_peak_N=max(args.max_grip_force, limits.grip_peak_N),
                                     source=f"{limits.source}; grip force given by hand")
    return arm if limits is arm.limits else dataclasses.replace(arm, limits=limits)


def _summary(trajectory) -> str:
    m = trajectory.metrics
    if not trajectory.feasible:
        return (f"{trajectory.strategy} on {trajectory.robot}: INFEASIBLE: "
                f"{trajectory.infeasible_reason}")
    return (f"{trajectory.strategy} on {trajectory.robot}: feasible; {len(trajectory.t)} samples "
            f"over {trajectory.t[-1]:.2f} s (time scale {trajectory.time_scale:.2f}); "
            f"error max {m['position_error_max_mm']:.3f} mm, "
            f"{m['orientation_rule_error_max_deg']:.3f} deg; hand turn {m['hand_turn_deg']:.1f} deg; "
            f"planning {m['planning_time_s'] * 1e3:.1f} ms")


def strategy_written_when_none_feasible(comparison, interaction) -> str:
    """The strategy whose (infeasible) trajectory ``--strategy both -o`` writes when
    none is feasible: the recognized interaction, else the first applicable one."""
    if interaction in comparison.trajectories:
        return interaction
    return next(iter(comparison.applicable or comparison.trajectories))


def run(args) -> int:
    from execute.compare import compare
    from execute.exceptions import ExecuteError
    from execute.planner import plan
    from execute.task import world_up
    from slipkit.cli.plan_outputs import output_plan, write_outputs

    result = read_result(args.result)
    if args.up is not None:
        result = {**result, "up": list(args.up)}
        world_up(result, "--up")  # one line now, not after the arm is loaded
    warning = ambiguity_warning(result, args.result)
    if warning:
        print(warning, file=sys.stderr, flush=True)
    strategy = args.strategy or result.get("interaction")
    if strategy is None:
        raise ExecuteError(f"{args.result}: no interaction recognized: give --strategy")
    outputs = output_plan(args, strategy)
    arm = arm_from_args(args)
    plan_settings = settings_from_args(args, result)
    if strategy == "both":
        comparison = compare(result, arm, plan_settings, source=args.result)
        print(comparison)
        # The recommended strategy; when none is feasible, the recognized one (else the
        # first applicable), written with feasible false and why.
        fallback = strategy_written_when_none_feasible(comparison, result.get("interaction"))
        chosen = comparison.recommended or fallback
        applicable = comparison.applicable or list(comparison.trajectories)  # a file per applicable one
        trajectories = {s: t for s, t in comparison.trajectories.items() if s in applicable or s == chosen}
    else:
        chosen, trajectories = strategy, {strategy: plan(result, arm, strategy, plan_settings, source=args.result)}
        print(_summary(trajectories[chosen]), file=sys.stderr if args.json else sys.stdout)
    trajectory = trajectories[chosen]
    write_outputs(args, arm, outputs, chosen, trajectories)
    if args.json:
        json.dump(trajectory.to_dict(), sys.stdout)
        sys.stdout.write("\n")
    return 0 if trajectory.feasible else 1
