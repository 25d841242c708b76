"""What the lesson page holds, checked without a browser.

The scene: each arm model's meshes once (the other arm copies them), and tracks that
put the tongs where the demonstration was at each instant of one clock. The evidence:
the recognizer's residuals and friction ratios in display units, a histogram that is a
density. The steps: the result's own numbers in the sentences. The plans: the hand's
turn, which for the hand-made rigid plan on the hinge is the door's 80 deg.
"""

from __future__ import annotations

import base64
import struct
import zlib

import numpy as np
import pytest
import umsgpack
import view_cases

import slipkit
from recognize.simulation.scenario import toaster_door_slip
from slipkit.core.vocabulary import DEFAULT_TONGS_JSON
from slipkit.viewer import arm_view, scene
from slipkit.viewer.lesson import evidence, plans, scene_tracks, steps
from slipkit.viewer.sources import Sources


def commands_of(packed: str) -> list[dict]:
    """The page's drawing commands back as dicts (the inverse of packed_commands)."""
    stream, commands, at = zlib.decompress(base64.b64decode(packed)), [], 0
    while at < len(stream):
        (length,) = struct.unpack_from("<I", stream, at)
        commands.append(umsgpack.unpackb(stream[at + 4:at + 4 + length]))
        at += 4 + length
    return commands


def track_values(track: dict) -> np.ndarray:
    values = np.frombuffer(base64.b64decode(track["values"]), "<f4").reshape(-1, track["width"])
    return values.reshape(-1, 4, 4).transpose(0, 2, 1) if track["kind"] == "transform" else values


@pytest.fixture(scope="module")
def toaster():
    recording = slipkit.simulate(toaster_door_slip(), seed=0).to_recording()
    return recording, slipkit.recognize(recording)


@pytest.fixture(scope="module")
def hand_made_scene():
    result = view_cases.toaster_result()
    trajectories = [view_cases.cached_trajectory("toaster", s) for s in ("rigid", "slip")]
    demonstration = scene.tong_path_from_result(result, scene.SceneConstraint.from_result(
        result, "r", arm_view.arm_path(trajectories[0], "a").tool_position_world[0]))
    demonstration.t = np.asarray(result["demonstration"]["t"], float) + 1.0  # the recording's clock starts earlier
    data = scene_tracks.scene_data(result, trajectories, Sources("r", ["a", "b"]), demonstration, plan_start=1.0)
    return result, trajectories, demonstration, data


def test_each_arm_models_meshes_are_in_the_page_once(hand_made_scene):
    _, trajectories, _, data = hand_made_scene
    meshes = [c for c in commands_of(data["commands"]) if c["type"] == "set_object"
              and "_meshfile" in str(c["object"].get("object", {}).get("type", ""))]
    _, visual_model = arm_view.load_model(trajectories[0]["urdf"])
    assert len(meshes) == visual_model.ngeoms > 5
    # The second arm gets each of them, copied from the first arm's node.
    assert len(data["mesh_copies"]) == visual_model.ngeoms
    assert {source for source, _ in data["mesh_copies"]} == {c["path"].rsplit("/<object>", 1)[0] for c in meshes}
    assert all(target.startswith("/meshcat/slipkit/1_slip/") for _, target in data["mesh_copies"])


def test_the_tongs_are_where_the_demonstration_was_at_every_instant(hand_made_scene):
    _, _, demonstration, data = hand_made_scene
    clock = scene_tracks.Clock(data["clock"]["start"], data["clock"]["fps"], data["clock"]["count"])
    assert clock.start == pytest.approx(1.0) and data["clock"]["end"] == pytest.approx(5.0, abs=1 / clock.fps)
    tongs = [t for t in data["tracks"] if t["path"].endswith("/tongs")]
    assert len(tongs) == 2  # one in each copy
    grasp = np.append(DEFAULT_TONGS_JSON["grasp_point"], 1.0)
    for k, time in enumerate(clock.times):
        nearest = np.argmin(np.abs(demonstration.t - time))
        np.testing.assert_allclose(track_values(tongs[0])[k] @ grasp, np.append(demonstration.positions[nearest], 1),
                                   atol=1e-5)


def test_every_track_has_one_value_per_instant_and_arms_hold_at_their_ends(hand_made_scene):
    _, trajectories, _, data = hand_made_scene
    count = data["clock"]["count"]
    assert all(len(track_values(t)) == count for t in data["tracks"])
    gauges = [track_values(t) for t in data["tracks"] if t["kind"] == "scale"]
    # The slip plan's gauge follows its grip force over time; the rigid one's is constant (8 N).
    slip_force = np.asarray(trajectories[1]["grip_force_N"])
    assert np.ptp(gauges[1][:, 1]) == pytest.approx(np.ptp(slip_force) / 10.0, rel=0.05)
    assert np.ptp(gauges[0][:, 1]) < 1e-6


