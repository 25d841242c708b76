"""A user's URDF and SRDF checked before an arm is built from them.

- The files must be regular files (a FIFO would block the parser for ever).
- The C++ parsers (urdfdom, Pinocchio's SRDF reader) print their complaints on
  the process's own standard error, several lines before any exception reaches
  Python: that output is captured while they run and, when they fail, its first
  line joins slipkit's one-line message (it usually names the line at fault).
- Every 1-DoF joint's limits must describe a joint that exists: finite, lower
  below upper, within :data:`MAX_POSITION_LIMIT` (a URDF's "no limit" written as
  ±1e300 is not a limit a trajectory can promise to respect), and a velocity limit
  in (0, :data:`MAX_VELOCITY_LIMIT`].
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile

import numpy as np

from robots.exceptions import RobotsError
from slipkit.core.inputs import check_regular_file

#: Largest position limit (rad or m) a joint may have: 1000 rad is 160 turns.
MAX_POSITION_LIMIT = 1e3

#: Largest velocity limit (rad/s or m/s) a joint may have.
MAX_VELOCITY_LIMIT = 1e3


def check_file(path: str, what: str) -> None:
    """A one-line error unless ``path`` is (a link to) a regular file."""
    check_regular_file(path, what, RobotsError)


@contextlib.contextmanager
def parser_output(lines: list[str]):
    """While the block runs, what is written on file descriptor 2 goes into ``lines``
    (filled when the block ends, whether it raised or not)."""
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as capture:
        os.dup2(capture.fileno(), 2)
        try:
            yield lines
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            capture.seek(0)
            text = capture.read().decode("utf-8", errors="replace")
            lines[:] = [line.strip() for line in text.splitlines() if line.strip()]


def what_the_parser_said(lines: list[str]) -> str:
    """`` (the parser said: FIRST LINE)``, or nothing when it said nothing."""
    return f" (the parser said: {' '.join(lines[0].split())})" if lines else ""


def check_joint_limits(model, source: str) -> None:
    """A one-line error naming the joint unless every 1-DoF joint's limits are usable."""
    for joint_id in range(1, model.njoints):
        joint = model.joints[joint_id]
        if joint.nq != 1:
            continue  # refused as a joint type later, or locked
        name, k = model.names[joint_id], joint.idx_q
        lower, upper = float(model.lowerPositionLimit[k]), float(model.upperPositionLimit[k])
        velocity = float(model.velocityLimit[joint.idx_v])
        where = f"{source}: joint '{name}'"
        if not (np.isfinite(lower) and np.isfinite(upper)) or max(abs(lower), abs(upper)) > MAX_POSITION_LIMIT:
            raise RobotsError(f"{where}: position limits [{lower:g}, {upper:g}] beyond ±{MAX_POSITION_LIMIT:g} "
                              "(rad or m): give the joint's real limits", file=source, joint=name)
        if not lower < upper:
            raise RobotsError(f"{where}: lower limit {lower:g} is not below upper limit {upper:g}",
                              file=source, joint=name)
        if not 0 < velocity <= MAX_VELOCITY_LIMIT:
            raise RobotsError(f"{where}: velocity limit {velocity:g}: expected more than 0 and at most "
                              f"{MAX_VELOCITY_LIMIT:g} (rad/s or m/s)", file=source, joint=name)
