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
lacks these gufuncs, ``np.linalg`` is called directly. Two more fixed costs of
the same size go likewise: ``quietly`` runs any numpy call under the error state
of ``np.errstate(all="ignore")`` without building that state each time, and
``einsum`` is ``np.einsum`` without its Python wrapper.
"""

from __future__ import annotations

import math
from collections.abc import Callable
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

try:  # the floating-point error state that np.errstate(all="ignore") sets, made once
    from numpy._core._ufunc_config import _extobj_contextvar as _ERROR_STATE  # type: ignore[attr-defined]

    with np.errstate(all="ignore"):
        _IGNORE_ALL: Any = _ERROR_STATE.get()
except (ImportError, AttributeError):  # pragma: no cover - a numpy without it: np.errstate each call
    _ERROR_STATE = None


try:  # the C routine that np.einsum calls where it does not optimise (its default)
    from numpy._core.multiarray import c_einsum as _C_EINSUM
except ImportError:  # pragma: no cover - numpy 1.x keeps it in numpy.core
    _C_EINSUM = np.einsum


def einsum(subscripts: str, *operands: np.ndarray) -> np.ndarray:
    """``np.einsum(subscripts, *operands)`` (no ``optimize``): the same C routine,
    without the dispatch and the Python wrapper around it (1-2 us a call, as much
    as the sums of products of a hundred samples it serves)."""
    result: np.ndarray = _C_EINSUM(subscripts, *operands)
    return result


def quietly(function: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``function(*args, **kwargs)`` as under ``np.errstate(all="ignore")``. The
    error state is set through numpy's own context variable, as ``np.errstate``
    does, without building it anew: ``np.errstate`` costs about 2 us a call, as
    much as a 3x3 LAPACK routine or a row check of a thousand samples."""
    if _ERROR_STATE is None:
        with np.errstate(all="ignore"):
            return function(*args, **kwargs)
    token = _ERROR_STATE.set(_IGNORE_ALL)
    try:
        return function(*args, **kwargs)
    finally:
        _ERROR_STATE.reset(token)


def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.linalg.solve(a, b)`` for one small square ``a`` and vector ``b`` (LU, partial pivoting)."""
    if _SOLVE is not None and b.ndim == 1:
        x: np.ndarray = quietly(_SOLVE, a, b, signature="dd->d")
        if math.isfinite(sum(x.tolist())):  # NaN where LAPACK failed (floats: ndarray.sum's wrapper costs more)
            return x
    return np.linalg.solve(a, b)


def eigh(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.linalg.eigh(a)`` (lower triangle, ascending eigenvalues) for one small symmetric ``a``."""
    if _EIGH is not None:
        values, vectors = quietly(_EIGH, a, signature="d->dd")
        if math.isfinite(sum(values.tolist())):
            return values, vectors
    values, vectors = np.linalg.eigh(a)
    return values, vectors


def eigvalsh(a: np.ndarray) -> np.ndarray:
    """``np.linalg.eigvalsh(a)`` (lower triangle, ascending) for small symmetric ``a``
    ``(..., k, k)``, a stack of them too."""
    if _EIGVALSH is not None:
        values: np.ndarray = quietly(_EIGVALSH, a, signature="d->d")
        if math.isfinite(values.sum()):
            return values
    return np.linalg.eigvalsh(a)


def svd(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``np.linalg.svd(a)`` (``U``, descending singular values, ``Vt``) for one small ``a``."""
    if _SVD is not None:
        u, s, vt = quietly(_SVD, a, signature="d->ddd")
        if math.isfinite(sum(s.tolist())):
            return u, s, vt
    u, s, vt = np.linalg.svd(a)
    return u, s, vt
