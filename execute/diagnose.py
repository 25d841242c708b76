"""Why a planned path misses the task at a sample: the cause, in words.

Called for the first sample where the tool leaves the tolerances. The causes
are tried in the order in which they explain one another (docs/execution.md):

1. the target beyond the arm's reach from the shoulder (no configuration
   holds it; a joint at its limit, often the elbow, is only the symptom);
2. speed: when the step bound (a joint's velocity limit at the largest time
   scale allowed) held the path back on the way to the miss, the path is
   tracked again without it; if that meets the tolerances up to the miss,
   the cause is the speed (the joint held back is named);
3. a joint at a position limit (named, with the limit) in the stretch of path
   that led to the miss: the QP holds limits hard, so the task gives way;
4. the strategy's orientation alone missed (the position holds): which strategy and by
   how much;
5. otherwise the arm near a singularity (manipulability at the sample below a
   quarter of the path's start), or, above that, this start's tracking falling behind.

Self-collisions, the time-scale cap and the grip are checked separately.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: A joint this close to a limit (rad) counts as at it (the QP keeps 1e-4 inside).
AT_LIMIT_RAD = 2e-3
#: Below this fraction of the start's manipulability the arm counts as near a singularity
#: (Yoshikawa's measure falls to zero there; a quarter of the start's is well on the way).
SINGULAR_FRACTION = 0.25

_WHAT_THE_STRATEGY_HOLDS = {"rigid": "the hand turning with the handle",
          "slip": "the tool's slip axis parallel to the world slip axis"}


@dataclass(frozen=True)
class Miss:
    """The first sample ``k`` where the path misses the tolerances, and the path that led there.

    ``Q`` (N, n) joint rows, rad; ``limited`` (N,) whether the step bound was
    active into each sample; ``window`` the samples that led to the miss;
    ``target_position`` (3,) base frame, m; errors in m and rad; the
    manipulability at the knot of the miss and at the start; ``dt`` (N-1,)
    demonstrated sample intervals, s.
    """
    k: int
    window: slice
    Q: np.ndarray
    limited: np.ndarray
    target_position: np.ndarray
    position_error: float
    position_tol: float
    orientation_error: float
    manipulability: float
    manipulability_start: float
    dt: np.ndarray
    max_time_scale: float


def explain(arm, strategy: str, miss: Miss, without_speed_limit=None) -> str:
    """The cause of ``miss`` on ``arm`` (a ``robots.arms.Arm``) under ``strategy`` (a name), in one line.

    ``without_speed_limit()``: whether the path up to the miss, tracked again
    with no step bound, meets the tolerances (None: no such check).
    """
    distance = float(np.linalg.norm(miss.target_position - arm.shoulder_position))
    if distance > 0.97 * arm.reach_m:
        return f"out of reach ({distance:.3f} m from the shoulder, reach {arm.reach_m:.3f} m)"
    if miss.limited[miss.window].any() and without_speed_limit is not None:
        if without_speed_limit():
            return _speed(arm, miss)
    stretch = miss.Q[miss.window]
    low_gap = (stretch - arm.lower_limits).min(axis=0)
    high_gap = (arm.upper_limits - stretch).min(axis=0)
    i = int(np.argmin(np.minimum(low_gap, high_gap)))
    if min(low_gap[i], high_gap[i]) < AT_LIMIT_RAD:
        side, value = ("lower", arm.lower_limits[i]) if low_gap[i] < high_gap[i] \
            else ("upper", arm.upper_limits[i])
        return f"joint {arm.joint_names[i]} at its {side} position limit ({value:.3f} rad)"
    if miss.position_error <= miss.position_tol and strategy in _WHAT_THE_STRATEGY_HOLDS:
        return (f"the orientation rule ({_WHAT_THE_STRATEGY_HOLDS[strategy]}) cannot be held here: "
                f"{math.degrees(miss.orientation_error):.2f} deg off with the position within tolerance")
    ratio = miss.manipulability / max(miss.manipulability_start, 1e-12)
    if ratio < SINGULAR_FRACTION:
        return (f"the arm cannot follow the path here (near a singularity: manipulability "
                f"{miss.manipulability:.4f}, {ratio:.0%} of the start's)")
    # Not singular: the tracking from this start fell behind (a coarse start check, a fast
    # turn of the wrist), which another start or placement may not.
    return (f"the arm cannot follow the path here from this start (manipulability "
            f"{miss.manipulability:.4f}, {ratio:.0%} of the start's, far from a singularity)")


def _speed(arm, miss: Miss) -> str:
    """The joint whose step bound held the path back."""
    Q, limited, dt, max_time_scale = miss.Q, miss.limited, miss.dt, miss.max_time_scale
    samples = np.arange(len(Q))[miss.window]
    samples = samples[(samples > 0) & limited[samples]]
    k = int(samples[0])
    # The bound binds |dq| at v_max * scale * dt; the joint at it is the one held back.
    ratio = np.abs(Q[k] - Q[k - 1]) / (arm.velocity_limits * max_time_scale * dt[k - 1])
    i = int(np.argmax(ratio))
    return (f"joint {arm.joint_names[i]} velocity limit ({arm.velocity_limits[i]:.2f} rad/s): "
            f"too slow for the path even at {max_time_scale:g}x the demonstrated time "
            f"(without that limit the arm follows it)")
