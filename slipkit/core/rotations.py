"""Vectorised rotation helpers on stacks of 3x3 matrices.

scipy's ``Rotation`` is the reference, but composing and comparing thousands of
rotations through it costs milliseconds; the recognizer does this in its inner
loops, so these helpers work on ``(N, 3, 3)`` arrays directly.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import ArrayLike

from slipkit.core import small_linalg

#: The 3x3 identity, made once (np.eye costs a microsecond or two a call in the inner loops); read-only.
_IDENTITY = np.eye(3)
_IDENTITY.flags.writeable = False

#: 2 sqrt(2) (``angle_between``): np.sqrt of a float gives the same root, at a call's cost.
_TWO_SQRT_2 = 2.0 * math.sqrt(2.0)


def matrices_from_quaternions(quaternions: np.ndarray) -> np.ndarray:
    """Rotation matrices ``a_R_b`` ``(..., 3, 3)`` of unit quaternions ``a_q_b``
    ``(..., 4)``, ``[qx, qy, qz, qw]``; NaN entries propagate (missing samples)."""
    q = np.asarray(quaternions, dtype=float)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    matrix = np.empty(q.shape[:-1] + (3, 3))
    matrix[..., 0, 0] = 1.0 - 2.0 * (y * y + z * z)
    matrix[..., 0, 1] = 2.0 * (x * y - z * w)
    matrix[..., 0, 2] = 2.0 * (x * z + y * w)
    matrix[..., 1, 0] = 2.0 * (x * y + z * w)
    matrix[..., 1, 1] = 1.0 - 2.0 * (x * x + z * z)
    matrix[..., 1, 2] = 2.0 * (y * z - x * w)
    matrix[..., 2, 0] = 2.0 * (x * z - y * w)
    matrix[..., 2, 1] = 2.0 * (y * z + x * w)
    matrix[..., 2, 2] = 1.0 - 2.0 * (x * x + y * y)
    return matrix


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a x b`` over the last axis, broadcasting; ``np.cross`` costs several
    times more on the small arrays of the inner loops."""
    if a.ndim == 1 and b.ndim == 1:  # two vectors: plain floats, no per-element array calls
        (x, y, z), (u, v, w) = a.tolist(), b.tolist()
        return np.array([y * w - z * v, z * u - x * w, x * v - y * u])
    if a.ndim == 2 and b.ndim == 1:  # rows by one vector: a x b = aᵀ [b]x row by row, one product
        rows: np.ndarray = a @ skew(b)
        return rows
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    product: np.ndarray = np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)
    return product


def row_norms(vectors: np.ndarray) -> np.ndarray:
    """Euclidean norm of each row of ``(N, d)`` (``np.linalg.norm(axis=1)``, cheaper)."""
    # A matrix-vector product sums the squares twice as fast as einsum on (N, 3).
    norms: np.ndarray = np.sqrt(np.square(vectors) @ ones_vector(vectors.shape[1]))
    return norms


@functools.lru_cache(maxsize=16)
def ones_vector(size: int) -> np.ndarray:
    """A read-only vector of ``size`` ones (for row sums as products), made once per
    size: ``np.ones`` of a few entries costs about 1 µs, more than a short product."""
    ones = np.ones(size)
    ones.flags.writeable = False
    return ones


