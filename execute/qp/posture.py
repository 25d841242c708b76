"""Cost term: the joints towards a posture, lightly, ``dq^T P dq + (g P (q - q_post))^T dq``.

``P`` is diagonal, ``weight (pi / range_i)^2`` for joint i: normalised by the
joint's range (at most 2 pi), so that clearing a narrow joint's limits weighs
as much as a wide one's. The gradient pulls the step a fraction ``gain`` of
the way back to ``q_post`` each step.
"""

from __future__ import annotations

import math

import numpy as np


class Posture:
    """Posture cost on ``arm`` (a ``robots.arms.Arm``); ``weight`` against the task rows' 1 per tolerance."""

    def __init__(self, arm, weight: float, gain: float):
        joint_range = np.minimum(arm.upper_limits - arm.lower_limits, 2 * math.pi)
        #: (n,) the Hessian's diagonal.
        self.diagonal = weight * (math.pi / joint_range) ** 2
        self._pull = self.diagonal * gain

    def gradient(self, q: np.ndarray, q_post: np.ndarray) -> np.ndarray:
        """(n,) the linear term ``f`` at ``q`` (rad) towards ``q_post`` (rad)."""
        return self._pull * (q - q_post)
