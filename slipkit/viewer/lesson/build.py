"""Everything the lesson page shows, gathered into one JSON-ready dict, and the page written.

Inputs are read as dicts (result: contract §3 and extras; trajectories:
contract §4 and extras) and checked like ``slipkit view``'s; the recognition
(per-sample evidence) and the recording (the tongs' path and times) are
optional: without them the page says what it cannot show.
"""

from __future__ import annotations

from slipkit.core.result import as_result
from slipkit.core.validation import check_trajectory
from slipkit.viewer import compose, environment_view, scene
from slipkit.viewer.lesson import evidence, page, plans, scene_tracks, steps
from slipkit.viewer.sources import Sources

#: The colours of the scene, named for the legend (``#RRGGBB``, what they show).
LEGEND_ENTRIES = (
    (scene.CONSTRAINT_RGB, "the recognized constraint: hinge axis and arc, rail, or plane patch"),
    (scene.SLIP_RGB, "the slip axis: the handle turns about it, in the fingers"),
    (scene.HANDLE_RGB, "the handle, moving on its constraint"),
    (scene.PANEL_RGB, "the door leaf or drawer front that carries the handle"),
    (scene.DEMO_RGB, "the person's tong path (engaged part)"),
    (scene.APPROACH_RGB, "approach and release, left out of the fit"),
    (scene_tracks.TONG_RGB, "the person's tongs now (pads yellow)"),
    ((0.9, 0.1, 0.1), "tong frames along the path: x red, y green, z blue"),
    ((0.1, 0.3, 0.95), "robot's grasp-point path: blue no grip, red the most grip"),
    ((0.9, 0.1, 0.1), "gauge: the grip force now (bar full at the largest plan's grip)"),
    (environment_view.ENVIRONMENT_RGB, "translucent boxes: what the plan keeps clear of (door frame, cabinet)"),
    (compose.MOUNT_RGB, "the arm's mount"),
    (compose.FLOOR_RGB, "the floor, with a grid of 0.5 m squares"),
)


def hex_color(rgb) -> str:
    return "#" + "".join(f"{int(round(255 * c)):02x}" for c in rgb)


def lesson_data(result: dict, trajectories: list[dict], *, recognition=None, recording=None,
                rollouts: list[dict] | None = None, grip: dict | None = None, title: str = "slipkit lesson",
                sources: Sources | None = None, comparison: dict | None = None) -> dict:
    """What the page holds (see :mod:`slipkit.viewer.lesson`).

    Args:
        result: the recognition result (a ``Result`` or its dictionary); trajectories: plans to
            compare (rigid, slip), as dictionaries.
        recognition: the ``recognize.recognizer.Recognition`` behind ``result`` (per-sample evidence), or None.
        recording: the ``recognize.Recording`` it came from (tong path and times), or None.
        rollouts: :func:`slipkit.viewer.lesson.rollout.read_rollout`'s list, or None.
        grip: the planner's grip settings (``execute.grip.GripSettings`` as a dict), or None
            (then the page draws no grip window).
        sources: names for messages (default: ``result`` and ``<rigid plan>`` by strategy).
        comparison: what the comparison that made ``trajectories`` says
            (``execute.compare.Comparison.summary()``: ``recommended``, ``reason``,
            ``placement``, text), or None (then the page recommends nothing).
    """
    from slipkit.viewer.show import demonstration_of

    sources = sources or Sources()
    result_source = sources.result
    sources = Sources(result_source, sources.trajectories
                      or [f"<{t.get('strategy', 'plan')} plan>" for t in trajectories])
    result = as_result(result, result_source).to_dict()  # checked; read as the JSON the contract names
    for trajectory, source in zip(trajectories, sources.trajectories):
        check_trajectory(trajectory, source)
    demonstration = None if recording is None else demonstration_of(recording)
    start = plans.plan_start_time(result)
    robot = trajectories[0].get("robot", "arm")
    return {
        "title": title,
        "summary": {"base": result["base"], "interaction": result.get("interaction"), "robot": robot,
                    "source": result_source, "strategies": [t["strategy"] for t in trajectories]},
        "scene": scene_tracks.scene_data(result, trajectories, sources, demonstration, start),
        "legend": [[hex_color(rgb), text] for rgb, text in LEGEND_ENTRIES],
        "evidence": evidence.evidence_data(result, recognition, None if recording is None else recording.t),
        "steps": steps.decision_steps(result),
        "plans": [plans.plan_data(t, s, start, grip) for t, s in zip(trajectories, sources.trajectories)],
        "grip": plans.grip_settings(grip),
        "rollouts": rollouts,
        "comparison": None if comparison is None else {key: comparison.get(key)
                                                       for key in ("recommended", "reason", "placement")},
    }


def write_lesson(path: str, result: dict, trajectories: list[dict], **options) -> int:
    """Write the lesson page to ``path`` (whole or not at all); returns its size in bytes.

    ``options`` are :func:`lesson_data`'s keyword arguments.
    """
    text = page.lesson_page(lesson_data(result, trajectories, **options))
    page.write_page(path, text)
    return len(text.encode("utf-8"))
