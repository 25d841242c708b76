"""recognize.unexplained: the load's part off the constraint rows and the motions, by
Gram-Schmidt over all samples at once, against per-sample least squares."""

import numpy as np
import pytest

from recognize import unexplained


@pytest.mark.parametrize("k, d, m", [(1, 3, 1), (2, 6, 2), (3, 6, 2), (4, 6, 1)])
def test_the_unexplained_part_is_the_projection_off_rows_and_motions(k, d, m):
    """unexplained.unexplained (Gram-Schmidt over all samples at once) against the
    projection computed per sample by least squares: the load less its projection
    onto the span of the constraint rows and of the motions' parts off them; a
    padded zero row and a motion inside the rows' span add nothing."""
    rng = np.random.default_rng(10 * k + d)
    jacobian = rng.normal(size=(40, k, d))
    jacobian[:5, -1] = 0.0  # a padded row
    load = rng.normal(size=(40, d))
    motions = [rng.normal(size=(40, d)) for _ in range(m)]
    motions[-1][5:10] = 0.3 * jacobian[5:10, 0]  # inside the rows' span: no friction direction of its own
    expected = np.empty_like(load)
    for i in range(40):
        span = np.column_stack([*jacobian[i][np.linalg.norm(jacobian[i], axis=1) > 0],
                                *(m[i] for m in motions)])
        basis = np.linalg.svd(span, full_matrices=False)[0][:, np.linalg.svd(span, compute_uv=False) > 1e-9]
        expected[i] = load[i] - basis @ (basis.T @ load[i])
    assert np.median(np.linalg.norm(expected, axis=1)) > 0.1  # something is left to compare
    np.testing.assert_allclose(unexplained.unexplained(jacobian, load, motions), expected, atol=1e-9)
    batched = unexplained.batched_unexplained([jacobian, jacobian[:, :1]], load, motions)
    np.testing.assert_allclose(batched[0], expected, atol=1e-9)
    np.testing.assert_allclose(batched[1], unexplained.unexplained(jacobian[:, :1], load, motions), atol=1e-12)


def test_a_batch_skips_the_padded_rows_and_answers_in_the_models_order():
    """A batch of models with different numbers of rows, in any order, gives each
    model what it gives alone: the models with most rows are put first, so the rows
    that only some have are taken out of their samples alone (``left_of``'s spans),
    and each model gets its own answer back; skipping the padded zero rows changes
    nothing, bit for bit."""
    rng = np.random.default_rng(12)
    load, motions = rng.normal(size=(30, 6)), [rng.normal(size=(30, 6)) for _ in range(2)]
    jacobians = [rng.normal(size=(30, k, 6)) for k in (1, 4, 2)]
    batched = unexplained.batched_unexplained(jacobians, load, motions)
    for jacobian, left in zip(jacobians, batched):
        np.testing.assert_allclose(left, unexplained.unexplained(jacobian, load, motions), atol=1e-12)
    vectors = np.zeros((6, 7, 90))
    for k, count in enumerate((4, 2, 1)):  # most rows first
        vectors[:, :count, 30 * k:30 * (k + 1)] = jacobians[(1, 2, 0)[k]].transpose(2, 1, 0)
    vectors[:, 4:] = np.concatenate([np.stack([load, *motions], axis=1).transpose(2, 1, 0)] * 3, axis=2)
    np.testing.assert_array_equal(unexplained.left_of(vectors.copy(), 4, [90, 60, 30, 30]),
                                  unexplained.left_of(vectors.copy(), 4))
