"""Quaternions and rotation vectors of stacks of rotation matrices.

What ``scipy.spatial.transform.Rotation.from_matrix(...).as_quat()`` and
``.as_rotvec()`` give, by the same method (Markley 2008, "Unit quaternion from
rotation matrix": the largest of the four quaternion components computed
first, so no division by a small number), on ``(N, 3, 3)`` arrays in a few
numpy calls. Recognition converts a handful of matrices per recording, and
importing ``scipy.spatial`` costs every ``slipkit recognize`` process about
0.2 s of CPU, as much as recognizing ten recordings.

Matrices are rotations (orthonormal to rounding, as products of matrices made
from unit quaternions are); quaternions are ``[qx, qy, qz, qw]``.
"""

from __future__ import annotations

import numpy as np

from slipkit.core.rotations import ones_vector


def quaternions_from_matrices(world_R_b: np.ndarray) -> np.ndarray:
    """Unit quaternions ``(..., 4)`` ``[qx, qy, qz, qw]`` of rotation matrices
    ``(..., 3, 3)``, with scipy's choice of sign (that of the largest component's
    formula: no sign is flipped afterwards)."""
    R = np.asarray(world_R_b, dtype=float)
    if R.ndim == 2:  # one matrix: plain floats cost a tenth of the array path
        return _quaternion_of_one(R.tolist())
    shape = R.shape[:-2]
    R = R.reshape(-1, 9)
    trace = R[:, 0] + R[:, 4] + R[:, 8]
    quaternion = np.empty((len(R), 4))
    # Each formula gives 4 times the largest component times each component; the
    # usual one (w largest: turns below 90 degrees) for every row first.
    quaternion[:, 0] = R[:, 7] - R[:, 5]
    quaternion[:, 1] = R[:, 2] - R[:, 6]
    quaternion[:, 2] = R[:, 3] - R[:, 1]
    quaternion[:, 3] = 1.0 + trace
    # Rows where a diagonal entry is at least the trace take that entry's formula (argmax: the
    # first largest); where none is, as for every small turn, none needs one.
    if np.count_nonzero(trace > np.maximum(np.maximum(R[:, 0], R[:, 4]), R[:, 8])) == len(R):
        return _unit_rows(quaternion).reshape(shape + (4,))
    choice = np.argmax(np.array([R[:, 0], R[:, 4], R[:, 8], trace]), axis=0)
    for i in range(3):
        rows = (choice == i).nonzero()[0]
        if rows.size == 0:
            continue
        j, k = (i + 1) % 3, (i + 2) % 3
        m = R[rows].reshape(-1, 3, 3)
        quaternion[rows, i] = 1.0 - trace[rows] + 2.0 * m[:, i, i]
        quaternion[rows, j] = m[:, j, i] + m[:, i, j]
        quaternion[rows, k] = m[:, k, i] + m[:, i, k]
        quaternion[rows, 3] = m[:, k, j] - m[:, j, k]
    return _unit_rows(quaternion).reshape(shape + (4,))


def _unit_rows(quaternion: np.ndarray) -> np.ndarray:
    """``quaternion`` ``(N, 4)`` with each row scaled to unit length, in place."""
    quaternion /= np.sqrt(np.square(quaternion) @ ones_vector(4))[:, None]
    return quaternion


def _quaternion_of_one(m: list) -> np.ndarray:
    """``quaternions_from_matrices`` of one matrix given as nested lists."""
    trace = m[0][0] + m[1][1] + m[2][2]
    decision = [m[0][0], m[1][1], m[2][2], trace]
    choice = decision.index(max(decision))  # the first largest, as argmax
    if choice == 3:
        q = [m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1], 1.0 + trace]
    else:
        i, j, k = choice, (choice + 1) % 3, (choice + 2) % 3
        q = [0.0] * 4
        q[i] = 1.0 - trace + 2.0 * m[i][i]
        q[j] = m[j][i] + m[i][j]
        q[k] = m[k][i] + m[i][k]
        q[3] = m[k][j] - m[j][k]
    quaternion = np.array(q)
    return quaternion / np.sqrt(quaternion @ quaternion)


def rotation_vectors(world_R_b: np.ndarray) -> np.ndarray:
    """Rotation vectors ``(..., 3)`` (axis times angle in [0, pi], rad) of rotation
    matrices ``(..., 3, 3)``: 2 atan2(|v|, w) along the vector part ``v`` of the
    quaternion with ``w >= 0``, with scipy's series below 1e-3 rad."""
    quaternion = quaternions_from_matrices(world_R_b)
    if np.count_nonzero(quaternion[..., 3] < 0.0):  # (none for turns below half a turn: w's formula)
        quaternion = np.where(quaternion[..., 3:] < 0.0, -quaternion, quaternion)
    vector = quaternion[..., :3]
    sine_half = np.sqrt(np.add.reduce(vector * vector, axis=-1, keepdims=True))  # (np.sum, less its wrapper)
    angle = 2.0 * np.arctan2(sine_half, quaternion[..., 3:])
    small = angle <= 1e-3
    # angle / sin(angle / 2), by its series where the division would lose digits (each
    # form alone where every row takes it: the same numbers, fewer passes).
    count = np.count_nonzero(small)
    if count == 0:
        return angle / np.sin(0.5 * angle) * vector
    squared = angle * angle
    series = 2.0 + squared / 12.0 + 7.0 * squared * squared / 2880.0
    if count == small.size:
        return series * vector
    return np.where(small, series, angle / np.where(small, 1.0, np.sin(0.5 * angle))) * vector