def test_clock_and_nearest_rows():
    clock = scene_tracks.Clock.spanning(2.0, 602.0)
    assert clock.count <= scene_tracks.MAX_TICKS and clock.times[-1] == pytest.approx(602.0)
    assert scene_tracks.Clock.spanning(0.0, 5.0).fps == 30.0
    rng = np.random.default_rng(1)
    samples, at = np.sort(rng.uniform(0, 10, 50)), rng.uniform(-1, 11, 200)
    brute = np.argmin(np.abs(samples[None, :] - at[:, None]), axis=1)
    np.testing.assert_array_equal(scene_tracks.nearest_rows(samples, at), brute)


def test_evidence_is_the_recognizers_in_display_units(toaster):
    recording, recognition = toaster
    result = recognition.result.to_dict()
    data = evidence.evidence_data(result, recognition, recording.t)
    rows = evidence.thinned(len(recognition.t))
    np.testing.assert_allclose(data["residuals"]["series"]["axial/slip"]["orientation"],
                               np.degrees(np.abs(recognition.residuals["axial/slip"]["orientation"][rows])), rtol=1e-3)
    np.testing.assert_allclose(data["levels"]["position"]["value"],
                               1e3 * result["evidence"]["thresholds"]["position_m"])
    friction = data["friction"]
    widths = np.diff(friction["edges"])
    assert np.sum(np.asarray(friction["density"]) * widths) == pytest.approx(1.0, rel=1e-3)
    assert friction["median"] == pytest.approx(result["friction"]["mu_k_median"], rel=1e-9)
    assert data["engaged"][:2] == [result["engaged"]["t_start"], result["engaged"]["t_end"]]


def test_evidence_without_pads_or_without_a_recording_says_so(toaster):
    recording, recognition = toaster
    result = recognition.result.to_dict()
    assert "result file" in evidence.evidence_data(result)["missing"][0]
    no_pads = evidence.evidence_data(result, recognition, None)
    assert no_pads["friction"] is None and "no pad forces" in no_pads["missing"][0]


def test_steps_say_the_results_own_numbers_in_two_sentences_each(toaster):
    result = toaster[1].result.to_dict()
    base, interaction, confidence = steps.decision_steps(result)
    assert all(len(step["sentences"]) == 2 for step in (base, interaction, confidence))
    arc = result["evidence"]["base_tests"]["line_vs_arc"]
    text = " ".join(base["sentences"])
    assert "hinge" in text and f"F = {arc['F']:.3g}" in text and f"turns {arc['turn_deg']:.0f} deg" in text
    assert "an arc explains" in text and ["runner-up", "prismatic"] in base["numbers"]
    assert interaction["bars"]["combined"] == result["probabilities"]
    assert f"slip with P = {result['probabilities']['slip']:.2f}" in " ".join(interaction["sentences"])
    assert f"{result['friction']['mu_k_median']:.2f}" in " ".join(interaction["sentences"])
    margin = 10 ** result["confidence"]["interaction_margin"]
    assert f"{margin:.0f} times as probable" in " ".join(confidence["sentences"])


def test_steps_of_a_line_and_of_an_ambiguous_result():
    result = {"base": "prismatic", "interaction": "rigid", "probabilities": {"rigid": 0.6, "slip": 0.3, "free": 0.1},
              "evidence": {"base_tests": {"line_vs_arc": {"F": 2.0, "F_critical": 6.9, "sagitta_m": 0.001,
                                                          "slow_residual_m": 0.002, "turn_deg": 3.0, "score": -0.5}}},
              "confidence": {"ambiguous": True, "base_margin": 0.1, "base_runner_up": "axial",
                             "interaction_runner_up": None, "interaction_margin": None}}
    base, interaction, confidence = steps.decision_steps(result)
    assert "a line explains the path" in " ".join(base["sentences"])
    assert "the residuals decide alone" in " ".join(interaction["sentences"])
    assert "rigid with P = 0.60" in " ".join(interaction["sentences"])
    assert "Ambiguous" in " ".join(confidence["sentences"]) and steps.factor(0.1) == "1.3"


def test_the_rigid_hand_turns_with_the_door_and_the_slipping_one_does_not():
    for strategy, expected in (("rigid", 80.0), ("slip", 0.0)):
        t, turn = plans.hand_turn_deg(view_cases.cached_trajectory("toaster", strategy), strategy)
        assert turn[0] == 0.0 and turn[-1] == pytest.approx(expected, abs=1.0)  # the IK follows the door within 1 deg


def test_a_result_with_only_the_contracts_keys_still_makes_a_lesson():
    from slipkit.viewer.lesson import lesson_data

    result = {k: v for k, v in view_cases.toaster_result().items() if k in ("base", "interaction", "parameters",
                                                                             "probabilities", "demonstration")}
    trajectories = [view_cases.cached_trajectory("toaster", s) for s in ("rigid", "slip")]
    data = lesson_data(result, trajectories)
    assert data["grip"] is None and all(p["window_t"] is None for p in data["plans"])
    assert "does not record the base tests" in " ".join(data["steps"][0]["sentences"])
    assert data["steps"][2]["sentences"] == ["This result records no confidence."]
    assert data["evidence"]["residuals"] is None and data["scene"]["has_tongs"]
