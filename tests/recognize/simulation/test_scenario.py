"""Tests of recognize.simulation.scenario: what the random scenarios draw, the
checks that refuse a bad scenario with its key named, and the JSON round trip."""

import dataclasses
import json

import numpy as np
import pytest

from recognize.exceptions import RecognizeError
from recognize.simulation.scenario import Noise, Scenario, random_scenario, scenario_from_dict, scenario_to_dict


def test_nominal_scenarios_cover_realistic_constraints():
    rng = np.random.default_rng(1)
    doors = [random_scenario("axial", "slip", rng) for _ in range(200)]
    cranks = [s for s in doors if abs(s.swing_deg) == 360.0]
    swinging = [s for s in doors if abs(s.swing_deg) != 360.0]
    assert 10 < len(cranks) < 80
    assert all(0.2 <= s.radius_m <= 0.6 and 40 <= abs(s.swing_deg) <= 100 for s in swinging)
    assert all(30 <= s.slip_deg <= 90 for s in swinging)
    vertical = [abs(np.array(s.hinge_axis)[2]) / np.linalg.norm(s.hinge_axis) for s in doors]
    assert min(vertical) < 0.05 and max(vertical) > 0.99 and any(0.2 < v < 0.95 for v in vertical)
    drawers = [random_scenario("prismatic", "rigid", rng) for _ in range(50)]
    assert all(0.1 <= s.travel_m <= 0.4 for s in drawers)
    patches = [random_scenario("planar", "free", rng) for _ in range(50)]
    assert all(0.1 <= s.patch_m <= 0.3 for s in patches)


def test_bad_scenarios_are_refused_with_the_key_named():
    with pytest.raises(RecognizeError, match="base"):
        Scenario("hinge", "slip")
    with pytest.raises(RecognizeError, match="dropout_fraction"):
        Scenario("axial", "rigid", dropout_fraction=0.9)
    with pytest.raises(RecognizeError, match="tong_quaternion"):  # slip axis must be the hinge
        Scenario("axial", "slip", hinge_axis=(0, 1, 0), tong_quaternion=(0, 0, 0, 1))
    with pytest.raises(RecognizeError, match="interaction"):
        random_scenario("axial", "sliding", np.random.default_rng(0))


def test_a_scenario_survives_its_json_form():
    rng = np.random.default_rng(3)
    for base, interaction in (("axial", "slip"), ("prismatic", "rigid"), ("planar", "free")):
        scenario = random_scenario(base, interaction, rng, envelope=True, realistic=True)
        text = json.dumps(scenario_to_dict(scenario))
        again = scenario_from_dict(json.loads(text))
        assert again == scenario
        assert isinstance(again.noise, Noise) and again.noise == scenario.noise
    changed = dataclasses.replace(scenario, glitches=3)
    assert scenario_from_dict(scenario_to_dict(changed)) != scenario


def test_a_dictionary_with_an_unknown_key_is_refused_by_name():
    data = scenario_to_dict(Scenario("axial", "rigid"))
    data["swing_degrees"] = 90.0
    with pytest.raises(RecognizeError, match="unknown key 'swing_degrees'"):
        scenario_from_dict(data)
