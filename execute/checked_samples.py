"""Which samples of a joint path the collision checks look at.

A check looks at the first and the last sample and wherever some joint moved
``resolution`` (rad) since the sample it last looked at, or a moving obstacle
``step_m`` (m) (:mod:`execute.self_collision`, :mod:`execute.environment_check`).
"""

from __future__ import annotations

import numpy as np

#: Samples compared at once after the last checked one: the next one to check is
#: usually a few samples on, and comparing the whole rest of the path at every
#: checked sample costs O(N^2) (the window doubles until it finds one).
FIRST_WINDOW = 16


def checked_samples(Q: np.ndarray, resolution: float, moving=(), step_m: float = 0.01) -> list[int]:
    """The sample indices to check along ``Q`` (N, n), in order: 0, then each first
    sample after the last one where some joint moved ``resolution`` (rad) or one of
    ``moving`` ((N, 3) positions, m) ``step_m`` (m), and N - 1."""
    last = len(Q) - 1
    indices = [0]
    while indices[-1] < last:
        c, begin, width, found = indices[-1], indices[-1] + 1, FIRST_WINDOW, None
        while found is None and begin <= last:
            end = min(begin + width, last + 1)
            far = np.abs(Q[begin:end] - Q[c]).max(axis=1) >= resolution
            for positions in moving:
                far |= np.linalg.norm(positions[begin:end] - positions[c], axis=1) >= step_m
            if far.any():
                found = begin + int(np.argmax(far))
            begin, width = end, 2 * width
        indices.append(last if found is None else found)
    return indices
