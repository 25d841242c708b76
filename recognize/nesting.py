"""A general model never fits worse than its special case.

A line is an arc's limit (infinite radius), a line and an arc each lie in a
plane, a fixed orientation is a slip about any axis the tongs keep, and a
rigid door is a slip about its hinge. Least-squares fits from different
starts can still end with the general model explaining the data worse than
the special one (an arc fit stuck far from the shallow arc a drawer's rail
makes), and a base test that then compares them reads that as evidence for
the special case. So each general model is also started from, or compared
with, its special cases, and the one with the lower robust cost is kept.

The cost is Tukey's bisquare loss ``sum w rho(e / s)`` with one scale ``s``
for all the candidates (the special model's robust scale): the candidates are
judged by the same rule, and a glitch costs every one of them the same.
Where there are several special models (the plane holds the line and the
arc), each has a scale of its own, and a bounded loss can rank two candidates
one way under one scale and the other way under another; so the candidate
kept must also cost no more than each special model under that model's own
scale (``Bound``). The plane that holds a special path is nearer every
point than the path is, row by row, so it meets that path's bound under any
scale, and the general model then never costs more than its special cases
wherever any candidate meets all the bounds (on 1000 random paths one always
did). The slip axis, whose special cases share the fixed orientation's
scale, is judged by one scale as before.
Units: those of the residuals (m, rad).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from recognize.robust import TUKEY_C, robust_scale
from slipkit.core.rotations import orthonormal_frame

ROUNDING = 1e-9  # relative (and absolute, in loss units) slack of Bound.holds


def tukey_loss(residuals: np.ndarray, scale: float) -> np.ndarray:
    """Tukey's bisquare loss of each residual (dimensionless, at most c^2/6)."""
    # c²/6 (1 - (1 - x²)³), x = min(|r| / (c s), 1), in place on one copy: ``** 3`` is a
    # general power (numpy's fast paths stop at squares), several times a product's cost.
    x = np.abs(residuals) * (1.0 / (TUKEY_C * scale))
    np.minimum(x, 1.0, out=x)
    x *= x
    np.subtract(1.0, x, out=x)
    loss = x * x
    loss *= x
    np.subtract(1.0, loss, out=loss)
    loss *= TUKEY_C**2 / 6.0
    return loss


def common_scale(residuals: np.ndarray, weights: np.ndarray, floor: float) -> float:
    """The robust scale of the special model's residuals on the allowed rows.
    ``residuals`` may be ``(N,)`` or stacked components ``(kN,)``."""
    allowed = weights > 0
    if len(residuals) != len(weights):
        allowed = np.tile(allowed, len(residuals) // len(weights))
    return robust_scale(residuals[allowed], floor)


def cost(residuals: np.ndarray, weights: np.ndarray, scale: float) -> float:
    """Robust cost of per-row residual sizes ``(N,)`` on the rows of weight > 0."""
    return float((tukey_loss(residuals, scale) * (weights > 0)).sum())


def costs(residuals: np.ndarray, weights: np.ndarray, scale: float) -> np.ndarray:
    """``cost`` of each candidate's per-row residual sizes, ``(k, N)`` -> ``(k,)``."""
    return tukey_loss(residuals, scale) @ (weights > 0).astype(float)


@dataclass(frozen=True)
class Bound:
    """A special model's robust cost under its own scale (``common_scale`` of
    its residuals; ``scale`` in the residuals' unit): what a general model
    kept in its place may cost under that scale at most."""

    scale: float
    cost: float

    @classmethod
    def of(cls, residuals: np.ndarray, weights: np.ndarray, floor: float) -> "Bound":
        """The bound of a special model's per-row residual sizes ``(N,)``."""
        scale = common_scale(residuals, weights, floor)
        return cls(scale, cost(residuals, weights, scale))

    def holds(self, residuals: np.ndarray, weights: np.ndarray) -> bool:
        """Whether per-row residual sizes ``(N,)`` cost no more than the bound
        (up to rounding: a special model's plane is within its residuals only to
        the last bits of the distances, computed another way)."""
        return cost(residuals, weights, self.scale) <= self.cost * (1.0 + ROUNDING) + ROUNDING


def circle_distances(r, circles) -> np.ndarray:
    """Distances ``(k, N)`` (m) of ``r`` from each of the ``circles`` (centre, axis,
    radius): ``hypot(h, rho - radius)`` of ``circle_fit.distances``, all at once."""
    frames = np.array([orthonormal_frame(axis) for _, axis, _ in circles])  # (k, 3 rows e1 e2 axis, 3)
    centres = np.array([centre for centre, _, _ in circles])
    radii = np.array([radius for _, _, radius in circles])
    # (r - c_k) in frame k for every k by one product: r in all frames, less each centre in its own.
    local = (r @ frames.reshape(-1, 3).T).reshape(len(r), len(circles), 3) - np.einsum("kij,kj->ki", frames, centres)
    return np.hypot(local[:, :, 2], np.hypot(local[:, :, 0], local[:, :, 1]) - radii).T
