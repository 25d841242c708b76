"""The environment a trajectory was planned against, drawn in meshcat.

The obstacles of ``execute.environment`` (door leaf and frame, crank and
machine, drawer front, body and cabinet, surface) as translucent grey boxes,
read from the trajectory (``metrics.environment.obstacles``: box size, whether
it moves, its pose at the first sample): the fixed ones in a copy's fixed task
node, the moving ones at their start pose in the node that
:meth:`slipkit.viewer.scene.SceneConstraint.motion` moves with the handle. Nothing
is drawn for a trajectory planned without an environment.
"""

from __future__ import annotations

import numpy as np

from slipkit.viewer import shapes

ENVIRONMENT_RGB = (0.45, 0.45, 0.5)
ENVIRONMENT_OPACITY = 0.08


def obstacles_of(trajectory: dict) -> list[dict]:
    """The obstacles ``trajectory`` was planned against (empty without an environment)."""
    planned = (trajectory.get("metrics") or {}).get("environment") or {}
    return [o for o in planned.get("obstacles") or []
            if np.shape(o.get("size_m")) == (3,) and np.shape(o.get("world_T_box_start")) == (4, 4)]


def draw_environment(fixed_node, moving_node, obstacles: list[dict]) -> None:
    """Each obstacle as a box: fixed ones under ``fixed_node``, moving ones (at their start
    pose) under ``moving_node``."""
    import meshcat.geometry as mg

    material = shapes.material(ENVIRONMENT_RGB, opacity=ENVIRONMENT_OPACITY)
    for index, obstacle in enumerate(obstacles):
        node = (moving_node if obstacle.get("moving") else fixed_node)[f"obstacle_{index}"]
        node.set_object(mg.Box([float(v) for v in obstacle["size_m"]]), material)
        node.set_transform(np.asarray(obstacle["world_T_box_start"], float))
