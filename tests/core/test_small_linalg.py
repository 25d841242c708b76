"""Tests of slipkit.core.small_linalg against numpy.linalg, including its errors."""

import numpy as np
import pytest

from slipkit.core import small_linalg


@pytest.mark.parametrize("n", [2, 3, 5, 6])
def test_solve_eigh_svd_are_numpys(n):
    rng = np.random.default_rng(n)
    a, b = rng.normal(size=(n, n)), rng.normal(size=n)
    np.testing.assert_allclose(small_linalg.solve(a, b), np.linalg.solve(a, b), rtol=1e-12, atol=1e-12)
    symmetric = a @ a.T
    values, vectors = small_linalg.eigh(symmetric)
    expected_values, expected_vectors = np.linalg.eigh(symmetric)
    np.testing.assert_allclose(values, expected_values, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(np.abs(vectors.T @ expected_vectors), np.eye(n), atol=1e-9)  # up to sign
    u, s, vt = small_linalg.svd(a)
    np.testing.assert_allclose(s, np.linalg.svd(a)[1], rtol=1e-12)
    np.testing.assert_allclose(u * s @ vt, a, atol=1e-12)
    np.testing.assert_allclose(u.T @ u, np.eye(n), atol=1e-12)


@pytest.mark.parametrize("shape", [(3, 3), (34, 3, 3), (5, 4, 4)])
def test_eigvalsh_is_numpys_on_one_matrix_or_a_stack(shape):
    a = np.random.default_rng(len(shape)).normal(size=shape)
    symmetric = a @ np.swapaxes(a, -1, -2)
    np.testing.assert_allclose(small_linalg.eigvalsh(symmetric), np.linalg.eigvalsh(symmetric), rtol=1e-12, atol=1e-12)


def test_a_singular_system_raises_numpys_error():
    with pytest.raises(np.linalg.LinAlgError):
        small_linalg.solve(np.ones((3, 3)), np.ones(3))


def test_inputs_are_left_as_they_were():
    rng = np.random.default_rng(7)
    a = rng.normal(size=(4, 4))
    kept = a.copy()
    small_linalg.solve(a, np.ones(4)), small_linalg.svd(a), small_linalg.eigh(a @ a.T)
    np.testing.assert_array_equal(a, kept)


def test_without_numpys_gufuncs_np_linalg_answers(monkeypatch):
    """numpy 1.x names its SVD gufuncs otherwise: the module then calls np.linalg itself."""
    rng = np.random.default_rng(11)
    a = rng.normal(size=(3, 3))
    expected = small_linalg.solve(a, np.ones(3)), small_linalg.svd(a)[1], small_linalg.eigh(a @ a.T)[0]
    expected += (small_linalg.eigvalsh(a @ a.T),)
    for name in ("_SOLVE", "_EIGH", "_EIGVALSH", "_SVD"):
        monkeypatch.setattr(small_linalg, name, None)
    np.testing.assert_allclose(small_linalg.solve(a, np.ones(3)), expected[0], rtol=1e-12)
    np.testing.assert_allclose(small_linalg.svd(a)[1], expected[1], rtol=1e-12)
    np.testing.assert_allclose(small_linalg.eigh(a @ a.T)[0], expected[2], rtol=1e-12)
    np.testing.assert_allclose(small_linalg.eigvalsh(a @ a.T), expected[3], rtol=1e-12)
    with pytest.raises(np.linalg.LinAlgError):
        small_linalg.solve(np.ones((3, 3)), np.ones(3))


def test_a_failed_call_warns_nothing_and_leaves_the_error_state_as_it_was():
    """The gufuncs run with floating-point errors ignored (set through numpy's own
    context variable, as np.errstate does), and the caller's error state comes back."""
    import warnings

    before = np.geterr()
    with np.errstate(invalid="raise"), warnings.catch_warnings():
        warnings.simplefilter("error")
        inner = np.geterr()
        with pytest.raises(np.linalg.LinAlgError):
            small_linalg.solve(np.ones((3, 3)), np.ones(3))
        # LAPACK's failure raises the invalid flag, which "raise" would turn into an error here
        assert np.isnan(small_linalg.quietly(small_linalg._SOLVE, np.ones((3, 3)), np.ones(3), signature="dd->d")).all()
        assert np.isnan(small_linalg.quietly(np.subtract, np.inf, np.inf))  # any numpy call, likewise
        assert np.geterr() == inner
        with pytest.raises(FloatingPointError):  # the caller's "raise" still holds outside the call
            np.sqrt(np.array([-1.0]))
    assert np.geterr() == before


@pytest.mark.parametrize("subscripts, shapes", [("dn,dcn->cn", [(6, 50), (6, 4, 50)]), ("dn,dn->n", [(3, 7), (3, 7)]),
                                                ("kij,kj->ki", [(5, 3, 3), (5, 3)]), ("ni,nj->nij", [(9, 3), (9, 3)])])
def test_einsum_is_numpys_bit_for_bit(subscripts, shapes):
    rng = np.random.default_rng(len(subscripts))
    operands = [rng.normal(size=shape) for shape in shapes]
    np.testing.assert_array_equal(small_linalg.einsum(subscripts, *operands), np.einsum(subscripts, *operands))
