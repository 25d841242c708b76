"""The environment a trajectory was planned against, drawn in meshcat.

The obstacles of :mod:`execute.environment` (door leaf and frame, crank and
machine, drawer front, body and cabinet, surface) as translucent grey boxes:
the fixed ones in a copy's fixed task node, the moving ones at their start
pose in the node that :meth:`slipkit.viewer.scene.Constraint.motion` moves
with the handle. Drawn when the trajectory says it was planned with an
environment (``metrics.environment``), with the sizes it was planned with,
from the result's demonstration (``execute.task.task_from_result``).
"""

from __future__ import annotations

import dataclasses

from slipkit.viewer import shapes

ENVIRONMENT_RGB = (0.45, 0.45, 0.5)
ENVIRONMENT_OPACITY = 0.3


def environment_of(result: dict, trajectory: dict):
    """The :class:`execute.environment.Environment` ``trajectory`` was planned against, or None."""
    from execute.environment import EnvironmentSettings, environment_for
    from execute.exceptions import ExecuteError
    from execute.task import task_from_result

    planned = (trajectory.get("metrics") or {}).get("environment")
    if not planned:
        return None
    fields = {f.name for f in dataclasses.fields(EnvironmentSettings)}
    settings = EnvironmentSettings(**{k: v for k, v in (planned.get("settings") or {}).items()
                                      if k in fields})
    try:
        task = task_from_result(result, 100.0)
    except ExecuteError:  # no demonstration to size it from
        return None
    return environment_for(task, result, settings)


def draw_environment(fixed_node, moving_node, environment) -> None:
    """Each obstacle as a box: fixed ones under ``fixed_node``, moving ones (at sample 0)
    under ``moving_node``."""
    import meshcat.geometry as mg

    material = shapes.material(ENVIRONMENT_RGB, opacity=ENVIRONMENT_OPACITY)
    for index, obstacle in enumerate(environment.obstacles):
        node = (moving_node if obstacle.moving else fixed_node)[f"obstacle_{index}"]
        node.set_object(mg.Box([float(v) for v in obstacle.size]), material)
        node.set_transform(obstacle.at(0))
