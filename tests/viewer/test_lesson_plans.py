"""Each plan as the lesson page reads it (slipkit/viewer/lesson/plans.py) and its card shows it:
the planner's own grip force, where the arm's squeeze raises it above the window's formula too.
In headless Chromium, from file:// with the network refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
from browser import offline_page

import slipkit
from execute.grip import GripSettings, grip_profile
from execute.settings import PlanSettings
from slipkit.viewer.lesson import write_lesson
from slipkit.viewer.lesson.plans import plan_data, tool_path_world

#: An arm 30 times the default's stiffness (40 kN/m) pressing the held handle across the drawer's rail:
#: the planner's grip is then the squeeze (execute.grip: s K |e . y| / 2) at most samples.
STIFF_ARM_N_M = 1.2e6


def test_the_card_shows_the_planners_grip_where_the_arms_squeeze_raises_it(tmp_path, drawer_result):
    """A drawer planned rigid with a stiff arm: at the sample where the squeeze most exceeds the
    window's formula, the card shows the planner's force, not the formula's, and the page says why
    (no note that the grip settings differ)."""
    grip = GripSettings(arm_stiffness_N_m=STIFF_ARM_N_M)
    result = drawer_result()
    rigid = slipkit.plan(result, slipkit.load_arm("panda"), "rigid", PlanSettings(grip=grip)).to_dict()
    t = np.asarray(rigid["t"], float)
    formula = grip_profile("rigid", t, tool_path_world(rigid, "<rigid plan>"), rigid["metrics"]["grip_force_N"]["mu"],
                           dataclasses.replace(grip, min_force_N=rigid["limits"]["grip_force_N"]["min"])).force_N
    planned = np.asarray(rigid["grip_force_N"], float)
    sample = int(np.argmax(planned / formula))
    assert rigid["feasible"] and planned[sample] > 1.2 * formula[sample]     # the squeeze decides here
    # and a slip plan that no start holds (its base 5 m away): it plans no grip, and its card says so
    far = PlanSettings(grip=grip, world_T_base=pin.SE3(np.eye(3), np.array([5.0, 0.0, 0.0])))
    unheld = slipkit.plan(result, slipkit.load_arm("panda"), "slip", far).to_dict()
    assert not unheld["feasible"] and "grip_force_N" not in unheld["metrics"]
    path = tmp_path / "drawer.lesson.html"
    write_lesson(str(path), result, [rigid, unheld], grip=dataclasses.asdict(grip), title="stiff drawer")
    with offline_page() as (browser_page, log):
        browser_page.goto(f"file://{path}")
        start = browser_page.evaluate("slipkitLesson.plans[0].start")
        browser_page.evaluate("(time) => slipkitLesson.setTime(time)", start + t[sample])
        assert int(browser_page.get_attribute("#verdict-rigid", "data-sample")) == sample
        card = browser_page.inner_text("#verdict-rigid")
        assert f"The plan squeezes {planned[sample]:.2f} N" in card and f"{formula[sample]:.2f} N" not in card
        lead = browser_page.inner_text("#grip-lead")
        squeeze = grip.safety_factor * STIFF_ARM_N_M * rigid["metrics"]["grip_force_N"]["departure_max_mm"] / 1e3 / 2
        assert f"so its planner squeezes up to {squeeze:.1f} N, above the window's formula" in lead
        assert "differs from this window's formula" not in lead
        assert browser_page.query_selector("#recommendation") is None   # no comparison given
        unheld_card = browser_page.inner_text("#verdict-slip")
        assert "The plan commands no grip force. Infeasible: " in unheld_card and "out of reach" in unheld_card
        # The grip slider starts where a slip grip would hold the largest pull between the pads
        # (2 mu N >= f_t), not at the clock's start, where the pull is 0 and every card would say "lost".
        pulls = browser_page.evaluate("slipkitLesson.plans.find((p) => p.strategy === 'slip').ft")
        mu, force = (float(browser_page.input_value(f"#{name}")) for name in ("mu", "force"))
        assert max(pulls) > 0 and force >= max(pulls) / (2 * mu) * (1 - 1e-6)
    assert log.errors == [] and log.refused == []


def test_the_plan_data_carries_the_planners_force_at_every_sample(drawer_result):
    rigid = slipkit.plan(drawer_result(), slipkit.load_arm("panda"), "rigid").to_dict()
    data = plan_data(rigid, "<rigid plan>", 0.0, dataclasses.asdict(GripSettings()))
    assert data["window_force_N"] == rigid["grip_force_N"] and len(data["window_t"]) == len(rigid["t"])
    assert data["departure_max_mm"] == rigid["metrics"]["grip_force_N"]["departure_max_mm"]
    assert data["time_scale"] == rigid["time_scale"]
    assert plan_data(rigid, "<rigid plan>", 0.0, None)["window_force_N"] is None   # no window, no grip settings
