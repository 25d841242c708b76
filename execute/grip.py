"""Grip force for a cylindrical handle held across two flat pads.

Contact model (Coulomb pads, soft-finger torsion): each pad holds with Coulomb friction, so
the two pads together carry a tangential force up to ``2 mu N`` and, about the
handle's axis, a friction couple up to ``2 mu N r`` (``r``: handle radius),
coupled by the limit surface ``(f_t / 2 mu N)^2 + (tau / 2 mu N r)^2 <= 1``.

``f_t(t) = F_load + m_handle |a(t)|``: the force the grasp must pass to the
handle along the path (``F_load`` the mechanism's resistance, ``a`` the tool
point's acceleration along the planned, time-scaled path). ``tau`` is the
torque about the handle's axis that turning it in the fingers (slip) or with
the hand (rigid) involves (``handle_torque_Nm``).

- slip and free: hold translation and let the handle turn:
  ``N_slip = s f_t / (2 mu)``; turning stays possible while
  ``N < N_turn = sqrt(f_t^2 + (tau / r)^2) / (2 mu)``, the grip at which the
  couple ``tau`` no longer makes the handle slip (Waltersson and
  Karayiannidis 2024, with the handle radius as lever). The window
  ``N_slip < N_turn`` must be non-empty.
- rigid: keep the handle from turning as well:
  ``N_rigid = s sqrt(f_t^2 + (tau / r)^2) / (2 mu)``.
- every strategy, where the mechanism's joint holds the handle on its path (a hinge, a
  slide): the plan's own departure from that path across its free direction, ``e`` (within
  the position tolerance), is pressed into the handle by the arm's stiffness ``K``, the
  joint pressing back. Along the finger travel ``y`` the pads' normal forces carry it, the
  far pad keeping contact while ``N >= s K |e . y| / 2`` (``travel_departure``). A rigid
  plan 1.46 mm off a door's circle along a radial finger travel opens a 29 N pinch in
  MuJoCo (52 N measured statically against the pinch's 58, the door's stutter adding
  the rest); it holds from 35 N, and this asks 44 N (docs/physics.md).

While the handle turns between the pads, both slide and their friction is spent on the
couple: the pull passes only where it lies within ``atan(mu)`` of the finger travel (the
pads' normal forces carry it, ``N >= |f_t| / 2``, which ``s >= mu`` gives), as MuJoCo shows
(docs/physics.md). That is a condition on the grasp, not on the force:
:mod:`execute.pull_cone` and :class:`~execute.checks.pull_cone.PullConeCheck` keep it.

Which ``mu``. The result's friction-to-grip ratio (``friction.mu_k_median``)
means different things by what the handle did while it was measured:

- in a demonstration where the handle slid in the grasp (slip), the pads'
  friction was at its Coulomb limit, so the ratio *is* the kinetic coefficient
  ``mu_k`` ("recognized");
- in a rigid one the contact never slid, nor in a free one (the handle turned on
  its own bearing; ``execute.task.Task.pads_slid``): friction was below ``mu N``, so the
  ratio only says ``mu >= ratio`` (a lower bound). A gentle demonstration gives a
  small ratio (0.02) that says nothing about how slippery the pads are; taking
  it as ``mu`` would ask many times the gripper's rating. The planner uses
  ``max(default_mu, bound)`` ("default", or "recognized lower bound" when the
  bound is the larger).

``mu`` given by hand (``GripSettings.mu``, ``slipkit plan --mu``) overrides
both ("given"); without any ratio it is ``default_mu`` (0.58, the paper's
expected sliding friction of the tong pads; "default"). The lower bound, when
there is one, is reported beside the ``mu`` used (``mu_lower_bound``).

The gripper has a force range (``robots.limits``: the Panda hand 70 N
continuous, 140 N peak, ...): the commanded force is at least its minimum,
and a plan that needs more than its continuous rating (the force is held for
the whole motion) is infeasible (``within_rating`` False).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robots.grippers import HANDLE_RADIUS_M
from slipkit.core.vocabulary import MU_K_MEAN


@dataclass(frozen=True)
class GripSettings:
    default_mu: float = MU_K_MEAN
    handle_radius_m: float = HANDLE_RADIUS_M
    load_force_N: float = 10.0
    handle_mass_kg: float = 0.5
    handle_torque_Nm: float = 0.3
    safety_factor: float = 1.5
    mu: float | None = None              # given by hand: overrides the recognized mu_k
    min_force_N: float = 0.0             # the gripper's range (robots.limits)
    max_force_N: float = float("inf")    #   continuous rating
    # the arm's stiffness pressing a held handle across the mechanism's path: the rollout's
    # hand against a held handle, 18-37 kN/m secant for 0.25-1.5 mm (measured), rounded up
    arm_stiffness_N_m: float = 40000.0


@dataclass(frozen=True)
class GripProfile:
    force_N: np.ndarray        # (N,) commanded grip force per sample
    turn_limit_N: np.ndarray   # (N,) slip/free: grip above which the handle stops turning
    mu: float
    mu_source: str             # "given", "recognized", "recognized lower bound" or "default"
    mu_lower_bound: float | None  # a rigid demonstration's friction-to-grip ratio (never slid)
    window_ok: bool            # slip/free: force < turn_limit at every sample
    max_force_N: float         # the gripper's continuous rating
    within_rating: bool        # force <= max_force_N at every sample
    departure_max_m: float = 0.0  # the plan off a held path along the finger travel (travel_departure)

    def summary(self) -> dict:
        return {"min_N": float(self.force_N.min()), "max_N": float(self.force_N.max()),
                "mu": self.mu, "mu_source": self.mu_source, "mu_lower_bound": self.mu_lower_bound,
                "window_ok": self.window_ok,
                "gripper_max_N": self.max_force_N, "within_rating": self.within_rating,
                "departure_max_mm": 1e3 * self.departure_max_m}


def path_acceleration(t: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """Norm of the second time derivative of ``positions`` (N, 3), m/s^2 (finite differences)."""
    if len(t) < 3:
        return np.zeros(len(t))
    velocity = np.gradient(positions, t, axis=0)
    return np.linalg.norm(np.gradient(velocity, t, axis=0), axis=1)


def friction_coefficient(ratio: float | None, slid: bool, settings: GripSettings = GripSettings()):
    """(mu, source, lower bound or None) from the demonstration's friction-to-grip
    ``ratio`` measured while the handle ``slid`` in the grasp or not (module docstring)."""
    bound = ratio if ratio and not slid else None
    if settings.mu is not None:
        return float(settings.mu), "given", bound
    if ratio and slid:
        return float(ratio), "recognized", None
    if bound is not None and bound > settings.default_mu:
        return float(bound), "recognized lower bound", bound
    return float(settings.default_mu), "default", bound


def task_mu(task, settings: GripSettings) -> float:
    """The pads' friction coefficient a plan of ``task`` (an ``execute.task.Task``: its
    ``mu_k`` and ``pads_slid``) uses: :func:`friction_coefficient`'s ``mu``."""
    return friction_coefficient(task.mu_k, task.pads_slid, settings)[0]


