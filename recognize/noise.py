"""The recording's own noise levels, and the single-frame glitches in it.

Thresholds tuned to one noise level fail on another recording, so the
measurement-error levels that the paper's selection counts against (its
r_SE, q_SE, f_SE, n_SE) start from noise measured on the recording itself.

Method: the third difference of a smooth signal sampled fast enough is close
to zero, while for white noise of standard deviation sigma it has variance
20 sigma^2 (coefficients 1, -3, 3, -1). A median absolute deviation of the
third differences therefore estimates sigma, robust to the motion's own jerk
and to glitches.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from slipkit.core.rotations import angle_between

THIRD_DIFFERENCE_GAIN = np.sqrt(20.0)


@dataclass(frozen=True)
class NoiseLevels:
    """Per-axis standard deviations of the measurement noise."""

    position_m: float
    orientation_rad: float | None
    force_N: float | None
    moment_Nm: float | None

    def scaled(self, gains: dict[str, float]) -> "NoiseLevels":
        """Noise left after smoothing with the given per-channel gains."""
        def scale(value, gain):
            return None if value is None else value * gain

        return NoiseLevels(self.position_m * gains["position"], scale(self.orientation_rad, gains["orientation"]),
                           scale(self.force_N, gains["force"]), scale(self.moment_Nm, gains["moment"]))


def third_difference_sigma(values: np.ndarray) -> float | None:
    """Per-axis noise sigma of an ``(N, d)`` signal from its third differences.

    Only windows of four consecutive valid rows count, so dropouts do not
    masquerade as noise.
    """
    valid = np.all(np.isfinite(values), axis=1)
    window_ok = valid[:-3] & valid[1:-2] & valid[2:-1] & valid[3:]
    if window_ok.sum() < 4:
        return None
    third = values[3:] - 3.0 * values[2:-1] + 3.0 * values[1:-2] - values[:-3]
    mad = np.median(np.abs(third[window_ok]), axis=0)
    return float(np.sqrt(np.mean((1.4826 * mad / THIRD_DIFFERENCE_GAIN) ** 2)))


def _orientation_increments(world_R_tong: np.ndarray) -> np.ndarray:
    """Body-frame rotation vectors between consecutive samples, ``(N-1, 3)``.

    Taken as ``vee(R - Rᵀ) / 2`` of each relative rotation, which is the
    rotation vector times sin(angle)/angle: exact enough for the small
    sample-to-sample turns whose noise is measured here, and cheap.
    """
    relative = np.swapaxes(world_R_tong[:-1], 1, 2) @ world_R_tong[1:]
    return 0.5 * np.stack([relative[:, 2, 1] - relative[:, 1, 2], relative[:, 0, 2] - relative[:, 2, 0],
                           relative[:, 1, 0] - relative[:, 0, 1]], axis=1)


def estimate_noise(position, world_R_tong, force, moment) -> NoiseLevels:
    """Noise levels of a recording; ``None`` for a channel it lacks.

    Orientation noise comes from second differences of the per-sample
    rotation increments (third differences of the orientation itself).
    """
    position_sigma = third_difference_sigma(position) or 0.0
    orientation_sigma = None
    if world_R_tong is not None:
        increments = _orientation_increments(world_R_tong)
        valid = np.all(np.isfinite(increments), axis=1)
        ok = valid[:-2] & valid[1:-1] & valid[2:]
        if ok.sum() >= 4:
            second = increments[2:] - 2.0 * increments[1:-1] + increments[:-2]
            mad = np.median(np.abs(second[ok]), axis=0)
            orientation_sigma = float(np.sqrt(np.mean((1.4826 * mad / THIRD_DIFFERENCE_GAIN) ** 2)))
    force_sigma = third_difference_sigma(force) if force is not None else None
    moment_sigma = third_difference_sigma(moment) if moment is not None else None
    return NoiseLevels(position_sigma, orientation_sigma, force_sigma, moment_sigma)


def glitch_mask(position, world_R_tong, noise: NoiseLevels, settings) -> np.ndarray:
    """Samples that jump away from both neighbours and back: single-frame glitches.

    A sample is a glitch when it is farther than the glitch threshold from
    each of its valid neighbours while those neighbours are close to each
    other. These get zero weight in the first IRLS iteration so that no closed
    -form initial guess is dragged by them; IRLS then decides on its own.
    """
    n = len(position)
    mask = np.zeros(n, dtype=bool)
    if n < 3:
        return mask
    jump_m = max(settings.glitch_sigmas * noise.position_m, settings.glitch_position_floor_m)
    before = np.linalg.norm(position[1:-1] - position[:-2], axis=1)
    after = np.linalg.norm(position[1:-1] - position[2:], axis=1)
    across = np.linalg.norm(position[2:] - position[:-2], axis=1)
    mask[1:-1] |= (before > jump_m) & (after > jump_m) & (across < 0.5 * np.minimum(before, after))
    if world_R_tong is not None and noise.orientation_rad is not None:
        jump_rad = max(settings.glitch_sigmas * noise.orientation_rad,
                       np.radians(settings.glitch_orientation_floor_deg))
        before = angle_between(world_R_tong[1:-1], world_R_tong[:-2])
        after = angle_between(world_R_tong[1:-1], world_R_tong[2:])
        across = angle_between(world_R_tong[2:], world_R_tong[:-2])
        mask[1:-1] |= (before > jump_rad) & (after > jump_rad) & (across < 0.5 * np.minimum(before, after))
    return mask
