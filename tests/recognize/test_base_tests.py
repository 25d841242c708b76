"""Tests of recognize.base_tests on constructed paths with known geometry: a
shallow arc under white noise is an arc, a wobbling line is a line, a line or an
arc in a plane is not planar, an area-covering path is."""

from __future__ import annotations

import numpy as np
import pytest

from recognize import base_tests, fitting
from recognize.settings import Settings

SETTINGS = Settings()


def _decide(r_smooth, r_raw, noise_raw_m):
    floor = max(noise_raw_m / 3, 1e-5)
    weights0 = np.ones(len(r_smooth))
    fits = {"prismatic": fitting.fit_line(r_smooth, weights0, floor, 10),
            "planar": fitting.fit_plane(r_smooth, weights0, floor, 10),
            "axial": fitting.fit_arc(r_smooth, weights0, floor, 10)}
    parts = {b: f[0] for b, f in fits.items()}
    weights = {b: f[1] for b, f in fits.items()}
    extent = float(np.linalg.norm(np.ptp(r_smooth, axis=0)))
    return base_tests.decide(r_smooth, r_raw, parts, weights, (noise_raw_m / 3, noise_raw_m), extent, SETTINGS)


def _arc(radius, turn_deg, n):
    theta = np.radians(turn_deg) * np.linspace(0, 1, n)
    return np.column_stack([radius * np.cos(theta), radius * np.sin(theta), np.zeros(n)])


def _slow(n, amplitude, rng):
    """Slow wobble: a few sinusoids of at most one cycle per second over 5 s."""
    tau = np.linspace(0, 5, n)[:, None]
    waves = sum(np.sin(2 * np.pi * rng.uniform(0.1, 1.0, 3) * tau + rng.uniform(0, 6.3, 3)) for _ in range(2))
    return amplitude * waves / np.sqrt(np.mean(waves**2, axis=0))


@pytest.mark.parametrize("seed", range(5))
def test_shallow_arc_under_noise_is_an_arc(seed):
    """The issue's hard case: a 0.25 m door opened 28 deg has a 7.4 mm sagitta,
    under 2.5 mm of white noise at 20 Hz for 3 s; every sample lies within the
    noise of the chord's line, yet the arc is statistically certain."""
    rng = np.random.default_rng(seed)
    radius, turn = 0.25, 28.0
    assert radius * (1 - np.cos(np.radians(turn / 2))) == pytest.approx(7.4e-3, abs=1e-4)
    r_raw = _arc(radius, turn, 60) + rng.normal(0, 2.5e-3, (60, 3))
    decision = _decide(r_raw, r_raw, 2.5e-3)
    assert decision.base == "axial"
    assert decision.statistics["line_vs_arc"]["F"] > decision.statistics["line_vs_arc"]["F_critical"]


@pytest.mark.parametrize("seed", range(5))
def test_a_wobbling_line_is_a_line(seed):
    """A 12 cm drawer pull with a 3 mm slow wobble off the line and 0.5 mm of
    white noise: the wobble bends the path by about its size, which an F-test
    against white noise alone would call an arc; the sagitta condition does not."""
    rng = np.random.default_rng(seed)
    n = 100
    line = np.column_stack([np.linspace(0, 0.12, n), np.zeros(n), np.zeros(n)])
    off = _slow(n, 3e-3 / np.sqrt(2), rng)
    off[:, 0] = 0.0
    r_raw = line + off + rng.normal(0, 0.5e-3, (n, 3))
    decision = _decide(r_raw, r_raw, 0.5e-3)
    assert decision.base == "prismatic"


def test_a_slightly_bent_rail_is_a_drawer():
    """46 cm on a rail of 5 m radius: significant curvature, 5 deg of turn."""
    rng = np.random.default_rng(1)
    r = _arc(5.0, np.degrees(0.46 / 5.0), 200) + rng.normal(0, 1e-3, (200, 3))
    decision = _decide(r, r, 1e-3)
    assert decision.statistics["line_vs_arc"]["F"] > decision.statistics["line_vs_arc"]["F_critical"]
    assert decision.base == "prismatic"
    assert decision.statistics["line_vs_arc"]["turn_deg"] == pytest.approx(5.3 * 0.96, abs=0.5)


@pytest.mark.parametrize("seed", range(3))
def test_a_door_arc_in_its_plane_is_not_planar(seed):
    """A door's arc with 2 mm of wobble in every direction, in-plane included."""
    rng = np.random.default_rng(seed)
    r = _arc(0.4, 80, 120) + _slow(120, 2e-3, rng) + rng.normal(0, 0.3e-3, (120, 3))
    decision = _decide(r, r, 0.3e-3)
    assert decision.base == "axial"
    planar = decision.statistics["path_vs_plane"]
    assert planar["width_m"] < planar["needed_m"]