def rotate_rows(world_R: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """``world_R @ vector`` for ``(N, 3, 3)`` rotations and one 3-vector (or
    ``(3, k)`` vectors), ``(N, 3)`` (``(N, 3, k)``): one matrix product of the
    stacked rows, several times cheaper than numpy's batched ``@``."""
    shape = vector.shape if isinstance(vector, np.ndarray) else np.shape(vector)  # (np.shape: a wrapper)
    rotated: np.ndarray = (world_R.reshape(-1, 3) @ vector).reshape(world_R.shape[:-1] + shape[1:])
    return rotated


def skew(vector: np.ndarray) -> np.ndarray:
    """Cross-product matrix ``[v]x`` of a 3-vector, so ``skew(a) @ b == a x b``."""
    # As floats: unpacking an array makes three numpy scalars, each slower to place in the matrix.
    x, y, z = vector.tolist() if isinstance(vector, np.ndarray) else vector
    return np.array([0.0, -z, y, z, 0.0, -x, -y, x, 0.0]).reshape(3, 3)  # flat: a nested list costs twice as much


def angle_between(world_R_a: np.ndarray, world_R_b: np.ndarray) -> np.ndarray:
    """Geodesic angle (rad) between rotations, row by row.

    Uses ``||A - B||_F = 2 sqrt(2) sin(angle / 2)``, which stays accurate for
    small angles where ``arccos`` of the trace does not.
    """
    difference = row_norms((world_R_a - world_R_b).reshape(-1, 9))
    angle: np.ndarray = 2.0 * np.arcsin(np.minimum(difference / _TWO_SQRT_2, 1.0))  # (a norm: >= 0)
    return angle


def unwrapped(angles: np.ndarray) -> np.ndarray:
    """``np.unwrap(angles)`` (rad, period 2π) of a 1-D array by the same steps,
    without its general-axis bookkeeping, which costs several times the work here."""
    result: np.ndarray = angles.copy()
    if angles.size < 2:
        return result
    steps = angles[1:] - angles[:-1]
    if float(np.abs(steps).max()) < np.pi:  # no step to unwrap (a path sampled finely): nothing is added
        return result
    wrapped = np.mod(steps + np.pi, 2.0 * np.pi) - np.pi
    wrapped[(wrapped == -np.pi) & (steps > 0)] = np.pi
    correction = wrapped - steps
    correction[np.abs(steps) < np.pi] = 0.0
    result[1:] += np.cumsum(correction)
    return result


def rotations_about_axis(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """``(N, 3, 3)`` rotations by ``angles`` (rad) about one unit ``axis`` (Rodrigues)."""
    K = skew(axis)
    sine = np.sin(angles)[:, None, None]
    versine = (1.0 - np.cos(angles))[:, None, None]
    world_R_turned: np.ndarray = _IDENTITY + sine * K + versine * (K @ K)
    return world_R_turned


def turned_about_axis(axis: np.ndarray, angles: np.ndarray, world_R: np.ndarray) -> np.ndarray:
    """``rotations_about_axis(axis, angles) @ world_R`` for one ``(3, 3)``
    ``world_R``, ``(N, 3, 3)``: Rodrigues on the product,
    ``R + sin θ (K R) + (1 - cos θ) (K² R)``, with no matrix product per angle."""
    K = skew(axis)
    KR = K @ world_R
    turned: np.ndarray = (world_R + np.sin(angles)[:, None, None] * KR
                          + (1.0 - np.cos(angles))[:, None, None] * (K @ KR))
    return turned


def skew_rows(vectors: np.ndarray) -> np.ndarray:
    """``(N, 3, 3)`` cross-product matrices of ``(N, 3)`` vectors."""
    K = np.zeros((len(vectors), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -vectors[:, 2], vectors[:, 1], -vectors[:, 0]
    K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = vectors[:, 2], -vectors[:, 1], vectors[:, 0]
    return K


def unit(vector: ArrayLike) -> np.ndarray:
    """``vector`` scaled to unit length (rows, for a 2-D array)."""
    array = np.asarray(vector, dtype=float)
    # The norms as sums of squares by a product with ones: np.linalg.norm's wrapper costs more.
    scaled: np.ndarray = array / np.sqrt(np.square(array) @ ones_vector(array.shape[-1]))[..., None]
    return scaled


def perpendicular(direction: ArrayLike) -> np.ndarray:
    """A unit vector perpendicular to ``direction``: ``direction x helper``
    normalised, with ``helper`` the world axis least aligned with it."""
    along = unit(direction)
    helper = _IDENTITY[int(np.argmin(np.abs(along)))]
    return unit(cross(along, helper))


def orthonormal_basis(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors ``(e1, e2)`` with ``e1 x e2 = axis`` for a unit ``axis``."""
    e1, e2, _ = orthonormal_frame(axis)
    return e1, e2


def orthonormal_frame(axis: np.ndarray) -> np.ndarray:
    """``(3, 3)`` with rows ``e1, e2, axis`` of :func:`orthonormal_basis`.

    Plain floats: this is called on single vectors in inner loops, where
    numpy's per-call overhead would dominate.
    """
    x, y, z = axis.tolist() if isinstance(axis, np.ndarray) else (float(c) for c in axis)
    if abs(x) <= abs(y) and abs(x) <= abs(z):  # helper (1, 0, 0): e1 = helper x axis
        e1 = (0.0, -z, y)
    elif abs(y) <= abs(z):  # helper (0, 1, 0)
        e1 = (z, 0.0, -x)
    else:  # helper (0, 0, 1)
        e1 = (-y, x, 0.0)
    size = (e1[0] ** 2 + e1[1] ** 2 + e1[2] ** 2) ** 0.5
    a, b, c = e1[0] / size, e1[1] / size, e1[2] / size
    # One flat list, reshaped: numpy builds an array of nested lists at about twice the cost.
    return np.array([a, b, c, y * c - z * b, z * a - x * c, x * b - y * a, x, y, z]).reshape(3, 3)


def align_rotations(from_vectors: np.ndarray, to_vector: np.ndarray) -> np.ndarray:
    """Smallest rotations taking each unit row of ``from_vectors`` onto ``to_vector``.

    Returns ``(N, 3, 3)``. An antiparallel pair (a half turn, any axis) is
    rotated about an axis perpendicular to ``to_vector``.

    With ``n = a x b`` and ``c = a·b`` the rotation is ``c I + [n]x + n nᵀ / (1 + c)``
    (Rodrigues' formula with ``sin θ = |n|``, ``1 - cos θ = |n|² / (1 + c)``),
    no trigonometry; turns of more than about 170° (``c`` below
    ``-ALIGN_ALGEBRAIC_MIN_COSINE``), where ``1 + c`` loses digits, go by the axis and angle.
    """
    normal = cross(from_vectors, to_vector)
    cosine = np.minimum(np.maximum(from_vectors @ to_vector, -1.0), 1.0)
    to_R_from: np.ndarray = skew_rows(normal)
    to_R_from += normal[:, :, None] * (normal / (1.0 + np.maximum(cosine, -ALIGN_ALGEBRAIC_MIN_COSINE))[:, None])[:, None, :]
    to_R_from += cosine[:, None, None] * _IDENTITY
    wide = cosine < -ALIGN_ALGEBRAIC_MIN_COSINE
    if wide.any():
        to_R_from[wide] = _align_by_angle(normal[wide], cosine[wide], to_vector)
    return to_R_from


ALIGN_ALGEBRAIC_MIN_COSINE = 0.985  # cos 170°: 1 + c above 0.015, two digits lost at most


def _align_by_angle(normal: np.ndarray, cosine: np.ndarray, to_vector: np.ndarray) -> np.ndarray:
    """``align_rotations`` from ``n = a x b`` and ``c = a·b`` by the axis and angle."""
    sine = row_norms(normal)
    axes = np.where(sine[:, None] > 1e-12, normal / np.maximum(sine, 1e-300)[:, None],
                    orthonormal_basis(to_vector)[0])
    angles = np.arctan2(sine, cosine)
    K = skew_rows(axes)
    s = np.sin(angles)[:, None, None]
    v = (1.0 - np.cos(angles))[:, None, None]
    to_R_from: np.ndarray = _IDENTITY + s * K + v * (K @ K)
    return to_R_from


def chordal_mean(world_R_samples: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Weighted chordal L2 mean of ``(N, 3, 3)`` rotations: the rotation closest
    (in Frobenius norm) to ``sum w_i R_i`` (:func:`nearest_rotation`)."""
    return nearest_rotation((weights @ world_R_samples.reshape(-1, 9)).reshape(3, 3))


def nearest_rotation(matrix: np.ndarray) -> np.ndarray:
    """The rotation closest in Frobenius norm to a 3x3 ``matrix`` (the
    orthogonal Procrustes solution ``U diag(1, 1, det(U Vt)) Vt`` of its SVD)."""
    U, _, Vt = small_linalg.svd(matrix)
    # det(U Vt) is ±1 (both orthogonal), so the triple product's sign is LU's:
    # np.linalg.det's fixed cost is most of a 3x3 mean's.
    world_R_nearest: np.ndarray = U @ Vt
    (a, b, c), (d, e, f), (g, h, i) = world_R_nearest.tolist()
    if a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g) < 0:
        U = U * np.array([1.0, 1.0, -1.0])  # the third column flipped: U diag(1, 1, -1)
        world_R_nearest = U @ Vt
    return world_R_nearest
