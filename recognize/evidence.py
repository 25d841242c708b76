"""Per-sample evidence residuals of a fitted model (paper §IV-A).

- ``E_r = |r* - r|`` (m): distance to the closest consistent position.
- ``E_f = |Φ_rᵀλ - f_μ + f| / |f|``: the share of the applied force that
  neither a reaction of the constraint nor friction explains.
- ``E_q = angle(A, A*)`` (rad): to the closest consistent orientation.
- ``E_n = |Φ_πᵀλ - n_μ + n|`` (N·m): the moment left over likewise.

Decisions where the paper defers to Subramani et al. (2020):

- λ is the least-squares multiplier: the reaction is the projection of the
  applied wrench onto the span of the constraint's rows ``[Φ_r, Φ_π]``. For
  E_n the force and moment equations are solved together ("the same λ"),
  with moments divided by ``settings.wrench_length_m`` so both are forces.
- Friction is "all forces in the direction of motion": the part of what is
  left after the reaction that lies along the model's own motions at the
  closest pose: the measured velocity and the measured rotation, each
  projected onto the model's allowed motions (each joint has its friction). For a 1-DoF model this makes E_f vanish, so force evidence acts
  where a base allows motions the demonstration did not use (the plane).
- Force evidence is taken only while the grasp point moves: at rest the
  direction of friction is undefined.

Arrays are world frame; ``r``, ``f``, ``n`` are ``(N, 3)``; ``A`` ``(N, 3, 3)``.
"""

from __future__ import annotations

import numpy as np

from recognize.quaternions import rotation_vectors


def window_indices(t: np.ndarray, window_s: float) -> tuple[np.ndarray, np.ndarray]:
    """For each sample, the first and last sample within ±window/2 of it."""
    lower = np.searchsorted(t, t - 0.5 * window_s, side="left")
    upper = np.searchsorted(t, t + 0.5 * window_s, side="right") - 1
    lower = np.minimum(lower, np.arange(len(t)) - 1).clip(0)
    upper = np.maximum(upper, np.arange(len(t)) + 1).clip(max=len(t) - 1)
    return lower, upper


def linear_velocity(t, r, window_s):
    """Velocity (m/s) by differences across a centred window of ``window_s``."""
    lower, upper = window_indices(t, window_s)
    return (r[upper] - r[lower]) / (t[upper] - t[lower])[:, None]


def angular_velocity(t, A, window_s):
    """World-frame angular velocity (rad/s) across a centred window."""
    lower, upper = window_indices(t, window_s)
    relative = A[upper] @ np.swapaxes(A[lower], 1, 2)
    return rotation_vectors(relative) / (t[upper] - t[lower])[:, None]


def _unexplained(jacobian, load, motions):
    """What of ``load`` neither the rows of ``jacobian`` (reactions) nor
    friction along each of ``motions`` within the allowed motions explains.

    ``jacobian`` ``(N, k, d)``, ``load`` ``(N, d)``, ``motions`` a list of
    ``(N, d)`` motion directions (each joint of the model has its own
    friction: the door's hinge, the slip between pads and handle).
    """
    gram = jacobian @ np.swapaxes(jacobian, 1, 2)
    gram += 1e-12 * np.eye(gram.shape[1])
    stacked = np.stack([load, *motions], axis=2)
    multipliers = np.linalg.solve(gram, jacobian @ stacked)
    free = stacked - np.swapaxes(jacobian, 1, 2) @ multipliers
    left = free[:, :, 0]
    basis = []
    for j in range(1, free.shape[2]):  # Gram–Schmidt over the allowed motions
        direction = free[:, :, j]
        for b in basis:
            direction = direction - np.sum(direction * b, axis=1, keepdims=True) * b
        size = np.linalg.norm(direction, axis=1, keepdims=True)
        direction = np.where(size > 1e-9, direction / np.maximum(size, 1e-300), 0.0)
        basis.append(direction)
        left = left - np.sum(left * direction, axis=1, keepdims=True) * direction
    return left


def force_residual(model, r_star, force, velocity):
    """Unexplained force (N), ``(N, 3)``, with the base model's position rows only."""
    phi_r = model.base_part.position_jacobian(r_star)
    return _unexplained(np.asarray(phi_r), force, [velocity])


def moment_residual(model, r_star, A_star, force, moment, velocity, omega, length_m):
    """Unexplained moment (N·m), ``(N, 3)``, from the full wrench.

    Friction may act along the grasp point's motion and about the tongs'
    rotation, each projected onto the motions the model allows.
    """
    phi_r, phi_pi = model.jacobians(r_star, A_star)
    jacobian = np.concatenate([phi_r, phi_pi / length_m], axis=2)
    wrench = np.concatenate([force, moment / length_m], axis=1)
    zeros = np.zeros_like(velocity)
    translation = np.concatenate([velocity, zeros], axis=1)
    rotation = np.concatenate([zeros, omega * length_m], axis=1)
    return _unexplained(jacobian, wrench, [translation, rotation])[:, 3:] * length_m
