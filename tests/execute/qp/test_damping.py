"""Damping: with it, the QP's unconstrained step is the damped least-squares one,
``J^T (J J^T + lambda I)^-1 e`` (closed form), finite even where J loses rank."""

import numpy as np

from execute.qp.damping import Damping


def test_the_step_is_the_damped_least_squares_step_even_at_a_singularity():
    rng = np.random.default_rng(0)
    J = rng.normal(size=(6, 7))
    J[5] = J[4]                        # rank 5: a singular direction
    e = rng.normal(size=6)
    for damping in (1e-6, 1e-2):
        H = J.T @ J + np.diag(Damping(7, damping).diagonal)
        dq = np.linalg.solve(H, J.T @ e)
        assert np.allclose(dq, J.T @ np.linalg.solve(J @ J.T + damping * np.eye(6), e), rtol=1e-6)
        assert np.isfinite(dq).all()


def test_the_diagonal_is_the_damping():
    assert np.array_equal(Damping(3, 1e-6).diagonal, np.full(3, 1e-6))
