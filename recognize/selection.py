"""Hierarchical model selection (paper §IV): base first, then interaction.

1. Base: count, per base model, the samples whose position residual exceeds
   r_SE and whose force residual exceeds f_SE (reported; the choice is
   ``recognize.base_tests``'s).
2. Interaction: P(D|m) = 1 / (count of E_q > q_SE and E_n > n_SE + 1) for
   rigid, slip and free of the chosen base, normalised (eq. MS).
3. Kinetic friction: per sample weights of mu_k under half-normal curves
   (slip at mu_k, free at 0, sigma = mu_k/6) and a uniform curve (rigid),
   times the priors (slip = free = 1, rigid = 0.625), summed and normalised.
4. The final probabilities are the normalised product of 2 and 3.

Decisions where the paper is vague, as its authors would have it:

- The base is not chosen by these counts (they stay in the result's
  evidence): a count above one threshold fails on shallow arcs and on slow
  wobble; ``recognize.base_tests`` decides it by tests on the recording's own
  noise instead.
- Interaction counts are taken in excess of ``outlier_fraction`` of the
  samples, the exceedances a model may show by chance (tracker bursts,
  outliers); so a model that fits is not penalised for a few, and equal fits
  tie. Without it, the free model, which nothing but moments and friction can
  reject, would win every pose-only recording with a tracker glitch.
- Equal probabilities go to the interaction with fewer degrees of freedom
  (rigid, then slip, then free). This matters when evidence is missing: with
  pose alone nothing can reject the free model, so it must not win by
  default when a rigid or slip model explains the orientation as well.
- The friction curves are the normalised Gaussian densities; rigid's uniform
  curve is the constant 1.0 that the paper gives.
- Kinetic friction needs sliding. When the rigid model explains the pose
  as well as the slip model (not significantly more exceedances, see
  ``turned_in_grasp``), the handle did not turn in the grasp beyond the error level, so a friction-to-grip ratio near
  mu_k is a rigid grasp's internal force, not slip: slip's friction weight
  is then zero. (A rigid grasp "can register internal forces that are
  indistinguishable from friction", the paper says; the pose tells them apart.)
"""

from __future__ import annotations

import math

import numpy as np

from recognize.models import INTERACTIONS


def excess(count: int, samples: int, settings) -> float:
    """Exceedances beyond those expected by chance in ``samples`` samples."""
    return max(0.0, count - settings.outlier_fraction * samples)


def turned_in_grasp(counts: dict[str, dict], settings) -> bool:
    """Whether the pose shows the handle turning in the grasp: the rigid model
    misses significantly more poses than the slip model (raw exceedances of
    position and orientation, the base's margin test)."""
    rigid = counts["rigid"]["position"] + counts["rigid"]["orientation"]
    slip = counts["slip"]["position"] + counts["slip"]["orientation"]
    return rigid - slip > settings.base_margin_sigmas * np.sqrt(rigid + slip)


def residual_probabilities(totals: dict[str, float], settings) -> dict[str, float]:
    """P(m|D) from excess counts (eq. MS), equal priors.

    Each count is first reduced by the margin within which it does not differ
    significantly from the smallest (as for the base): a model is penalised
    for what it fails to explain beyond chance, and equal fits tie.
    """
    least = min(totals.values())
    significant = {m: max(0.0, totals[m] - least - settings.base_margin_sigmas * np.sqrt(totals[m] + least))
                   for m in INTERACTIONS}
    likelihood = {m: 1.0 / (significant[m] + 1.0) for m in INTERACTIONS}
    total = sum(likelihood.values())
    return {m: likelihood[m] / total for m in INTERACTIONS}


def _gaussian_density(x, mean, sigma):
    return np.exp(-0.5 * ((x - mean) / sigma) ** 2) / (sigma * np.sqrt(2.0 * np.pi))


def friction_probabilities(mu_k: np.ndarray, settings, sliding: bool = True) -> dict[str, float]:
    """P(m | mu_k) from the per-sample friction-to-grip ratios (paper §IV-B).

    ``sliding`` False: the pose shows no turning in the grasp, so no kinetic
    friction can have acted and slip gets no weight from friction.
    """
    sigma = settings.mu_k_sigma
    score = {
        "slip": _gaussian_density(mu_k, settings.mu_k, sigma).sum() * settings.prior_slip * sliding,
        "free": _gaussian_density(mu_k, 0.0, sigma).sum() * settings.prior_free,
        "rigid": float(len(mu_k)) * settings.prior_rigid,
    }
    total = sum(score.values())
    return {m: float(score[m] / total) for m in INTERACTIONS}


def still_probabilities(turn_rad: float, level_rad: float) -> dict[str, float]:
    """P(m | how far the tongs turn) on a drawer or a plane, whose handle does
    not turn: a rigid grasp keeps the tongs' orientation, so their turn
    ``turn_rad`` is uniform up to twice the orientation error level
    ``level_rad`` (drift and noise); a slipping or free grasp lets them turn
    any amount up to half a turn. Each uniform is blurred by a quarter of the
    level. Equal priors; the likelihoods are normalised."""
    sigma = 0.25 * level_rad
    likelihood = {"rigid": blurred_uniform(turn_rad, 0.0, 2.0 * level_rad, sigma),
                  "slip": blurred_uniform(turn_rad, 0.0, np.pi, sigma),
                  "free": blurred_uniform(turn_rad, 0.0, np.pi, sigma)}
    total = sum(likelihood.values())
    return {m: likelihood[m] / total for m in INTERACTIONS}


def blurred_uniform(x: float, low: float, high: float, sigma: float) -> float:
    """Density at ``x`` of a uniform on [low, high] convolved with N(0, sigma)
    (the normal density itself for an empty range)."""
    if high - low < 1e-12:
        return float(np.exp(-0.5 * ((x - low) / sigma) ** 2) / (sigma * np.sqrt(2.0 * np.pi)))
    return float((_normal_cdf((high - x) / sigma) - _normal_cdf((low - x) / sigma)) / (high - low))


def _normal_cdf(z: float) -> float:
    """The standard normal CDF (``scipy.special.ndtr``) by the complementary error
    function, which keeps its digits in the far tails; ``math`` spares every
    process the import of ``scipy.special``."""
    return 0.5 * math.erfc(-z / math.sqrt(2.0))


def combine(residual: dict[str, float], friction: dict[str, float] | None) -> dict[str, float]:
    """Normalised product of two probability sets (the second may be absent)."""
    if friction is None:
        return dict(residual)
    product = {m: residual[m] * friction[m] for m in INTERACTIONS}
    total = sum(product.values())
    return {m: product[m] / total for m in INTERACTIONS}


def choose_interaction(probabilities: dict[str, float]) -> str:
    """Most probable interaction; near-equal ones go to the fewer DoF."""
    best = max(probabilities.values())
    return next(m for m in INTERACTIONS if probabilities[m] >= best * (1.0 - 1e-9))
