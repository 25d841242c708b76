"""The demonstration a recognition result replays, expressed on its constraint.

A result's ``demonstration`` (docs/architecture.md) is the engaged part of the
recording as coordinates along the recognized constraint
(:mod:`slipkit.core.constraints`): that is what the planner follows and the
view draws. The constraint's ``point_at(coordinate)`` turns it back into
grasp points in the world frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from slipkit.core.validation import check_demonstration, vector


def _listed(vector: ArrayLike) -> list[float]:
    return [float(x) for x in np.asarray(vector, dtype=float)]


@dataclass(frozen=True, eq=False)
class Demonstration:
    """The demonstrated motion on the constraint.

    ``t``: (N,) s, the recording's own time of each sample, strictly
    increasing (inside the result's ``engaged`` interval).
    ``coordinate``: (N,) angle in rad (axial: about the hinge axis from its
    ``zero_direction``) or travel in m (prismatic: along ``direction`` from
    ``origin``), or (N, 2) in-plane ``(u, v)`` in m on ``plane_axes`` (planar).
    ``coordinate_kind``: ``"angle_rad"``, ``"travel_m"``, ``"plane_m"``, or
    None where the result does not say.
    ``start_quaternion``: (4,) tong orientation ``world_q_tong`` ``[qx, qy, qz,
    qw]`` at the first sample, or None without orientation.
    ``extras``: any other keys of the JSON object, kept as read.
    """

    t: np.ndarray
    coordinate: np.ndarray
    coordinate_kind: str | None = None
    start_quaternion: np.ndarray | None = None
    extras: dict[str, Any] = field(default_factory=dict)

    @property
    def samples(self) -> int:
        return len(self.t)

    def to_dict(self) -> dict[str, Any]:
        """The ``demonstration`` JSON object (plain floats and lists)."""
        data: dict[str, Any] = {"t": _listed(self.t)}
        if self.coordinate_kind is not None:
            data["coordinate_kind"] = self.coordinate_kind
        data["coordinate"] = np.asarray(self.coordinate, dtype=float).tolist()
        if self.start_quaternion is not None:
            data["start_quaternion"] = _listed(self.start_quaternion)
        data.update(self.extras)
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any], base: str, source: str = "result") -> "Demonstration":
        """A result's ``demonstration`` object ``data`` for a ``base`` constraint,
        checked (:func:`~slipkit.core.validation.check_demonstration`: a
        :class:`~slipkit.core.errors.ValidationError` naming the key otherwise)."""
        t, coordinate = check_demonstration({"demonstration": data}, base, source)
        start = data.get("start_quaternion")
        if start is not None:
            start = vector(data, "start_quaternion", source, size=4, label="demonstration.start_quaternion")
        known = ("t", "coordinate_kind", "coordinate", "start_quaternion")
        return cls(t, coordinate, data.get("coordinate_kind"),
                   start,
                   {key: value for key, value in data.items() if key not in known})
