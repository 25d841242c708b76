"""The lesson page's grip formulas (grip.js) give the values of execute/grip.py at many points.

The page computes the grip window itself (the mu and grip-force sliders redraw it), so
its JavaScript must be the planner's formulas: the tangential force from the planned
path's acceleration (numpy.gradient's finite differences, uniform and uneven times), the
holding and turning forces, the force the planner commands for rigid and for slip, and
the verdict (lost, turns, locks) on either side of each threshold. grip.js runs alone in
headless Chromium on a blank page.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from browser import offline_page

from execute.grip import GripSettings, grip_profile, path_acceleration
from slipkit.viewer.lesson.page import asset

RTOL = 1e-12  # both sides are IEEE doubles in the same order of operations
EDGE = 1e-11  # how close to a threshold the verdict is asked for


def cases(count: int = 24):
    """Paths, times, mu and settings drawn at random (seeded), half with uniform times."""
    rng = np.random.default_rng(18)
    for k in range(count):
        n = int(rng.integers(3, 160))
        if k % 2:
            t = np.linspace(0.0, float(rng.uniform(0.5, 8.0)), n)
        else:
            t = np.cumsum(rng.uniform(0.005, 0.05, n))
        phase = rng.uniform(0, 2 * np.pi, 3)
        positions = 0.3 * np.sin(np.outer(t, rng.uniform(0.2, 3.0, 3)) + phase) + 0.002 * rng.normal(size=(n, 3))
        settings = GripSettings(load_force_N=float(rng.uniform(0, 30)), handle_mass_kg=float(rng.uniform(0, 2)),
                                handle_torque_Nm=float(rng.uniform(0, 1)), handle_radius_m=float(rng.uniform(0.005, 0.04)),
                                safety_factor=float(rng.uniform(1.0, 2.5)), min_force_N=float(rng.choice([0.0, 5.0, 20.0])))
        yield t, positions, float(rng.uniform(0.1, 1.4)), settings


GRIP_PAGE = "<!DOCTYPE html><html><body><script>{}</script></body></html>"


@pytest.fixture(scope="module")
def grip_page(tmp_path_factory):
    path = tmp_path_factory.mktemp("grip") / "grip.html"
    path.write_text(GRIP_PAGE.format(asset("grip.js")))
    with offline_page(400, 300) as (page, log):
        page.goto(f"file://{path}")
        yield page
        assert log.errors == [] and log.refused == []


EVALUATE = """([t, positions, mu, settings]) => {
  const ft = SlipkitGrip.tangentialForce(t, positions, settings);
  return {
    acceleration: SlipkitGrip.pathAcceleration(t, positions),
    turn: ft.map((f) => SlipkitGrip.turningForce(f, mu, settings)),
    hold: ft.map((f) => SlipkitGrip.holdingForce(f, mu)),
    rigid: ft.map((f) => SlipkitGrip.plannedForce("rigid", f, mu, settings, settings.min_force_N)),
    slip: ft.map((f) => SlipkitGrip.plannedForce("slip", f, mu, settings, settings.min_force_N)),
  };
}"""

SQUEEZED = """([t, positions, mu, settings, departureMm]) => {
  const ft = SlipkitGrip.tangentialForce(t, positions, settings);
  const squeeze = SlipkitGrip.squeezeForce(departureMm, settings);
  return ["rigid", "slip"].map((strategy) => ft.map((f) => SlipkitGrip.plannedForce(strategy, f, mu, settings,
    settings.min_force_N, squeeze)));
}"""


def test_grip_js_equals_execute_grip_at_many_points(grip_page):
    compared = 0
    for t, positions, mu, settings in cases():
        js = grip_page.evaluate(EVALUATE, [t.tolist(), positions.tolist(), mu, dataclasses.asdict(settings)])
        given = dataclasses.replace(settings, mu=mu)
        np.testing.assert_allclose(js["acceleration"], path_acceleration(t, positions), rtol=RTOL, atol=1e-12)
        for strategy in ("rigid", "slip"):
            profile = grip_profile(strategy, t, positions, None, given)
            np.testing.assert_allclose(js[strategy], profile.force_N, rtol=RTOL)
            np.testing.assert_allclose(js["turn"], profile.turn_limit_N, rtol=RTOL)
            if strategy == "slip":  # the planner's window test, from the page's numbers
                assert profile.window_ok == bool(np.all(np.asarray(js["slip"]) < np.asarray(js["turn"])))
        f_t = settings.load_force_N + settings.handle_mass_kg * path_acceleration(t, positions)
        np.testing.assert_allclose(js["hold"], f_t / (2 * mu), rtol=RTOL)
        compared += len(t)
    assert compared > 1000


def test_verdict_changes_exactly_at_the_holding_and_turning_forces(grip_page):
    for _, positions, mu, settings in list(cases(8)):
        f_t = float(settings.load_force_N + settings.handle_mass_kg * np.linalg.norm(positions[0]))
        hold = f_t / (2 * mu)
        turn = float(np.hypot(f_t, settings.handle_torque_Nm / settings.handle_radius_m) / (2 * mu))
        # Either side of each threshold by a few parts in 1e12 (JavaScript's Math.hypot and
        # numpy's hypot may round the last bit differently).
        forces = [hold * (1 - EDGE), hold * (1 + EDGE), turn * (1 - EDGE), turn * (1 + EDGE), 2 * turn, 0.0]
        verdicts = grip_page.evaluate(
            "([forces, ft, mu, s]) => forces.map((n) => SlipkitGrip.verdict(n, ft, mu, s))",
            [[float(f) for f in forces], f_t, mu, dataclasses.asdict(settings)])
        expected = ["lost", "turns", "turns", "locks", "locks", "lost" if hold > 0 else "turns"]
        if turn <= hold:  # no window at all (no torque): held means locked
            expected[1] = expected[2] = "locks"
        assert verdicts == expected, (hold, turn)


def test_the_squeeze_raises_the_planned_force_as_execute_grip_does(grip_page):
    """The arm's squeeze across the finger travel (``departure_m``, here the same at every sample,
    as the page knows only the largest): grip.js's floor s K d / 2 gives the planner's force, below,
    at and above the formula's."""
    raised = 0
    for k, (t, positions, mu, settings) in enumerate(cases(12)):
        given = dataclasses.replace(settings, mu=mu)
        plain = grip_profile("rigid", t, positions, None, given).force_N
        # departures whose squeeze lies below, across and above the rigid formula's range
        departure_m = (0.2, 1.0, 3.0)[k % 3] * 2 * float(np.median(plain)) / (settings.safety_factor
                                                                               * settings.arm_stiffness_N_m)
        js = grip_page.evaluate(SQUEEZED, [t.tolist(), positions.tolist(), mu, dataclasses.asdict(settings),
                                           1e3 * departure_m])
        for strategy, forces in zip(("rigid", "slip"), js):
            profile = grip_profile(strategy, t, positions, None, given, departure_m=np.full(len(t), departure_m))
            np.testing.assert_allclose(forces, profile.force_N, rtol=1e-12)
            raised += int(np.sum(profile.force_N > grip_profile(strategy, t, positions, None, given).force_N))
    assert raised > 100
