"""What real recordings have and a clean simulation lacks: the approach before
the tongs close on the handle, the release after, the hand's slow wobble off the
constraint, and a camera tracker's orientation error.

- Approach and release: the tongs come ``approach_m`` along their own axis
  (tong x, the direction they point, from the hand towards the handle) onto the
  handle in ``approach_s``, and leave ``release_m`` back along it in
  ``release_s``, a minimum-jerk stroke each. The pads touch nothing then: no
  force, no squeeze. The orientation stays at the engaged part's first and last.
- Wobble (hinge play, grasp compliance): a smooth random displacement of the
  grasp point, sinusoids of 0.1-1 Hz, each world component with RMS
  ``wobble_m / sqrt(2)``, so its distance off a 1-DoF path has RMS about
  ``wobble_m``. It is real motion, not sensor noise: the grasp point does move.
- Tracker orientation error: the tracker reports the orientation
  ``orientation_lag_s`` late and its rotation away from the first sample
  scaled by ``orientation_scale`` (a camera's depth error on a small marker);
  the tracked position stays true (so a grasp point away from the tracked
  marker, placed with the reported orientation, does not).

Units: m, s, rad; world frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from recognize.simulation.motion import smooth_noise
from slipkit.core.profiles import minimum_jerk

WOBBLE_MAX_FREQUENCY_HZ = 1.0


@dataclass(frozen=True)
class Phases:
    """Sample counts of approach, engaged part and release."""

    approach: int
    engaged: int
    release: int

    @classmethod
    def of(cls, scenario) -> "Phases":
        def count(distance_m, duration_s):
            return int(round(duration_s * scenario.rate_hz)) if distance_m > 0 else 0

        return cls(count(scenario.approach_m, scenario.approach_s), scenario.samples,
                   count(scenario.release_m, scenario.release_s))

    @property
    def total(self) -> int:
        return self.approach + self.engaged + self.release

    @property
    def engaged_rows(self) -> slice:
        return slice(self.approach, self.approach + self.engaged)


def approach_and_release(grasp_position, world_R_tong, phases: Phases, approach_m, release_m):
    """Grasp positions and orientations with approach and release added around
    the engaged ones: ``(total, 3)`` and ``(total, 3, 3)``."""
    approach_tau = np.arange(phases.approach) / max(phases.approach, 1)
    release_tau = np.arange(1, phases.release + 1) / max(phases.release, 1)
    first_axis, last_axis = world_R_tong[0][:, 0], world_R_tong[-1][:, 0]
    before = grasp_position[0] - np.outer(approach_m * (1.0 - minimum_jerk(approach_tau)), first_axis)
    after = grasp_position[-1] - np.outer(release_m * minimum_jerk(release_tau), last_axis)
    position = np.concatenate([before, grasp_position, after])
    rotation = np.concatenate([np.repeat(world_R_tong[:1], phases.approach, axis=0), world_R_tong,
                               np.repeat(world_R_tong[-1:], phases.release, axis=0)])
    return position, rotation


def pad_to(values, phases: Phases):
    """Zeros before and after the engaged rows (no contact): ``(total, ...)``."""
    shape = values.shape[1:]
    return np.concatenate([np.zeros((phases.approach, *shape)), values, np.zeros((phases.release, *shape))])


def wobble(t, rng, wobble_m) -> np.ndarray:
    """Slow displacement of the grasp point, ``(N, 3)`` m (zero when ``wobble_m`` is 0)."""
    if wobble_m <= 0:
        return np.zeros((len(t), 3))
    return wobble_m / np.sqrt(2.0) * smooth_noise(t, rng, dims=3, max_frequency_hz=WOBBLE_MAX_FREQUENCY_HZ)


def tracked_orientation(t, world_R_tong, lag_s, scale) -> np.ndarray:
    """What a tracker with orientation lag and scale error reports, ``(N, 3, 3)``."""
    if lag_s == 0 and scale == 1:
        return world_R_tong
    rotations = Rotation.from_matrix(world_R_tong)
    if lag_s != 0:
        rotations = Slerp(t, rotations)(np.clip(t - lag_s, t[0], t[-1]))
    matrices = rotations.as_matrix()
    if scale != 1:  # scaled sample-to-sample increments: a crank's full turn stays one turn
        increments = Rotation.from_matrix(matrices[1:] @ np.swapaxes(matrices[:-1], 1, 2)).as_rotvec()
        steps = Rotation.from_rotvec(scale * increments).as_matrix()
        for k in range(1, len(matrices)):
            matrices[k] = steps[k - 1] @ matrices[k - 1]
    return matrices
