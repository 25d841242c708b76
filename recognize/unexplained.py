"""The part of a load that neither a constraint's reactions nor friction explains (paper §IV-A).

The evidence's force and moment residuals (:mod:`recognize.evidence`) take the
reaction as the least-squares projection of the load onto the span of the
constraint's rows, and friction as the projection of what is left onto the
model's allowed motions. Both are one modified Gram-Schmidt over the rows, then
the motions, of every sample together; several models' rows can share one batch
(:func:`batched_unexplained`), a model with fewer rows padded with zero rows that
span nothing and are skipped.
"""

from __future__ import annotations

import numpy as np

from slipkit.core.small_linalg import einsum

#: A constraint row (of order one) or a motion (m/s) shorter than this after the
#: ones before it are taken out spans nothing new: a padded zero row, a motion the
#: constraint forbids.
NEGLIGIBLE = 1e-9


def unexplained(jacobian, load, motions):
    """What of ``load`` neither the rows of ``jacobian`` (reactions) nor
    friction along each of ``motions`` within the allowed motions explains.

    ``jacobian`` ``(N, k, d)``, ``load`` ``(N, d)``, ``motions`` a list of
    ``(N, d)`` motion directions (each joint of the model has its own
    friction: the door's hinge, the slip between pads and handle).

    The reaction is the least-squares projection of the load onto the rows'
    span, friction the projection of what is left onto the motions' parts
    outside it: both at once by modified Gram-Schmidt over the rows, then
    the motions, of every sample together (the vectors as columns of one
    ``(d, columns, N)`` array, so that each step is a few operations on all
    samples: numpy's stacked products and solves of 5x5 matrices cost two to
    three times more). A row or motion left shorter than ``NEGLIGIBLE`` by the
    ones before it explains nothing.
    """
    n, k, d = jacobian.shape
    vectors = np.empty((d, k + 1 + len(motions), n))
    vectors[:, :k] = jacobian.transpose(2, 1, 0)
    vectors[:, k] = load.T
    for j, motion in enumerate(motions):
        vectors[:, k + 1 + j] = motion.T
    return left_of(vectors, k)


def left_of(vectors, k, spans=None):
    """``unexplained`` of ``vectors`` ``(d, columns, N)``: ``k`` constraint rows, then
    the load, then the motions, each a column (overwritten), ``(N, d)``.
    ``spans``: for each row ``i``, how many samples (the first ones) have it; the
    others hold zeros there and below (a model with fewer rows in a batch), which
    span nothing and are skipped. None: every sample has all ``k``."""
    for i in range(k):  # each row taken out of the later rows, the load and the motions
        block = vectors if spans is None else vectors[:, :, :spans[i]]
        direction = unit_columns(block[:, i])
        later = block[:, i + 1:]
        later -= direction[:, None] * einsum("dn,dcn->cn", direction, later)
    left = vectors[:, k]
    for i in range(k + 1, vectors.shape[1]):  # each motion's part left, out of the load and the later motions
        direction = unit_columns(vectors[:, i])
        left -= direction * einsum("dn,dn->n", direction, left)
        if i + 1 < vectors.shape[1]:
            later = vectors[:, i + 1:]
            later -= direction[:, None] * einsum("dn,dcn->cn", direction, later)
    return np.ascontiguousarray(left.T)


def unit_columns(vectors):
    """``(d, N)`` columns scaled to unit length; zero where shorter than ``NEGLIGIBLE``."""
    size = np.sqrt(einsum("dn,dn->n", vectors, vectors))
    return vectors * np.where(size > NEGLIGIBLE, 1.0 / np.maximum(size, 1e-300), 0.0)


def most_rows_first(rows: dict) -> list:
    """The keys of ``rows`` (key: a model's number of constraint rows), most rows
    first (ties in their order), so that in a batch the samples of the models that
    have a row are the first ones (:func:`row_spans`)."""
    return sorted(rows, key=lambda key: -rows[key])


def row_spans(rows: list, n: int) -> list:
    """``left_of``'s spans of a batch of models with ``rows`` rows each (most
    first), ``n`` samples each: for row ``i``, ``n`` times the models that have it."""
    return [n * sum(1 for count in rows if count > i) for i in range(rows[0])]


def batched_unexplained(jacobians: list, load, motions) -> list:
    """``unexplained`` of one load and motions against each of several models'
    ``jacobians`` ``(N, k_i, d)``, in one batch: a model with fewer constraint rows
    gets zero rows, which span nothing."""
    order = most_rows_first({k: jacobian.shape[1] for k, jacobian in enumerate(jacobians)})
    rows = jacobians[order[0]].shape[1]
    n, d = load.shape
    repeat = len(jacobians)
    vectors = np.zeros((d, rows + 1 + len(motions), repeat, n))
    for k, model in enumerate(order):
        vectors[:, :jacobians[model].shape[1], k] = jacobians[model].transpose(2, 1, 0)
    for j, vector in enumerate([load, *motions]):
        vectors[:, rows + j] = vector.T[:, None]
    spans = row_spans([jacobians[model].shape[1] for model in order], n)
    left = left_of(vectors.reshape(d, rows + 1 + len(motions), repeat * n), rows, spans).reshape(repeat, n, d)
    return [left[order.index(model)] for model in range(repeat)]