def travel_departure(positions: np.ndarray, targets: np.ndarray, finger_axes: np.ndarray) -> np.ndarray:
    """(N,) m: the planned grasp points ``positions`` (N, 3) off the mechanism's path
    ``targets`` (N, 3) along the finger travel ``finger_axes`` (N, 3, unit), the error's
    part along the path's tangent (the joint's free direction) left out (one frame for all)."""
    if len(targets) < 3:
        return np.zeros(len(targets))
    tangent = np.gradient(targets, axis=0, edge_order=2)
    size = np.linalg.norm(tangent, axis=1, keepdims=True)
    tangent = np.divide(tangent, size, out=np.zeros_like(tangent), where=size > 1e-12)
    error = positions - targets
    across = error - np.sum(error * tangent, axis=1, keepdims=True) * tangent
    return np.abs(np.sum(across * finger_axes, axis=1))


def grip_profile(strategy: str, t: np.ndarray, positions: np.ndarray,
                 mu_k: float | None, settings: GripSettings = GripSettings(),
                 slid: bool = True, departure_m: np.ndarray | None = None) -> GripProfile:
    """Grip force (N) per sample for ``strategy`` along the time-scaled path.

    ``mu_k``: the demonstration's friction-to-grip ratio, measured while the
    handle ``slid`` in the grasp (the kinetic coefficient) or not (a rigid
    demonstration: a lower bound only). ``departure_m``: the plan's departure from a
    held path along the finger travel (:func:`travel_departure`; None: none held).
    """
    mu, source, bound = friction_coefficient(mu_k, slid, settings)
    f_t = settings.load_force_N + settings.handle_mass_kg * path_acceleration(t, positions)
    turn_limit = np.hypot(f_t, settings.handle_torque_Nm / settings.handle_radius_m) / (2 * mu)
    if strategy == "rigid":
        force = np.maximum(settings.safety_factor * turn_limit, settings.min_force_N)
    else:
        force = np.maximum(settings.safety_factor * f_t / (2 * mu), settings.min_force_N)
    if departure_m is not None:     # the far pad keeps contact against the arm's squeeze
        force = np.maximum(force, settings.safety_factor * settings.arm_stiffness_N_m * departure_m / 2)
    window_ok = True if strategy == "rigid" else bool(np.all(force < turn_limit))
    return GripProfile(force_N=force, turn_limit_N=turn_limit, mu=mu, mu_source=source,
                       mu_lower_bound=bound,
                       window_ok=window_ok, max_force_N=float(settings.max_force_N),
                       within_rating=bool(np.all(force <= settings.max_force_N)),
                       departure_max_m=float(np.max(departure_m)) if departure_m is not None and len(t) else 0.0)
