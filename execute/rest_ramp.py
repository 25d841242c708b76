"""At rest at both ends, in acceleration too: the jerk-limited ramp of a timing's ends.

Stopping at ``s' = 0`` alone lets the last sample interval brake at the full
acceleration limit: a joint path that still moves at 0.05 rad/s one sample
before the end stops within that sample, with up to 3 rad/s^2 at the last
point. So each end is a ramp of about :data:`RAMP_TIME_S`: a start (or stop)
from rest with constant jerk ``J`` has, at joint travel ``p`` (rad) along its
path from the end, speed at most ``v(p) = (J^(1/3) / 2) (6 p)^(2/3)``
(``a = J t``, ``v = J t^2 / 2``, ``p = J t^3 / 6``), then, once at the
acceleration limit, ``sqrt(v1^2 + 2 a (p - p1))``; and zero acceleration at
the end itself. Each joint's ``|q' s'|`` is held under ``v(p)`` within
``RAMP_TIME_S`` of demonstrated time of each end (a bound on ``s'^2`` at each
sample: :func:`ramp_bound`, which TOPP-RA takes as a velocity limit of the
path coordinate that varies along the path, :class:`execute.topp_ra.RampedVelocity`),
with ``J`` the jerk that reaches the joint's speed near that end (its largest
``|q'|`` within ``RAMP_TIME_S`` of demonstrated time, ``v``) in ``RAMP_TIME_S``
(``J = 4 v / T^2``, a triangle of acceleration), at most the acceleration
limit in ``RAMP_TIME_S`` / 4, and only within the ramp's own travel
(``p <= v T``; there ``v(p)`` is 2.6 ``v``): a joint at rest at an end that
moves elsewhere is not held. A demonstration that starts gently (a
minimum-jerk one) is below the bound and keeps its timing.
"""

from __future__ import annotations

import numpy as np

#: Joint speed (rad/s) below which the demonstration counts as at rest at an end.
REST_SPEED = 1e-3
#: Time (s) of the ramp from rest at either end (module docstring).
RAMP_TIME_S = 0.2


def ramp_speed(travel: np.ndarray, acceleration: np.ndarray, jerk: np.ndarray) -> np.ndarray:
    """The fastest speed (rad/s) at ``travel`` (rad) from rest with jerk at most ``jerk``
    (rad/s^3) and acceleration at most ``acceleration`` (rad/s^2) (per joint, broadcast):
    constant jerk until the acceleration limit (``t1 = a / J``), constant acceleration after."""
    v1, p1 = acceleration**2 / (2 * jerk), acceleration**3 / (6 * jerk**2)
    jerk_phase = np.cbrt(jerk) / 2 * np.cbrt(6 * travel) ** 2
    return np.where(travel <= p1, jerk_phase,
                    np.sqrt(v1**2 + 2 * acceleration * np.maximum(travel - p1, 0.0)))


def ramp_bound(t_demo: np.ndarray, Q: np.ndarray, dq: np.ndarray,
               acceleration: np.ndarray) -> np.ndarray:
    """(N,) the largest s'^2 at each sample (demonstrated times ``t_demo``, s) that keeps
    every joint of ``Q`` (N, n), ``dq`` = q'(s), under the ramp's speed at its travel from
    either end (module docstring), ``acceleration`` (n,) rad/s^2."""
    steps = np.abs(np.diff(Q, axis=0))  # travel along the path, not displacement: a joint
    from_start = np.vstack([np.zeros(Q.shape[1]), np.cumsum(steps, axis=0)])  # may turn back
    bound = np.full(len(t_demo), np.inf)
    moving = np.abs(dq) > REST_SPEED
    for travel, near in ((from_start, t_demo <= RAMP_TIME_S),
                         (from_start[-1] - from_start, t_demo >= t_demo[-1] - RAMP_TIME_S)):
        end_speed = np.abs(dq[near]).max(axis=0)
        jerk = np.clip(4 * end_speed / RAMP_TIME_S**2, 1e-9, 4 * acceleration / RAMP_TIME_S)
        speed = ramp_speed(travel, acceleration, jerk)
        # Only within the ramp's own travel (where v(p) is below 2.6 x the end's speed):
        # a joint at rest at the end that moves elsewhere is not held by it.
        ramp = moving & (travel <= end_speed * RAMP_TIME_S) & (end_speed > REST_SPEED) & near[:, None]
        ratio = np.where(ramp, speed / np.where(ramp, np.abs(dq), 1.0), np.inf)
        bound = np.minimum(bound, np.square(ratio.min(axis=1)))
    return bound


def at_rest_ends(qdd: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The accelerations ``qdd`` (N, n) with zero at an end reached at rest (``x`` = s'^2 = 0
    there): the ramp's jerk-limited stop has none there; the constant-s'' interval beside
    it is the mean over that interval, which its neighbour sample carries."""
    qdd = qdd.copy()
    for k in (0, -1):
        if x[k] == 0.0:
            qdd[k] = 0.0
    return qdd