@pytest.mark.parametrize("seed", range(3))
def test_a_figure_eight_uses_the_plane(seed):
    rng = np.random.default_rng(seed)
    a = np.linspace(0, 2 * np.pi, 150)
    r = np.column_stack([0.05 * np.sin(a), 0.03 * np.sin(2 * a), np.zeros(150)]) + _slow(150, 1e-3, rng)
    decision = _decide(r, r, 0.3e-3)
    assert decision.base == "planar"
    assert decision.margin > 0 and decision.runner_up in ("axial", "prismatic")


def test_margin_is_the_log_distance_from_the_deciding_threshold():
    rng = np.random.default_rng(0)
    r = _arc(0.4, 80, 120) + rng.normal(0, 0.3e-3, (120, 3))
    decision = _decide(r, r, 0.3e-3)
    scores = [decision.statistics["line_vs_arc"]["score"], decision.statistics["path_vs_plane"]["score"]]
    assert decision.margin == pytest.approx(min(abs(s) for s in scores))
    planar = decision.statistics["path_vs_plane"]
    assert planar["score"] == pytest.approx(np.log10(planar["width_m"] / planar["needed_m"]))


def _simulated(base, seed, **changes):
    import dataclasses

    from recognize import recognize, recording_from_columns
    from recognize.readers.tongs import geometry_from_dict
    from recognize.simulation.scenario import random_scenario
    from recognize.simulation.simulate import simulate

    scenario = dataclasses.replace(random_scenario(base, "rigid", np.random.default_rng(seed)), **changes)
    demo = simulate(scenario, seed=seed)
    return recognize(recording_from_columns(demo.columns, geometry_from_dict(demo.geometry, "simulated"))).result.to_dict()


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_rail_bent_six_degrees_is_a_drawer_by_its_radius(seed):
    """40 cm of travel bent 6 deg: a radius of 3.8 m, curved significantly, and no hinge."""
    result = _simulated("prismatic", seed, travel_m=0.4, rail_bend_deg=6.0, columns="position_only", rate_hz=10.0)
    arc = result["evidence"]["base_tests"]["line_vs_arc"]
    assert result["base"] == "prismatic"
    assert arc["F"] > arc["F_critical"]  # the bend is real ...
    assert arc["radius_m"] == pytest.approx(0.4 / np.radians(6.0), rel=0.25)
    assert arc["hinge_score"] < 0 and arc["deciding"] == "hinge"  # ... and no door's


@pytest.mark.parametrize("seed", [1, 2])
def test_a_marker_on_a_door_opened_twelve_degrees_turns_with_it(seed):
    """Pose only, the marker on the front (a camera's lag and scale): the door turns the
    marker, which the hand test sees where the sagitta alone is a few millimetres."""
    result = _simulated("axial", seed, swing_deg=12.0, radius_m=0.5, columns="pose_only", rate_hz=30.0,
                        grasp_point_m=(0.0, 0.0, 0.0), orientation_lag_s=0.05, orientation_scale=0.93)
    arc = result["evidence"]["base_tests"]["line_vs_arc"]
    assert (result["base"], result["interaction"]) == ("axial", "rigid")
    assert arc["hand_score"] > 0
    assert result["evidence"]["tracker"]["scale"] == pytest.approx(0.93, abs=0.05)


@pytest.mark.parametrize("n", [10, 57, 400])
def test_two_lines_rss_is_the_best_break_of_two_separate_line_fits(n):
    """Segment sums against fitting each side's line by its own SVD at every break."""
    rng = np.random.default_rng(n)
    travel = np.sort(rng.uniform(0.0, 0.4, n))
    r = np.column_stack([travel, 0.02 * np.maximum(travel - 0.15, 0.0), np.zeros(n)]) + rng.normal(scale=1e-3,
                                                                                               size=(n, 3))
    r = r @ np.linalg.qr(rng.normal(size=(3, 3)))[0] + [0.5, -0.2, 1.0]
    direction = np.linalg.svd(r - r.mean(axis=0))[2][0]
    order = np.argsort(r @ direction)

    def line_rss(points):
        return float(np.sum(np.linalg.svd(points - points.mean(axis=0), compute_uv=False)[1:] ** 2))

    breaks = np.unique(np.linspace(0.1 * n, 0.9 * n, 17).astype(int))
    expected = min(line_rss(r[order[:b]]) + line_rss(r[order[b:]]) for b in breaks)
    assert base_tests.two_lines_rss(r, direction) == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("d2", [1, 2, 7, 60, 1994, 40000])
@pytest.mark.parametrize("p", [0.5, 0.9, 0.99, 0.999])
def test_the_closed_form_f_quantile_is_scipys(d2, p):
    from scipy.special import fdtri
    from scipy.stats import f

    from recognize.base_tests import f_quantile_two

    x = f_quantile_two(d2, p)
    assert x == pytest.approx(float(fdtri(2, d2, p)), rel=1e-9)
    assert f.cdf(x, 2, d2) == pytest.approx(p, abs=1e-12)  # the CDF's own inverse
