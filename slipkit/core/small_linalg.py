"""Dense linear algebra on tiny matrices (2x2 to 6x6), without the wrappers' cost.

``np.linalg``'s wrappers spend 3-5 µs per call on checks and error-state
handling, several times what the LAPACK routine itself takes on a 3x3, and
recognition makes a few dozen such calls per recording (the fits' closed
forms and damped steps). These call the generalized ufuncs that ``np.linalg``
itself calls (``numpy.linalg._umath_linalg``: LAPACK's ``gesv``, ``syevd``,
``gesdd``), and hand the matrix to ``np.linalg`` wherever the answer is not
finite (a singular matrix, no convergence: the gufunc then fills NaN), so
``np.linalg``'s results and errors (:class:`numpy.linalg.LinAlgError`) are
kept. ``scipy.linalg.lapack`` would do the same, but importing ``scipy.linalg``
costs every ``slipkit recognize`` process about 0.15 s. Where a numpy release
lacks these gufuncs, ``np.linalg`` is called directly.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

try:  # numpy's own LAPACK gufuncs (numpy >= 2.0 names); np.linalg where they are missing
    from numpy.linalg import _umath_linalg as _gufuncs

    _SOLVE: Any = _gufuncs.solve1
    _EIGH: Any = _gufuncs.eigh_lo
    _EIGVALSH: Any = _gufuncs.eigvalsh_lo
    _SVD: Any = _gufuncs.svd_f
except (ImportError, AttributeError):  # pragma: no cover - numpy 1.x names its SVD gufuncs otherwise
    _SOLVE = _EIGH = _EIGVALSH = _SVD = None


def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.linalg.solve(a, b)`` for one small square ``a`` and vector ``b`` (LU, partial pivoting)."""
    if _SOLVE is not None and b.ndim == 1:
        with np.errstate(all="ignore"):
            x: np.ndarray = _SOLVE(a, b, signature="dd->d")
        if math.isfinite(sum(x.tolist())):  # NaN where LAPACK failed (floats: ndarray.sum's wrapper costs more)
            return x
    return np.linalg.solve(a, b)


def eigh(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.linalg.eigh(a)`` (lower triangle, ascending eigenvalues) for one small symmetric ``a``."""
    if _EIGH is not None:
        with np.errstate(all="ignore"):
            values, vectors = _EIGH(a, signature="d->dd")
        if math.isfinite(sum(values.tolist())):
            return values, vectors
    values, vectors = np.linalg.eigh(a)
    return values, vectors


def eigvalsh(a: np.ndarray) -> np.ndarray:
    """``np.linalg.eigvalsh(a)`` (lower triangle, ascending) for small symmetric ``a``
    ``(..., k, k)``, a stack of them too."""
    if _EIGVALSH is not None:
        with np.errstate(all="ignore"):
            values: np.ndarray = _EIGVALSH(a, signature="d->d")
        if math.isfinite(values.sum()):
            return values
    return np.linalg.eigvalsh(a)


def svd(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``np.linalg.svd(a)`` (``U``, descending singular values, ``Vt``) for one small ``a``."""
    if _SVD is not None:
        with np.errstate(all="ignore"):
            u, s, vt = _SVD(a, signature="d->ddd")
        if math.isfinite(sum(s.tolist())):
            return u, s, vt
    u, s, vt = np.linalg.svd(a)
    return u, s, vt
