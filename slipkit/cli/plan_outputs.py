"""What ``slipkit plan`` writes (``-o``, ``--format``, ``--bag``, ``--stamp``), checked before planning.

The format follows ``-o``'s extension (:func:`execute.export.output_format`);
with ``--strategy both`` every applicable strategy also goes to
``STEM.STRATEGY.EXT`` beside ``-o`` and ``--bag``. Every path is checked before
anything is planned: a plan of minutes is not lost to a typo in a folder name.
"""

from __future__ import annotations

import math


def output_plan(args, strategy: str):
    """(format, [(strategy or None, path)], [(strategy or None, bag)]) of ``args``, every
    path checked before planning: the format agrees with -o's extension, the files can
    be written, the bags are new. With ``--strategy both`` each strategy also goes to
    ``STEM.STRATEGY.EXT`` beside the output (None: the written strategy, at the path)."""
    from execute.exceptions import ExecuteError
    from execute.export import check_outputs, output_format, strategy_path
    from execute.ros_bag import check_new_bag

    if args.output is not None and not args.output.strip():
        raise ExecuteError("-o: empty path", key="-o")
    if args.format is not None and args.output is None:
        raise ExecuteError(f"--format {args.format} needs -o FILE (the file to write)", key="--format")
    if args.stamp is not None and not (math.isfinite(args.stamp) and args.stamp >= 0):
        raise ExecuteError(f"--stamp must be a time >= 0 (s since the epoch): {args.stamp}", key="--stamp")
    each = ("rigid", "slip", "free") if strategy == "both" else ()
    files = [(None, args.output)] + [(s, strategy_path(args.output, s)) for s in each] \
        if args.output is not None else []
    bags = [(None, args.bag)] + [(s, strategy_path(args.bag, s)) for s in each] if args.bag else []
    fmt = output_format(args.output, args.format) if args.output is not None else None
    check_outputs(path for _, path in files)
    for _, bag in bags:
        check_new_bag(bag)
    return fmt, files, bags


def write_outputs(args, arm, outputs, chosen, trajectories) -> None:
    """Write the planned ``trajectories`` ({strategy: Trajectory}) as ``outputs`` says."""
    import time

    from execute.export import ros_frames, write
    from execute.ros_bag import write_bag

    fmt, files, bags = outputs
    for strategy, path in files:
        if strategy is None or strategy in trajectories:
            data = trajectories[strategy or chosen].to_dict()
            stamp = round(args.stamp * 1e9) if args.stamp is not None else 0
            write(data, path, fmt, ros_frames(arm.model, data, stamp))
    for strategy, path in bags:
        if strategy is None or strategy in trajectories:
            data = trajectories[strategy or chosen].to_dict()
            stamp = round(args.stamp * 1e9) if args.stamp is not None else time.time_ns()
            write_bag(data, path, ros_frames(arm.model, data, stamp))
