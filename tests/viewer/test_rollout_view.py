"""slipkit.viewer.rollout_view: a rollout's simulated handle and hand animated over its plan."""

from __future__ import annotations

import json

import meshcat.animation
import numpy as np
import pytest

from slipkit.core.errors import SlipkitError
from slipkit.viewer.recorder import recording_visualizer
from slipkit.viewer.rollout_view import draw_rollout, frame_samples, rollout_poses


def _rollout(n: int = 11) -> dict:
    """A rollout whose handle moves 1 cm along x per 0.1 s and whose hand stays behind it."""
    t = np.linspace(0.0, 1.0, n)
    handle = np.repeat(np.eye(4)[None], n, axis=0)
    handle[:, 0, 3] = 0.1 * t
    grasp = handle.copy()
    grasp[:, 2, 3] = -0.01
    return {"strategy": "slip", "series": {"t": t.tolist(), "handle_T": handle.tolist(), "grasp_T": grasp.tolist()}}


def test_each_frame_shows_the_nearest_recorded_sample():
    t = np.array([0.0, 0.1, 0.2, 0.3])
    assert frame_samples(t, np.array([0.0, 0.04, 0.06, 0.26, 0.5])).tolist() == [0, 0, 1, 3, 3]


def test_the_simulated_handle_and_hand_move_in_the_animation():
    vis = recording_visualizer()
    animation = meshcat.animation.Animation(default_framerate=30)
    frames = np.arange(31) / 30.0
    draw_rollout(vis["copy"]["rollout"], animation, _rollout(), frames)
    clips = {path.lower(): clip for path, clip in animation.clips.items()}
    handle = next(clip for path, clip in clips.items() if str(path).endswith("rollout/handle"))
    hand = next(clip for path, clip in clips.items() if str(path).endswith("rollout/hand"))
    positions = np.array(handle.tracks["position"].values)
    assert len(positions) == len(frames)
    expected = 0.1 * np.round(frames * 10) / 10          # the nearest 0.1 s sample
    assert np.allclose(positions[:, 0], expected, atol=1e-9)
    assert np.allclose(np.array(hand.tracks["position"].values)[:, 2], -0.01)


def test_a_file_without_the_series_is_a_one_line_error():
    with pytest.raises(SlipkitError, match="key 'series'"):
        rollout_poses({"success": True}, "r.json")


def test_view_draws_a_rollout_file_into_the_page(toaster, tmp_path):
    from slipkit.cli import main

    files = {}
    for key in ("result", "slip"):
        files[key] = tmp_path / f"{key}.json"
        files[key].write_text(json.dumps(toaster[key]))
    rollout = _rollout()
    (tmp_path / "rollout.json").write_text(json.dumps(rollout))
    page = tmp_path / "page.html"
    assert main(["view", str(files["result"]), str(files["slip"]), "--rollout", str(tmp_path / "rollout.json"),
                 "--html", str(page)]) == 0
    without = tmp_path / "without.html"
    assert main(["view", str(files["result"]), str(files["slip"]), "--html", str(without)]) == 0
    assert page.stat().st_size > without.stat().st_size       # the simulated handle, hand and path
    (tmp_path / "rigid.json").write_text(json.dumps({**rollout, "strategy": "rigid"}))
    assert main(["view", str(files["result"]), str(files["slip"]), "--rollout", str(tmp_path / "rigid.json"),
                 "--html", str(without)]) == 2                 # no rigid plan to draw it over
