"""The toaster lesson in headless Chromium, from file:// with the network refused.

One page (simulated toaster door, recognized, planned rigid and slip on the Panda, with
a rollout file written here) is opened once; the checks are what a student does with
it: the time slider moves the scene (pixels change, both arms drawn) and every plot's
cursor to where the time axis puts it; the grip slider's verdict changes at the
holding and turning forces that execute/grip.py gives for that instant and mu; the
rollout's verdict stands beside the slip plan's; no console error, no request.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from browser import offline_page

import slipkit
from execute.environment import EnvironmentSettings
from execute.grip import GripSettings, grip_profile, path_acceleration
from execute.settings import PlanSettings
from recognize.simulation.scenario import toaster_door_slip
from slipkit.viewer.lesson import read_rollout, write_lesson
from slipkit.viewer.lesson.plans import tool_path_world

EDGE = 1e-11   # either side of a threshold (relative)
ROLLOUT = {"strategy": "slip", "success": False, "reasons": ["the handle slid 4 mm out of the pads at t = 3.1 s"],
           "figures": {"handle_turn_deg": 64.2, "hand_turn_deg": 0.4, "slid_mm": 4.0}}


@pytest.fixture(scope="module")
def lesson(tmp_path_factory):
    folder = tmp_path_factory.mktemp("lesson")
    recording = slipkit.simulate(toaster_door_slip(), seed=0).to_recording()
    recognition = slipkit.recognize(recording)
    # the handle on a 15 cm pull bar: the slip hand turns by the friction cone's schedule clear of the
    # door leaf (at the default 5 cm no grasp starts it), so the slip panel has a plan and a grip profile
    settings = PlanSettings(environment_settings=EnvironmentSettings(handle_standoff_m=0.15))
    comparison = slipkit.compare(recognition.result, slipkit.load_arm("panda"), settings, strategies=("rigid", "slip"))
    trajectories = [t.to_dict() for t in comparison.trajectories.values()]
    rollout_path = folder / "rollout.json"
    rollout_path.write_text(json.dumps(ROLLOUT))
    path = folder / "toaster.lesson.html"
    size = write_lesson(str(path), recognition.result, trajectories, recognition=recognition, recording=recording,
                        rollouts=read_rollout(str(rollout_path)), grip=dataclasses.asdict(GripSettings()),
                        title="toaster lesson", comparison=comparison.summary())
    return {"path": path, "size": size, "trajectories": trajectories, "result": recognition.result.to_dict(),
            "comparison": comparison}


@pytest.fixture(scope="module")
def page(lesson):
    with offline_page() as (browser_page, log):
        browser_page.goto(f"file://{lesson['path']}")
        browser_page.wait_for_function("window.slipkitLesson && window.slipkitLesson.ready", timeout=180_000)
        yield browser_page
        assert log.errors == [], log.errors
        assert log.refused == [], log.refused


def slide(page, element_id: str, value: float) -> float:
    """Move a range input as a user does (value, then an input event); returns the value it took."""
    return page.evaluate("""([id, value]) => {
        const input = document.getElementById(id);
        input.value = value;
        input.dispatchEvent(new Event("input"));
        return parseFloat(input.value);
    }""", [element_id, value])


def scene_pixels(page) -> np.ndarray:
    import io

    from PIL import Image

    page.wait_for_timeout(400)  # a rendered frame after the change
    return np.asarray(Image.open(io.BytesIO(page.locator("#meshcat-pane").screenshot())).convert("RGB"), int)


def test_time_slider_moves_the_scene_and_every_cursor(page, lesson):
    clock = page.evaluate("JSON.parse(document.getElementById('slipkit-lesson').textContent).scene.clock")
    images, cursors = [], []
    for fraction in (0.0, 1.0):
        slide(page, "time", clock["start"] + fraction * (clock["end"] - clock["start"]))
        images.append(scene_pixels(page))
        cursors.append(page.evaluate("""() => [...document.querySelectorAll('figure.plot svg')].map((svg) => {
            const cursor = svg.querySelector('.cursor'), frame = svg.querySelector('.frame');
            return [+cursor.getAttribute('x1'), +frame.getAttribute('x'), +frame.getAttribute('width'),
                    svg.getAttribute('aria-label')];
        })"""))
    changed = np.abs(images[0] - images[1]).sum(axis=2) > 40
    assert changed.mean() > 0.01, "the arms, handle and tongs did not move"
    # Both arms are drawn (the second one's meshes are copies of the first's): white shells in each half.
    white = (images[1].min(axis=2) > 170) & (np.ptp(images[1], axis=2) < 30)
    half = white.shape[1] // 2
    # (the slip arm's half of this pull-bar scene is 0.9 % white shell at the end)
    assert white[:, :half].mean() > 0.005 and white[:, half:].mean() > 0.005
    # Every plot over time puts its cursor at the time's place on its axis; the histogram has none.
    timed = [(start, end) for start, end in zip(*cursors) if "histogram" not in start[3]]
    assert len(timed) >= 7
    for (x_start, left, width, title), (x_end, *_) in timed:
        assert x_start == pytest.approx(left, abs=0.2), title
        assert x_end == pytest.approx(left + width, abs=0.2), title


def test_grip_slider_verdict_changes_at_the_planners_thresholds(page, lesson):
    slip = next(t for t in lesson["trajectories"] if t["strategy"] == "slip")
    t = np.asarray(slip["t"], float)
    positions = tool_path_world(slip, "<slip plan>")
    settings = GripSettings(min_force_N=slip["limits"]["grip_force_N"]["min"])
    mu_planned = slip["metrics"]["grip_force_N"]["mu"]
    # The page's inputs reproduce the planner's own grip force.
    np.testing.assert_allclose(grip_profile("slip", t, positions, mu_planned, settings).force_N,
                               slip["grip_force_N"], rtol=1e-9)
    start = page.evaluate("slipkitLesson.plans.find((p) => p.strategy === 'slip').start")
    time = slide(page, "time", start + 0.43 * t[-1])
    mu = slide(page, "mu", 0.47)
    sample = int(page.get_attribute("#verdict-slip", "data-sample"))
    assert sample == np.searchsorted(t, time - start, side="right") - 1
    f_t = settings.load_force_N + settings.handle_mass_kg * path_acceleration(t, positions)[sample]
    hold = f_t / (2 * mu)
    turn = grip_profile("slip", t, positions, None, dataclasses.replace(settings, mu=mu)).turn_limit_N[sample]
    assert hold < turn
    seen = []
    for force in (hold * (1 - EDGE), hold * (1 + EDGE), turn * (1 - EDGE), turn * (1 + EDGE)):
        slide(page, "force", force)
        seen.append(page.get_attribute("#verdict-slip", "data-verdict"))
    assert seen == ["lost", "turns", "turns", "locks"]
    assert "locks" in page.inner_text("#verdict-slip")
    # The card's planned grip is the planner's own number at that sample, planned at the plan's mu.
    assert (f"The plan squeezes {slip['grip_force_N'][sample]:.2f} N (planned at mu = {mu_planned:.2f}), so at this "
            "mu the handle") in page.inner_text("#verdict-slip")


def test_the_page_says_what_the_comparison_recommends(page, lesson):
    comparison = lesson["comparison"]
    said = page.inner_text("#recommendation")
    assert said.startswith(f"The comparison (slipkit compare) recommends {comparison.recommended}: {comparison.reason}.")
    assert comparison.placement_text() in said
    for trajectory in comparison.trajectories.values():   # each card, its plan's pace as the table has it
        if trajectory.feasible:
            assert f"It takes {trajectory.time_scale:.2f} times the demonstrated time." in page.inner_text(
                f"#verdict-{trajectory.strategy}")


def test_the_rollouts_verdict_stands_beside_the_slip_plans(page):
    card = page.inner_text("#verdict-slip")
    assert "Physics rollout (MuJoCo): failed" in card and ROLLOUT["reasons"][0] in card and "64.2" in card
    assert "Physics rollout" not in page.inner_text("#verdict-rigid")


def test_the_page_shows_the_decision_and_the_evidence(page, lesson):
    steps = page.inner_text("#steps")
    arc = lesson["result"]["evidence"]["base_tests"]["line_vs_arc"]
    assert "hinge" in steps and f"{arc['F_critical']:.3g}" in steps
    # The nine probabilities: three sets of three bars, their numbers the result's.
    values = page.eval_on_selector_all(".bar-value", "nodes => nodes.map((n) => n.textContent)")
    expected = [f"{lesson['result'][key][m]:.2f}" for key in ("probabilities_residual", "probabilities_friction",
                                                                 "probabilities") for m in ("rigid", "slip", "free")]
    assert values == expected
    titles = page.eval_on_selector_all("figure.plot svg", "nodes => nodes.map((n) => n.getAttribute('aria-label'))")
    assert any("position residual" in t for t in titles) and any("histogram" in t for t in titles)
    assert page.eval_on_selector_all("#legend li", "nodes => nodes.length") >= 10

