"""The planner's grip window (:mod:`execute.grip`), for a rollout to measure against.

With ``f_t`` the force the grasp passes to the handle, ``tau`` the torque that
turning the handle in the fingers involves, ``r`` the handle radius and ``mu``
the pads' friction coefficient, per pad normal force:

- holding: ``N_hold = f_t / (2 mu)``: below it the pads cannot pass ``f_t``;
- turning: ``N_turn = sqrt(f_t^2 + (tau / r)^2) / (2 mu)``: above it the
  handle no longer turns between the fingers under ``tau``.

These are :func:`execute.grip.grip_profile`'s expressions with the safety
factor left out (the planner commands ``s N_hold``, ``s`` = 1.5).
"""

from __future__ import annotations

import math


def holding_force_N(load_N: float, mu: float) -> float:
    return load_N / (2.0 * mu)


def turning_force_N(load_N: float, torque_Nm: float, radius_m: float, mu: float) -> float:
    return math.hypot(load_N, torque_Nm / radius_m) / (2.0 * mu)


def window(settings) -> dict:
    """``{"holding_N", "turning_N"}`` for resolved :class:`~execute.physics.settings.RolloutSettings`."""
    return {"holding_N": holding_force_N(settings.load_force_N, settings.mu),
            "turning_N": turning_force_N(settings.load_force_N, settings.handle_torque_Nm,
                                         settings.handle_radius_m, settings.mu)}
