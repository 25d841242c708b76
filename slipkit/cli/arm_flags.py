"""The arm that ``slipkit plan`` and ``slipkit compare``'s arm and limits flags name
(``--robot`` or ``--urdf``, ``--tool-offset``, ``--max-acceleration``, ``--max-grip-force``),
and the defaults it rests on that nobody chose, said once each (``default_notes``)."""

from __future__ import annotations

import math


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
    if args.tool_rpy is not None and args.tool_offset is None:
        raise ExecuteError("--tool-rpy goes with --tool-offset X Y Z", key="--tool-rpy")
    if args.tool_offset is not None:
        from robots.tool import tool_placement, with_tool

        arm = with_tool(arm, tool_placement(args.tool_offset, [math.radians(v) for v in args.tool_rpy or (0, 0, 0)]))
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


def default_notes(arm, args) -> list[str]:
    """One line for each default the plan rests on that the user did not choose: limits
    nobody documented for this arm, and a held point at a bare frame's origin."""
    from robots.limits import DEFAULT_ACCELERATION, DEFAULT_GRIP_MAX_N

    notes, assumed = [], []
    if arm.limits.source.startswith("defaults:"):   # robots.limits.default_limits
        if args.max_acceleration is None:
            assumed.append(f"{DEFAULT_ACCELERATION:g} rad/s^2 per joint (--max-acceleration A)")
        if args.max_grip_force is None:
            assumed.append(f"a grip of at most {DEFAULT_GRIP_MAX_N:g} N (--max-grip-force N)")
    if assumed:
        notes.append(f"{arm.name}: no documented limits, so {' and '.join(assumed)} assumed")
    if arm.spec.tool_offset_m == 0.0 and args.tool_offset is None:
        notes.append(f"{arm.name}: holding at the origin of {arm.tool_frame}, no gripper known "
                     "(for a gripper's length: --tool-offset X Y Z)")
    return notes
