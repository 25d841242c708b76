"""The recognition result, typed: contract §3 plus the extras of docs/architecture.md.

A :class:`Result` is what ``recognize`` returns (as ``Recognition.result``)
and what ``plan``, ``compare``, ``view`` and ``export_html`` take. Its JSON
form is today's result dictionary: :meth:`Result.to_dict` gives it back byte
for byte (after ``json.dumps``) for every result slipkit writes, and
:meth:`Result.from_dict` reads one, checked, including one with only the
contract's keys. Everything is in the recording's world frame, SI units (m,
rad), quaternions ``[qx, qy, qz, qw]``.
"""

from __future__ import annotations

import copy
import math
import numbers
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from slipkit.core.constraints import CONSTRAINTS, Hinge, Plane, Rail
from slipkit.core.demonstration import Demonstration
from slipkit.core.errors import ValidationError
from slipkit.core.validation import check_result

#: Keys of the result object in the order slipkit writes them; keys not
#: named here come after, in their own order.
KEY_ORDER = ("base", "interaction", "parameters", "engaged", "confidence", "probabilities",
             "probabilities_residual", "probabilities_friction", "evidence", "friction", "fits",
             "demonstration", "up", "settings")

#: The keys that :class:`Result` holds as typed fields.
_TYPED = ("base", "interaction", "parameters", "probabilities", "demonstration", "up")


def checked_up(value: Any, source: str = "result", key: str | None = "up") -> np.ndarray:
    """``value`` as the world's up in the recording's frame: a (3,) float array of
    3 finite numbers, not all zero, any length (kept as given; the planner uses its
    direction). Else a :class:`~slipkit.core.errors.ValidationError` naming the
    result's ``key`` in ``source``, or, with ``key`` None, ``source`` itself (a flag
    such as ``--up``)."""
    where = f"{source}: key '{key}'" if key else source
    listed = value.tolist() if isinstance(value, np.ndarray) else value
    if not (isinstance(listed, (list, tuple)) and len(listed) == 3
            and all(not isinstance(v, bool) and isinstance(v, numbers.Real) and math.isfinite(v) for v in listed)):
        raise ValidationError(f"{where}: expected 3 finite numbers (the world's up, e.g. [0, 0, 1]), "
                              f"got {value!r}", file=source if key else None, key=key or source)
    up = np.asarray(listed, dtype=float)
    if not np.linalg.norm(up) > 1e-9:
        raise ValidationError(f"{where}: is a zero vector (the world's up, e.g. [0, 0, 1])",
                              file=source if key else None, key=key or source)
    return up


