"""Where the camera looks from, so that the arms and the task fill the view.

meshcat 0.3.2's orbit camera always turns about the origin of the scene
(its viewer has no command to move the target), so the scene is shifted to
put the middle of what is shown at the origin (see
:mod:`slipkit.viewer.compose`) and only the camera's position is set here.
The camera sits in ``/Cameras/default/rotated``, a frame turned +90 deg about
x from the world (three.js is y-up): world ``(x, y, z)`` is ``(x, z, -y)`` there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from slipkit.core.rotations import perpendicular, unit

FOV_DEG = 50.0          # vertical field of view set on the camera
ASPECT = 16.0 / 9.0     # the window shape the framing is made for
FILL = 0.85             # fraction of the half-view the scene may take


@dataclass
class View:
    """A viewing direction: ``forward`` (camera to scene), ``right``, ``up`` (unit, world)."""

    forward: np.ndarray
    right: np.ndarray
    up: np.ndarray


def three_quarter_view(world_up, reach_direction) -> View:
    """From the side of the arm, a little in front of it, looking down at ~30 deg.

    ``reach_direction``: from the arm's base towards the task (any length);
    the camera then sees the arm from its side with the task in front of it.
    """
    up = unit(world_up)
    reach = np.asarray(reach_direction, float) - (np.asarray(reach_direction, float) @ up) * up
    reach = unit(reach) if np.linalg.norm(reach) > 1e-6 else perpendicular(up)
    side = np.cross(up, reach)
    towards_camera = unit(0.85 * side + 0.2 * reach + 0.55 * up)
    forward = -towards_camera
    right = unit(np.cross(forward, up))
    return View(forward, right, np.cross(right, forward))


def fitting_distance(points: np.ndarray, view: View, fov_deg: float = FOV_DEG,
                     aspect: float = ASPECT, fill: float = FILL) -> float:
    """Distance from the origin along ``-forward`` at which every point is in view.

    For a point ``p`` the camera at ``-d forward`` sees it at depth
    ``p.forward + d``; it is inside the (``fill``-shrunk) frustum when
    ``|p.right| <= fill tan(h/2) depth`` and ``|p.up| <= fill tan(v/2) depth``.
    The smallest such ``d`` is a maximum of closed forms.
    """
    tan_v = fill * np.tan(np.radians(fov_deg) / 2.0)
    tan_h = aspect * tan_v
    depth_offset = points @ view.forward
    needed = np.concatenate([np.abs(points @ view.right) / tan_h - depth_offset,
                             np.abs(points @ view.up) / tan_v - depth_offset])
    return float(max(needed.max(), 0.5))


def set_camera(vis, position_world: np.ndarray, fov_deg: float = FOV_DEG) -> None:
    """Put meshcat's default camera at ``position_world`` (relative to the orbit centre)."""
    x, y, z = (float(c) for c in position_world)
    camera = vis["/Cameras/default/rotated/<object>"]
    camera.set_property("position", [x, z, -y])
    camera.set_property("fov", float(fov_deg))
