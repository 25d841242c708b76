"""A rollout drawn over its plan: the simulated handle and hand, animated with the planned arm.

``slipkit view RESULT.json TRAJ.json --rollout ROLLOUT.json`` (a ``slipkit rollout -o``
file, whose ``series`` holds the simulated poses) adds, to the copy of the task
whose strategy the rollout tried: the handle as MuJoCo moved it (a translucent
green capsule; where it parts from the planned handle, the plan was not kept),
the hand's grasp frame as MuJoCo moved it (a small triad), and the path of the
simulated handle. They move in the scene's one animation, frame by frame at the
plan's times (the nearest recorded sample). The viewer reads the rollout as a
dict; it needs no MuJoCo.
"""

from __future__ import annotations

import numpy as np

from slipkit.viewer import shapes
from slipkit.viewer.exceptions import ViewerError

HANDLE_RGB, HANDLE_RADIUS_M, HANDLE_HALF_LENGTH_M = (0.1, 0.75, 0.25), 0.017, 0.06


def rollout_poses(rollout: dict, source: str = "rollout") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(t (M,), handle_T (M, 4, 4), grasp_T (M, 4, 4))`` of a rollout dict's ``series``."""
    series = rollout.get("series") if isinstance(rollout, dict) else None
    try:
        t = np.asarray(series["t"], float)
        handle_T, grasp_T = np.asarray(series["handle_T"], float), np.asarray(series["grasp_T"], float)
    except (TypeError, KeyError, ValueError):
        raise ViewerError(f"{source}: key 'series': expected the time series of slipkit rollout -o "
                          "(t, handle_T, grasp_T)", file=source, key="series") from None
    if t.ndim != 1 or len(t) < 2 or handle_T.shape != (len(t), 4, 4) or grasp_T.shape != (len(t), 4, 4):
        raise ViewerError(f"{source}: key 'series': t, handle_T and grasp_T do not match", file=source, key="series")
    return t, handle_T, grasp_T


def frame_samples(t: np.ndarray, frame_times: np.ndarray) -> np.ndarray:
    """For each animation frame time, the index of the nearest recorded sample."""
    index = np.clip(np.searchsorted(t, frame_times), 1, len(t) - 1)
    return np.where(frame_times - t[index - 1] < t[index] - frame_times, index - 1, index)


def draw_rollout(node, animation, rollout: dict, frame_times: np.ndarray, source: str = "rollout") -> None:
    """Draw ``rollout`` under ``node`` (world frame) and animate it at ``frame_times`` (s from the plan's start)."""
    t, handle_T, grasp_T = rollout_poses(rollout, source)
    shapes.set_cylinder(node["handle"]["capsule"], [-HANDLE_HALF_LENGTH_M, 0, 0], [HANDLE_HALF_LENGTH_M, 0, 0],
                        HANDLE_RADIUS_M, HANDLE_RGB, opacity=0.5)
    shapes.set_triad(node["hand"], np.eye(4), 0.05, 0.003)
    shapes.set_tube(node["path"], handle_T[:, :3, 3], 0.002, rgb=HANDLE_RGB)
    samples = frame_samples(t, np.asarray(frame_times, float))
    node["handle"].set_transform(handle_T[samples[0]])
    node["hand"].set_transform(grasp_T[samples[0]])
    for k, sample in enumerate(samples):
        with animation.at_frame(node, k) as frame:
            frame["handle"].set_transform(handle_T[sample])
            frame["hand"].set_transform(grasp_T[sample])