def _copied(value: Any) -> Any:
    """A deep copy of a JSON-like tree (dicts, lists, tuples of plain values);
    ``copy.deepcopy`` for anything else. The extras are such trees, which
    ``deepcopy``'s bookkeeping copies several times slower."""
    if isinstance(value, dict):
        return {key: _copied(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_copied(item) for item in value]
    if isinstance(value, tuple):
        return tuple(_copied(item) for item in value)
    if value is None or isinstance(value, (str, int, float, bool)):
        return value
    return copy.deepcopy(value)


def _shared(value: dict[str, Any]) -> dict[str, Any]:
    """``value`` itself (:meth:`Result.json_object`: no copy)."""
    return value


@dataclass(frozen=True, eq=False)
class Result:
    """What recognition found in one recording.

    Fields:
        base: ``"axial"``, ``"prismatic"`` or ``"planar"``.
        interaction: ``"rigid"``, ``"slip"`` or ``"free"``; None for a
            recording without orientation.
        constraint: :class:`~slipkit.core.constraints.Hinge` (axial),
            :class:`~slipkit.core.constraints.Rail` (prismatic) or
            :class:`~slipkit.core.constraints.Plane` (planar): the recognized
            constraint, world frame (m).
        slip_axis: (3,) unit numpy array, world frame, fixed in the world
            (paper §III); set for slip (and kept wherever a result gives one).
        probabilities: ``{"rigid": p, "slip": p, "free": p}`` for the chosen
            base, or None (no interaction, or not given).
        demonstration: the motion the result replays
            (:class:`~slipkit.core.demonstration.Demonstration`), or None.
        parameters_extra: keys of ``parameters`` beyond the constraint's and
            ``slip_axis``, kept as read.
        extras: every other key of the result object, as read or as
            recognition made it (``engaged``, ``confidence``,
            ``probabilities_residual``, ``probabilities_friction``,
            ``evidence``, ``friction``, ``fits``, ``settings``, ...); the
            properties below read the usual ones.
        up: the world's up in the recording's frame ((3,) float array, not
            zero, any length), or None where the recording does not say
            (then the planner takes +z). Recognition fills it from a ROS
            bag's frame or ``slipkit recognize --up``; checked by
            :func:`checked_up`.
    """

    base: str
    interaction: str | None
    constraint: Hinge | Rail | Plane
    slip_axis: np.ndarray | None = None
    probabilities: dict[str, float] | None = None
    demonstration: Demonstration | None = None
    parameters_extra: dict[str, Any] = field(default_factory=dict)
    extras: dict[str, Any] = field(default_factory=dict)
    up: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.up is not None:
            object.__setattr__(self, "up", checked_up(self.up))

    @property
    def world_up(self) -> np.ndarray:
        """The world's up as a unit vector in the recording's frame: :attr:`up`
        normalised, else +z (a recording that does not say)."""
        if self.up is None:
            return np.array([0.0, 0.0, 1.0])
        up: np.ndarray = self.up / float(np.linalg.norm(self.up))
        return up

    @property
    def parameters(self) -> dict[str, Any]:
        """Contract §3's ``parameters`` object (plain floats and lists)."""
        return self._parameters(_copied)

    def _parameters(self, copied: Callable[[Any], Any]) -> dict[str, Any]:
        parameters = self.constraint.to_parameters()
        if self.slip_axis is not None:
            parameters["slip_axis"] = [float(x) for x in self.slip_axis]
        parameters.update(copied(self.parameters_extra))
        return parameters

    def _entry(self, key: str) -> dict[str, Any] | None:
        """``extras[key]`` when it is a JSON object, else None."""
        value = self.extras.get(key)
        return value if isinstance(value, dict) else None

    @property
    def engaged(self) -> dict[str, Any] | None:
        """``{"t_start": s, "t_end": s, "method": ...}``: the part of the recording fitted, or None."""
        return self._entry("engaged")

    @property
    def confidence(self) -> dict[str, Any] | None:
        """Runner-ups and margins (``recognize.confidence``), or None."""
        return self._entry("confidence")

    @property
    def evidence(self) -> dict[str, Any] | None:
        """What evidence decided (noise, error levels, counts, base tests, tracker), or None."""
        return self._entry("evidence")

    @property
    def friction(self) -> dict[str, Any] | None:
        """μ̂_k statistics and the median grip force (N), or None without pads."""
        return self._entry("friction")

    @property
    def settings(self) -> dict[str, Any] | None:
        """The recognition settings in force, or None."""
        return self._entry("settings")

    @property
    def mu_k(self) -> float | None:
        """The recognized kinetic friction coefficient (``friction.mu_k_median``)
        when it is a positive finite number, else None."""
        friction = self.friction
        value = friction.get("mu_k_median") if isinstance(friction, dict) else None
        if isinstance(value, (int, float)) and not isinstance(value, bool) and np.isfinite(value) and value > 0:
            return float(value)
        return None

    def to_dict(self) -> dict[str, Any]:
        """The result JSON object (contract §3 plus extras); a fresh dictionary."""
        return self._object(_copied)

    def json_object(self) -> dict[str, Any]:
        """The object of :meth:`to_dict`, key for key, whose nested extras are this
        result's own, not copies: for a result written out, or handed on, and then
        dropped (``recognize.corpus.batch``), where the deep copy would be most of
        the cost. Changing what it holds changes this result."""
        return self._object(_shared)

    def _object(self, copied: Callable[[Any], Any]) -> dict[str, Any]:
        values: dict[str, Any] = {"base": self.base, "interaction": self.interaction,
                                  "parameters": self._parameters(copied)}
        if self.probabilities is not None:
            values["probabilities"] = dict(self.probabilities)
        if self.demonstration is not None:
            values["demonstration"] = self.demonstration.to_dict()
        if self.up is not None:
            values["up"] = [float(x) for x in self.up]
        values.update(copied(self.extras))
        ordered = {key: values.pop(key) for key in KEY_ORDER if key in values}
        ordered.update(values)
        return ordered

    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "result") -> "Result":
        """A result from its JSON object, checked
        (:func:`~slipkit.core.validation.check_result`): a
        :class:`~slipkit.core.errors.ValidationError` whose ``key`` names the
        key at fault otherwise. Only contract §3's keys are needed; ``up`` may be absent or null."""
        check_result(data, source)
        base, parameters = data["base"], data["parameters"]
        constraint = CONSTRAINTS[base].from_parameters(parameters)
        known = set(constraint.to_parameters()) | {"slip_axis"}
        slip_axis = parameters.get("slip_axis")
        probabilities = data.get("probabilities")
        if probabilities is not None and not isinstance(probabilities, dict):
            raise ValidationError(f"{source}: key 'probabilities': expected an object", file=source,
                                  key="probabilities")
        return cls(base, data.get("interaction"), constraint,
                   None if slip_axis is None else np.asarray(slip_axis, dtype=float),
                   probabilities,
                   Demonstration.from_dict(data["demonstration"], base, source) if "demonstration" in data else None,
                   {key: value for key, value in parameters.items() if key not in known},
                   {key: value for key, value in data.items() if key not in _TYPED},
                   None if data.get("up") is None else checked_up(data["up"], source))


def as_result(result: Result | dict[str, Any], source: str = "result") -> Result:
    """``result`` itself if it is a :class:`Result`, else :meth:`Result.from_dict` of it."""
    return result if isinstance(result, Result) else Result.from_dict(result, source)
