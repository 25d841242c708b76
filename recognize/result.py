"""The recognition result assembled: a :class:`slipkit.core.result.Result`
(contract §3 plus the extras of docs/architecture.md).

Every number of the extras is a plain float or list, so that ``to_dict()``
goes straight to JSON.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from recognize.models import BASES, INTERACTIONS, MODEL_KEYS, RigidAxial, SlipAxis
from recognize.models.orientation_parts import FixedOrientation
from recognize.order_statistics import percentiles
from recognize.quaternions import quaternions_from_matrices
from recognize.robust import median
from slipkit.core.constraints import CONSTRAINTS
from slipkit.core.demonstration import Demonstration
from slipkit.core.result import Result
from slipkit.core.rotations import ones_vector, unwrapped

EVIDENCE_CHANNELS = ("position", "orientation", "force", "moment", "pads")


def _listed(vector):
    return [float(x) for x in vector]


def _quaternion(matrix):
    return _listed(quaternions_from_matrices(matrix))


def _model_parameters(model, known):
    """The model's parameters; ``known``: what earlier models' shared parts gave
    (the three models of a base share its part, two bases share a fixed
    orientation), by part, so each is converted once."""
    def once(part, convert):
        if id(part) not in known:
            known[id(part)] = (part, convert())  # the part kept with it: its id stays its own
        return known[id(part)][1]

    parameters = {key: list(value) if isinstance(value, list) else value  # each model its own lists
                  for key, value in once(model.base_part, model.base_part.to_parameters).items()}
    part = model.orientation_part
    if isinstance(part, SlipAxis):
        parameters["slip_axis"] = _listed(part.world_axis)
        parameters["tong_slip_axis"] = _listed(part.tong_axis)
    elif isinstance(part, RigidAxial):
        parameters["door_quaternion_tong"] = list(once(part, lambda: _quaternion(part.door_R_tong)))
    elif isinstance(part, FixedOrientation):
        parameters["fixed_quaternion"] = list(once(part, lambda: _quaternion(part.world_R_fixed)))
    return parameters


def _rms_rows(rows: np.ndarray) -> list:
    """Root mean square of the finite entries of each row of ``rows`` ``(M, N)``
    (None for a row without any), all rows at once."""
    finite = np.isfinite(rows)
    ones = ones_vector(rows.shape[1])
    squares = np.square(np.where(finite, rows, 0.0)) @ ones
    counts = finite @ ones
    rms = np.sqrt(squares / np.maximum(counts, 1.0)).tolist()  # (the same division and root as one by one)
    return [value if count else None for value, count in zip(rms, counts.tolist())]


def _fits(models, residuals, iterations):
    keys = [key for key in MODEL_KEYS if key in models]
    rms = [value for channel in ("position", "orientation")
           for value in _rms_rows(np.array([residuals[key][channel] for key in keys]))]
    fits, known = {}, {}
    for k, key in enumerate(keys):
        fits[key] = {"parameters": _model_parameters(models[key], known),
                     "rms_position_m": rms[k],
                     "rms_orientation_rad": rms[len(keys) + k],
                     "iterations": int(iterations[key])}
    return fits


def _demonstration(base_part, samples, weights) -> Demonstration:
    """The demonstration on the chosen constraint: time and coordinate of the inliers."""
    rows = samples.has_position.nonzero()[0][weights > 0]
    coordinate = base_part.coordinate(base_part.closest_point(samples.position[rows]))
    if base_part.base == "axial":
        coordinate = unwrapped(coordinate)
    start = None
    if samples.world_R_tong is not None and samples.has_pose.any():
        first = samples.has_pose.nonzero()[0][0]
        start = quaternions_from_matrices(samples.world_R_tong[first])
    return Demonstration(samples.t[rows], coordinate, base_part.coordinate_kind, start)


def _friction(recording, mu_k):
    if mu_k is None or not np.isfinite(mu_k).any():
        return None
    valid = mu_k[np.isfinite(mu_k)]
    grip = recording.grip_force[np.isfinite(recording.grip_force)]
    q25, q50, q75 = percentiles(valid, (25.0, 50.0, 75.0))  # one sort for the three
    mean = float(valid.sum()) / valid.size  # np.mean and np.std, without their wrappers' cost
    spread = valid - mean
    return {"mu_k_median": float(q50), "mu_k_mean": mean,
            "mu_k_std": float(np.sqrt(spread @ spread / valid.size)), "mu_k_q25": float(q25), "mu_k_q75": float(q75),
            "grip_force_median_N": median(grip) if grip.size else None,
            "samples": int(valid.size)}


def _rounded(probabilities):
    return None if probabilities is None else {m: float(probabilities[m]) for m in INTERACTIONS}


@dataclass(frozen=True)
class Fitted:
    """What fitting gave: the models by key, the chosen base's IRLS weights per
    sample, the residuals by model key and channel, the iterations by model key."""

    models: dict
    base_weights: np.ndarray
    residuals: dict
    iterations: dict


@dataclass(frozen=True)
class Decision:
    """What selection decided: base, interaction (None without orientation),
    ``probabilities`` (final, residual, friction; each None without an
    interaction, friction None without pads), the confidence entry and the
    base tests' statistics."""

    base: str
    interaction: str | None
    probabilities: tuple
    confidence: dict
    base_tests: dict


