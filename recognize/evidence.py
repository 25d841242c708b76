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

``residuals`` gives one model's channels over the samples, from the measured
twist (``Motion``, shared by every model) and the closest poses
(``ClosestPoses``, each fitted part's computed once for the nine models);
``add_moment_residuals`` adds E_n for the chosen base's models.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from recognize.column_statistics import finite_rows
from recognize.order_statistics import percentile
from recognize.quaternions import rotation_vectors
from recognize.unexplained import batched_unexplained, left_of, most_rows_first, row_spans, unexplained
from slipkit.core.rotations import angle_between, row_norms


def window_indices(t: np.ndarray, window_s: float) -> tuple[np.ndarray, np.ndarray]:
    """For each sample, the first and last sample within ±window/2 of it."""
    lower = np.searchsorted(t, t - 0.5 * window_s, side="left")
    upper = np.searchsorted(t, t + 0.5 * window_s, side="right") - 1
    rows = np.arange(len(t))
    # (np.maximum and np.minimum: ndarray.clip's wrapper costs several times either)
    lower = np.maximum(np.minimum(lower, rows - 1), 0)
    upper = np.minimum(np.maximum(upper, rows + 1), len(t) - 1)
    return lower, upper


def linear_velocity(t, r, window_s, indices=None):
    """Velocity (m/s) by differences across a centred window of ``window_s``
    (``indices``: its ``window_indices``, when already known)."""
    lower, upper = window_indices(t, window_s) if indices is None else indices
    return (r[upper] - r[lower]) / (t[upper] - t[lower])[:, None]


def angular_velocity(t, A, window_s, indices=None):
    """World-frame angular velocity (rad/s) across a centred window."""
    lower, upper = window_indices(t, window_s) if indices is None else indices
    relative = A[upper] @ np.swapaxes(A[lower], 1, 2)
    return rotation_vectors(relative) / (t[upper] - t[lower])[:, None]


def force_residual(model, r_star, force, velocity):
    """Unexplained force (N), ``(N, 3)``, with the base model's position rows only."""
    phi_r = model.base_part.position_jacobian(r_star)
    return unexplained(np.asarray(phi_r), force, [velocity])


def moment_residual(model, r_star, A_star, force, moment, velocity, omega, length_m):
    """Unexplained moment (N·m), ``(N, 3)``, from the full wrench.

    Friction may act along the grasp point's motion and about the tongs'
    rotation, each projected onto the motions the model allows.
    """
    wrench, translation, rotation = _wrench_motions(force, moment, velocity, omega, length_m)
    jacobian = _wrench_jacobian(model, r_star, A_star, length_m)
    return unexplained(jacobian, wrench, [translation, rotation])[:, 3:] * length_m


def _wrench_jacobian(model, r_star, A_star, length_m):
    """``[Φ_r, Φ_π / length]`` ``(N, k, 6)``: the constraint rows against a wrench
    whose moments are divided by ``length_m``, so that both halves are forces."""
    phi_r, phi_pi = model.jacobians(r_star, A_star)
    return np.concatenate([phi_r, phi_pi / length_m], axis=2)


def _wrench_motions(force, moment, velocity, omega, length_m):
    """The wrench ``[f, n / length]`` and the two motions friction may act along,
    ``[v, 0]`` and ``[0, ω length]``, each ``(N, 6)``."""
    wrench = np.concatenate([force, moment / length_m], axis=1)
    zeros = np.zeros_like(velocity)
    return wrench, np.concatenate([velocity, zeros], axis=1), np.concatenate([zeros, omega * length_m], axis=1)


@dataclass
class Motion:
    """Measured twist of the smoothed recording, shared by every model: each
    model projects it onto the motions it allows."""

    velocity: np.ndarray  # (N, 3) m/s, NaN where unknown
    omega: np.ndarray  # (N, 3) rad/s, world frame
    moving: np.ndarray  # (N,) bool: fast enough for friction to have a direction

    @classmethod
    def of(cls, samples, noise, settings) -> "Motion":
        n = len(samples.t)
        velocity, omega = np.full((n, 3), np.nan), np.full((n, 3), np.nan)
        rows, window_s = samples.has_position, settings.velocity_window_s
        indices = window_indices(samples.t[rows], window_s)
        velocity[rows] = linear_velocity(samples.t[rows], samples.position[rows], window_s, indices)
        if samples.has_pose.sum() >= 2:
            same_rows = np.array_equal(samples.has_pose, rows)  # usually: the windows are the same
            rows = samples.has_pose
            omega[rows] = angular_velocity(samples.t[rows], samples.world_R_tong[rows], window_s,
                                           indices if same_rows else None)
        speed = row_norms(velocity)
        finite = np.isfinite(speed)
        # Fast enough that the direction of motion is known to within a few
        # degrees: speed well above the velocity noise of the window's difference.
        velocity_noise = np.sqrt(2.0) * noise.position_m / settings.velocity_window_s
        threshold = max(settings.min_speed_m_s, 0.1 * percentile(speed[finite], 90),
                        settings.speed_sigmas * velocity_noise)
        moving = np.zeros(n, dtype=bool)
        moving[finite] = speed[finite] > threshold
        return cls(velocity, omega, moving)


class Evaluation:
    """What every model's residuals share: the rows each channel is evaluated at,
    the measured values there, and each fitted part's closest consistent
    positions and poses, each computed once (the nine models share three base
    parts, the slip models one slip axis, the rigid ones but axial one
    orientation)."""

    def __init__(self, samples, motion):
        self.samples, self.motion, self._memo = samples, motion, {}
        among_positions = np.cumsum(samples.has_position) - 1  # each row's place among the position rows
        self.pose_rows = samples.has_pose
        self.pose_among_positions = among_positions[samples.has_pose]
        # Usually every position row has pose: the pose rows' points are then the position rows' own.
        self.poses_are_positions = bool(np.array_equal(samples.has_pose, samples.has_position))
        self.r = samples.position[samples.has_pose]
        self.A = None if samples.world_R_tong is None else samples.world_R_tong[samples.has_pose]
        # Position rows without orientation need the base part's own distance (pose rows get the pose's).
        self.positions_apart = not samples.has_pose.any() or bool(np.any(samples.has_position & ~samples.has_pose))
        if samples.force is not None:
            self.force_rows = np.flatnonzero(samples.has_force & motion.moving)
            self.force_among_positions = among_positions[self.force_rows]
            self.force = samples.force[self.force_rows]
            self.force_size = np.maximum(row_norms(self.force), 1e-9)
        self.wrench_rows = np.flatnonzero(samples.has_wrench & finite_rows(motion.omega))
        self.wrench_among_poses = (np.cumsum(samples.has_pose) - 1)[self.wrench_rows]

    def points(self, part) -> np.ndarray:
        """(P, 3) closest points of base ``part`` at the position rows."""
        key = ("points", id(part))
        if key not in self._memo:
            self._memo[key] = (part, part.closest_point(self.samples.position[self.samples.has_position]))
        return self._memo[key][1]

    def pose_points(self, part) -> np.ndarray:
        """``points(part)`` at the pose rows."""
        if self.poses_are_positions:
            return self.points(part)
        key = ("pose points", id(part))
        if key not in self._memo:
            self._memo[key] = (part, self.points(part)[self.pose_among_positions])
        return self._memo[key][1]

    def pose(self, model):
        """``(r*, A*)`` at the pose rows, as ``ConstraintModel.closest_pose`` gives them."""
        part = model.orientation_part
        if part is None:
            return self.pose_points(model.base_part), self.A
        key = ("pose", id(part))
        if key not in self._memo:
            self._memo[key] = (part, part.closest_pose(self.r, self.A))
        r_star, A_star = self._memo[key][1]
        return (self.pose_points(model.base_part) if r_star is None else r_star), A_star

    def distances(self, r_star) -> np.ndarray:
        """E_r at the pose rows (m) of closest positions ``r_star`` (the models that
        share a base part and take their positions from it share them)."""
        key = ("distances", id(r_star))
        if key not in self._memo:
            self._memo[key] = (r_star, row_norms(r_star - self.r))
        return self._memo[key][1]

    def angles(self, model) -> np.ndarray:
        """E_q at the pose rows (rad): the angle of each measured orientation from
        the closest consistent one of ``model``'s orientation part (the three slip
        models share one, the prismatic and planar rigid ones another)."""
        part = model.orientation_part
        key = ("angles", id(part))
        if key not in self._memo:
            self._memo[key] = (part, angle_between(self.A, self.pose(model)[1]))
        return self._memo[key][1]


def residuals(models: dict, evaluation: Evaluation, poses: dict | None = None) -> dict:
    """Per-sample E_r, E_f (free models: the base's evidence) and E_q of each of
    ``models`` (by key) over all rows (NaN = not evaluated), ``{key: {channel:
    (N,)}}``; the closest poses at the pose rows go into ``poses[key]`` (for
    ``add_moment_residuals``)."""
    samples, motion = evaluation.samples, evaluation.motion
    n = len(samples.t)
    channels = ("position", "force", "force_N", "orientation", "moment")
    block = np.full((len(models), len(channels), n), np.nan)  # one allocation, a row per model and channel
    out = {key: dict(zip(channels, block[k])) for k, key in enumerate(models)}
    free = {key: model for key, model in models.items() if model.interaction == "free"}
    if samples.force is not None and free:
        use = evaluation.force_rows
        jacobians = [model.base_part.position_jacobian(evaluation.points(model.base_part)[evaluation.force_among_positions])
                     for model in free.values()]
        left_parts = batched_unexplained(jacobians, evaluation.force, [motion.velocity[use]])
        for key, left in zip(free, left_parts):
            out[key]["force_N"][use] = row_norms(left)
            out[key]["force"][use] = out[key]["force_N"][use] / evaluation.force_size
    for key, model in models.items():
        channels = out[key]
        if evaluation.positions_apart:  # pose rows are overwritten below
            rows = samples.has_position
            channels["position"][rows] = row_norms(evaluation.points(model.base_part) - samples.position[rows])
        if evaluation.A is not None and len(evaluation.A):
            r_star, A_star = evaluation.pose(model)
            if poses is not None:
                poses[key] = (r_star, A_star)
            channels["position"][evaluation.pose_rows] = evaluation.distances(r_star)
            # The free models keep the measured orientation: no angle to measure.
            channels["orientation"][evaluation.pose_rows] = (0.0 if model.orientation_part is None
                                                             else evaluation.angles(model))
    return out


def add_moment_residuals(residuals, models, evaluation: Evaluation, length_m: float, poses) -> None:
    """E_n of ``models`` (by key), into their residual dictionaries (N·m), in one
    batch; ``poses``: their closest poses at the pose rows (``residuals``),
    which hold the wrench rows."""
    use = evaluation.wrench_rows
    if use.size == 0:
        return
    samples, motion, at_pose = evaluation.samples, evaluation.motion, evaluation.wrench_among_poses
    blocks = {key: models[key].jacobians(*(pose[at_pose] for pose in poses[key])) for key in models}  # (Φ_r, Φ_π)
    keys = most_rows_first({key: phi_r.shape[1] for key, (phi_r, _) in blocks.items()})
    rows, n, repeat = blocks[keys[0]][0].shape[1], use.size, len(keys)
    # The columns of left_of written in place: [Φ_r, Φ_π / length] rows of each model (zero
    # rows below a model's own), the wrench [f, n / length], the motions [v, 0] and [0, ω length].
    vectors = np.zeros((6, rows + 3, repeat, n))
    for k, key in enumerate(keys):
        phi_r, phi_pi = blocks[key]
        vectors[:3, :phi_r.shape[1], k] = phi_r.transpose(2, 1, 0)
        vectors[3:, :phi_pi.shape[1], k] = phi_pi.transpose(2, 1, 0) * (1.0 / length_m)
    vectors[:3, rows] = samples.force[use].T[:, None]
    vectors[3:, rows] = (samples.moment[use] * (1.0 / length_m)).T[:, None]
    vectors[:3, rows + 1] = motion.velocity[use].T[:, None]
    vectors[3:, rows + 2] = (motion.omega[use] * length_m).T[:, None]
    spans = row_spans([blocks[key][0].shape[1] for key in keys], n)
    left = left_of(vectors.reshape(6, rows + 3, repeat * n), rows, spans).reshape(repeat, n, 6)
    for key, moment_left in zip(keys, left[:, :, 3:]):
        residuals[key]["moment"][use] = row_norms(moment_left) * length_m
