"""The world's up in a ROS frame, from the frame's name (REP-103, REP-105).

A recording's positions are in the frame its poses are given in. Where that frame's
name follows the ROS conventions, it says which way is up; the planner stands the arm's
base upright in it (``Result.up``). REP-103: a camera's optical frame (suffix
``_optical``, usually ``_optical_frame``) has x right, y down, z forward, so for a level
camera up is -y. REP-105: ``earth``, ``map``, ``odom`` and ``base_link`` (and
``base_footprint``; ``world`` by common use) have z up.
"""

from __future__ import annotations

#: Frames whose z is up (REP-105's world-like frames, and the common ``world``).
Z_UP_FRAMES = ("map", "odom", "world", "earth", "base_link", "base_footprint")

#: Name endings of a camera's optical frame (REP-103: x right, y down, z forward).
OPTICAL_SUFFIXES = ("_optical_frame", "_optical")


def frame_up(frame_id: str | None) -> tuple[float, float, float] | None:
    """The world's up in the frame named ``frame_id``, where the name says it (REP-103,
    REP-105): ``(0, -1, 0)`` in a camera's optical frame (y down: up for a level
    camera), ``(0, 0, 1)`` in :data:`Z_UP_FRAMES`; None for any other name. A leading
    ``/`` and a namespace (``robot1/map``) do not count."""
    name = (frame_id or "").strip().rsplit("/", 1)[-1]
    if name.endswith(OPTICAL_SUFFIXES):
        return (0.0, -1.0, 0.0)
    if name in Z_UP_FRAMES:
        return (0.0, 0.0, 1.0)
    return None
