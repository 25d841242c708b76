"""Dense linear algebra on tiny matrices (2x2 to 6x6) by LAPACK directly.

``np.linalg``'s wrappers spend 5-10 µs per call on checks and error-state
handling, several times what the LAPACK routine itself takes on a 3x3, and
recognition makes a few hundred such calls per recording (the fits' closed
forms and damped steps). These call the same routines (``gesv``, ``syevd``,
``gesdd``) through ``scipy.linalg.lapack`` and, where LAPACK reports a
failure (a singular matrix, no convergence), hand the matrix to ``np.linalg``,
whose error (:class:`numpy.linalg.LinAlgError`) and results they keep.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack


def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.linalg.solve(a, b)`` for one small square ``a`` (LU with partial pivoting)."""
    _, _, x, info = lapack.dgesv(a, b)
    solution: np.ndarray = x if info == 0 else np.linalg.solve(a, b)
    return solution


def eigh(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.linalg.eigh(a)`` (lower triangle, ascending eigenvalues) for one small symmetric ``a``."""
    values, vectors, info = lapack.dsyevd(a, compute_v=1, lower=1)
    if info != 0:
        values, vectors = np.linalg.eigh(a)
    return values, vectors


def svd(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``np.linalg.svd(a)`` (``U``, descending singular values, ``Vt``) for one small ``a``."""
    u, s, vt, info = lapack.dgesdd(a)
    if info != 0:
        u, s, vt = np.linalg.svd(a)
    return u, s, vt
