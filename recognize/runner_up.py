"""The result as the runner-up model would have it: what to plan when a
recognition is ambiguous and the user wants the other answer
(``slipkit plan --model runner-up``).

The runner-up is the one of the two decisions' runner-ups that is more
probable (``confidence.base_runner_up_probability`` against
``interaction_runner_up_probability``). Its parameters are its fit's
(``fits``: every model of the catalogue was fitted). A runner-up interaction
keeps the base and the demonstration; a runner-up base gets the
demonstration re-expressed on its constraint: each demonstrated point on the
chosen constraint, projected onto the runner-up's (angle about its axis,
travel along its line, position on its plane).

Works on result dictionaries (contract section 3 plus extras) alone.
"""

from __future__ import annotations

import numpy as np

from recognize.exceptions import RecognizeError
from recognize.models import Arc, Line, Plane


def _part(base: str, parameters: dict):
    p = {k: np.asarray(v, float) for k, v in parameters.items() if k in
         ("center", "axis", "radius", "zero_direction", "origin", "direction", "normal")}
    if base == "axial":
        return Arc(center=p["center"], axis=p["axis"], radius=float(p["radius"]), zero_direction=p["zero_direction"])
    if base == "prismatic":
        return Line(origin=p["origin"], direction=p["direction"])
    return Plane(origin=p["origin"], normal=p["normal"])


def _which(result: dict) -> tuple[str, str | None]:
    confidence = result.get("confidence") or {}
    base, interaction = result["base"], result.get("interaction")
    base_risk = confidence.get("base_runner_up_probability") or 0.0
    interaction_risk = confidence.get("interaction_runner_up_probability") or 0.0
    if confidence.get("interaction_runner_up") and interaction_risk >= base_risk:
        return base, confidence["interaction_runner_up"]
    if not confidence.get("base_runner_up"):
        raise RecognizeError("the result names no runner-up (no confidence.base_runner_up)", key="confidence")
    return confidence["base_runner_up"], interaction


def runner_up_result(result: dict) -> dict:
    """A copy of ``result`` for its runner-up model (see the module docstring)."""
    base, interaction = _which(result)
    fits = result.get("fits") or {}
    key = f"{base}/{interaction or 'free'}"
    if key not in fits:
        raise RecognizeError(f"the result has no fit of the runner-up {key} (fits)", key="fits")
    parameters = {k: v for k, v in fits[key]["parameters"].items() if k != "tong_slip_axis"}
    runner = dict(result, base=base, interaction=interaction, parameters=parameters,
                  runner_up_of=f"{result['base']}/{result.get('interaction')}")
    if base != result["base"]:
        chosen = _part(result["base"], fits[f"{result['base']}/free"]["parameters"])
        other = _part(base, parameters)
        demonstration = dict(result["demonstration"])
        points = chosen.point_at(np.asarray(demonstration["coordinate"], float))
        coordinate = other.coordinate(other.closest_point(points))
        if base == "axial":
            coordinate = np.unwrap(coordinate)
        demonstration["coordinate"] = np.asarray(coordinate).tolist()
        demonstration["coordinate_kind"] = {"axial": "angle_rad", "prismatic": "travel_m", "planar": "plane_m"}[base]
        runner["demonstration"] = demonstration
    return runner
