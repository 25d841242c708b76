"""Cost term: the step kept small, ``damping || dq ||^2`` (Levenberg-Marquardt).

Keeps the QP strictly convex where the Jacobian loses rank (singularities).
"""

from __future__ import annotations

import numpy as np


class Damping:
    """Damping on an ``n``-joint step."""

    def __init__(self, n: int, damping: float):
        #: (n,) the Hessian's diagonal.
        self.diagonal = np.full(n, damping)
