"""What the view calls its inputs in messages: :class:`Sources`."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Sources:
    """Names for messages (files, or ``<rigid plan>``): ``result`` for the
    result, ``trajectories`` one per trajectory in order (None: each caller's
    default, numbered or by strategy)."""

    result: str = "result"
    trajectories: list[str] | None = None