@dataclass(frozen=True)
class Measured:
    """The evidence measured on the recording: noise and error levels, the
    paper's counts, the tracker entry and μ̂_k per raw sample (None without pads)."""

    noise: object
    levels: object
    base_counts: dict
    interaction_counts: dict | None
    tracker: dict | None
    mu_k: np.ndarray | None


def _evidence(recording, samples, measured: Measured, base_tests) -> dict:
    available = list(recording.evidence_available)
    noise, levels = measured.noise, measured.levels
    return {
        "available": available,
        "missing": [c for c in EVIDENCE_CHANNELS if c not in available],
        "samples": int(len(samples.t)),
        "noise": {"position_m": noise.position_m, "orientation_rad": noise.orientation_rad,
                  "force_N": noise.force_N, "moment_Nm": noise.moment_Nm},
        "thresholds": {"position_m": levels.position_m, "force_ratio": levels.force_ratio,
                       "force_N": levels.force_N, "orientation_rad": levels.orientation_rad,
                       "moment_Nm": levels.moment_Nm},
        "base_counts": {b: dict(measured.base_counts[b]) for b in BASES},
        "interaction_counts": measured.interaction_counts,
        "base_tests": base_tests,
        "tracker": measured.tracker,
    }


def build_result(*, recording, samples, fitted: Fitted, decision: Decision, measured: Measured, engaged,
                 settings) -> Result:
    """The :class:`~slipkit.core.result.Result` (see docs/architecture.md for every key)."""
    base, interaction = decision.base, decision.interaction
    final, p_residual, p_friction = decision.probabilities
    chosen = fitted.models[f"{base}/{interaction}" if interaction else f"{base}/free"]
    constraint = CONSTRAINTS[base].from_parameters(chosen.base_part.to_parameters())
    slip_axis = np.asarray(_listed(chosen.orientation_part.world_axis)) if interaction == "slip" else None
    extras = {"engaged": engaged.to_dict(), "confidence": decision.confidence}
    if interaction is not None:
        extras["probabilities_residual"] = _rounded(p_residual)
        extras["probabilities_friction"] = _rounded(p_friction)
    extras["evidence"] = _evidence(recording, samples, measured, decision.base_tests)
    extras["friction"] = _friction(recording, measured.mu_k)
    extras["fits"] = _fits(fitted.models, fitted.residuals, fitted.iterations)
    extras["settings"] = settings.to_dict()
    return Result(base, interaction, constraint, slip_axis,
                  _rounded(final) if interaction is not None else None,
                  _demonstration(chosen.base_part, samples, fitted.base_weights), extras=extras,
                  up=recording.up)
