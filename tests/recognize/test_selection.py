"""Tests of recognize.selection: base choice, P(D|m), kinetic-friction probabilities."""

import numpy as np
import pytest
from scipy.stats import norm

from recognize import selection
from recognize.settings import Settings

SETTINGS = Settings()


def hand_friction(mu_k, sliding=True, mu=0.58, priors=(0.625, 1.0, 1.0)):
    """The paper's §IV-B by hand: normal densities (mean mu and 0, sigma mu/6), rigid 1.0, priors."""
    p_rigid, p_slip, p_free = priors
    score = {"rigid": p_rigid * 1.0 * len(mu_k),
             "slip": p_slip * norm.pdf(mu_k, loc=mu, scale=mu / 6).sum() * (1.0 if sliding else 0.0),
             "free": p_free * norm.pdf(mu_k, loc=0.0, scale=mu / 6).sum()}
    total = sum(score.values())
    return {m: s / total for m, s in score.items()}


@pytest.mark.parametrize("centre", [0.0, 0.1, 0.3, 0.58, 0.7])
def test_friction_probabilities_follow_the_paper(centre):
    rng = np.random.default_rng(0)
    mu_k = np.abs(rng.normal(centre, 0.05, 200))
    got = selection.friction_probabilities(mu_k, SETTINGS)
    expected = hand_friction(mu_k)
    assert set(got) == {"rigid", "slip", "free"}
    for m in expected:
        assert got[m] == pytest.approx(expected[m], rel=1e-12, abs=1e-300)
    assert sum(got.values()) == pytest.approx(1.0)


def test_friction_probabilities_pick_the_matching_curve():
    at_mu = selection.friction_probabilities(np.full(50, 0.58), SETTINGS)
    at_zero = selection.friction_probabilities(np.full(50, 0.0), SETTINGS)
    between = selection.friction_probabilities(np.full(50, 0.29), SETTINGS)  # 3 sigma from both curves
    assert max(at_mu, key=at_mu.get) == "slip"
    assert max(at_zero, key=at_zero.get) == "free"
    assert max(between, key=between.get) == "rigid"
    # At mu_k exactly: density 1 / (sigma sqrt(2 pi)) against rigid's 0.625, free ~ e^-18.
    sigma = 0.58 / 6
    slip_density = 1.0 / (sigma * np.sqrt(2 * np.pi))
    assert at_mu["slip"] / at_mu["rigid"] == pytest.approx(slip_density / 0.625, rel=1e-12)


def test_friction_probabilities_without_sliding_give_slip_nothing():
    mu_k = np.full(30, 0.58)
    got = selection.friction_probabilities(mu_k, SETTINGS, sliding=False)
    assert got["slip"] == 0.0
    expected = hand_friction(mu_k, sliding=False)
    assert got["rigid"] == pytest.approx(expected["rigid"]) and got["free"] == pytest.approx(expected["free"])


def test_friction_probabilities_use_the_settings():
    settings = Settings(mu_k=0.3, prior_rigid=0.2, prior_slip=2.0, prior_free=0.5)
    mu_k = np.linspace(0.0, 0.5, 40)
    got = selection.friction_probabilities(mu_k, settings)
    expected = hand_friction(mu_k, mu=0.3, priors=(0.2, 2.0, 0.5))
    for m in expected:
        assert got[m] == pytest.approx(expected[m], rel=1e-12)


def hand_residual(totals, sigmas):
    """eq. MS with the documented tie margin: 1 / (count beyond the least, less its margin, + 1)."""
    least = min(totals.values())
    likelihood = {m: 1.0 / (max(0.0, c - least - sigmas * np.sqrt(c + least)) + 1.0) for m, c in totals.items()}
    total = sum(likelihood.values())
    return {m: v / total for m, v in likelihood.items()}


def test_residual_probabilities_are_normalised_inverse_counts():
    totals = {"rigid": 9.0, "slip": 0.0, "free": 3.5}
    got = selection.residual_probabilities(totals, Settings(base_margin_sigmas=0.0))
    raw = np.array([1 / 10.0, 1 / 1.0, 1 / 4.5])  # with no margin: 1 / (count - least + 1), least = 0
    np.testing.assert_allclose([got["rigid"], got["slip"], got["free"]], raw / raw.sum(), rtol=1e-12)
    equal = selection.residual_probabilities({"rigid": 2.0, "slip": 2.0, "free": 2.0}, SETTINGS)
    assert all(p == pytest.approx(1 / 3) for p in equal.values())


@pytest.mark.parametrize("totals", [{"rigid": 40.0, "slip": 3.0, "free": 10.0},
                                    {"rigid": 5.0, "slip": 7.0, "free": 60.0},
                                    {"rigid": 12.0, "slip": 12.0, "free": 0.0}])
def test_residual_probabilities_with_the_tie_margin(totals):
    for sigmas in (0.0, 1.0, 2.0):
        got = selection.residual_probabilities(totals, Settings(base_margin_sigmas=sigmas))
        expected = hand_residual(totals, sigmas)
        for m in expected:
            assert got[m] == pytest.approx(expected[m], rel=1e-12)
    # Counts within the margin of the least tie: 5 vs 7 (2 < 2 sqrt(12)) are equal.
    if totals["rigid"] == 5.0:
        got = selection.residual_probabilities(totals, Settings(base_margin_sigmas=2.0))
        assert got["rigid"] == pytest.approx(got["slip"]) and got["free"] < got["slip"]


def test_excess_counts():
    settings = Settings(outlier_fraction=0.02)
    assert selection.excess(10, 100, settings) == pytest.approx(8.0)  # 2 % of 100 expected by chance
    assert selection.excess(1, 100, settings) == 0.0
    assert selection.excess(0, 0, settings) == 0.0
    assert selection.excess(30, 100, Settings(outlier_fraction=0.1)) == pytest.approx(20.0)


def test_turned_in_grasp():
    settings = Settings(base_margin_sigmas=2.0)

    def counts(rigid_p, rigid_q, slip_p, slip_q):
        return {"rigid": {"position": rigid_p, "orientation": rigid_q},
                "slip": {"position": slip_p, "orientation": slip_q}}

    assert selection.turned_in_grasp(counts(10, 30, 0, 2), settings)  # 40 - 2 > 2 sqrt(42)
    assert not selection.turned_in_grasp(counts(2, 3, 1, 1), settings)  # 5 - 2 < 2 sqrt(7)
    assert not selection.turned_in_grasp(counts(0, 0, 0, 0), settings)
    assert selection.turned_in_grasp(counts(0, 1, 0, 0), Settings(base_margin_sigmas=0.0))


def test_combine_is_the_normalised_product():
    residual = {"rigid": 0.2, "slip": 0.5, "free": 0.3}
    friction = {"rigid": 0.6, "slip": 0.3, "free": 0.1}
    got = selection.combine(residual, friction)
    raw = np.array([0.12, 0.15, 0.03])
    np.testing.assert_allclose([got["rigid"], got["slip"], got["free"]], raw / raw.sum(), rtol=1e-12)
    alone = selection.combine(residual, None)
    assert alone == residual and alone is not residual


def test_choose_interaction_ties_go_to_fewer_dof():
    assert selection.choose_interaction({"rigid": 1 / 3, "slip": 1 / 3, "free": 1 / 3}) == "rigid"
    assert selection.choose_interaction({"rigid": 0.2, "slip": 0.4, "free": 0.4}) == "slip"
    assert selection.choose_interaction({"rigid": 0.2, "slip": 0.3, "free": 0.5}) == "free"
    assert selection.choose_interaction({"rigid": 0.5 - 1e-12, "slip": 0.5, "free": 0.0}) == "rigid"
    assert selection.choose_interaction({"rigid": 0.49, "slip": 0.51, "free": 0.0}) == "slip"


def test_blurred_uniform_is_the_uniform_convolved_with_the_normal():
    """Against scipy's normal CDF, and the convolution integrated numerically."""
    for x, low, high, sigma in [(0.3, 0.0, 1.0, 0.1), (-0.5, 0.0, 1.0, 0.1), (5.0, 0.0, np.pi, 0.05),
                                (1e-3, 0.0, 0.04, 0.01), (40.0, 0.0, 1.0, 1.0)]:
        expected = (norm.cdf((high - x) / sigma) - norm.cdf((low - x) / sigma)) / (high - low)
        assert selection.blurred_uniform(x, low, high, sigma) == pytest.approx(expected, rel=1e-12, abs=1e-300)
        u = np.linspace(low, high, 200001)
        numeric = np.trapezoid(norm.pdf(x - u, scale=sigma), u) / (high - low)
        assert selection.blurred_uniform(x, low, high, sigma) == pytest.approx(numeric, rel=1e-6, abs=1e-12)
