"""The recognition result: contract §3 plus the extras of docs/architecture.md.

Every number is a plain float or list so the dictionary goes straight to JSON.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from recognize.models import BASES, INTERACTIONS, MODEL_KEYS, RigidAxial, SlipAxis
from recognize.models.orientation_parts import FixedOrientation

COORDINATE_KIND = {"axial": "angle_rad", "prismatic": "travel_m", "planar": "plane_m"}
EVIDENCE_CHANNELS = ("position", "orientation", "force", "moment", "pads")


def _listed(vector):
    return [float(x) for x in vector]


def _quaternion(matrix):
    return _listed(Rotation.from_matrix(matrix).as_quat())


def _model_parameters(model):
    parameters = model.base_part.to_parameters()
    part = model.orientation_part
    if isinstance(part, SlipAxis):
        parameters["slip_axis"] = _listed(part.world_axis)
        parameters["tong_slip_axis"] = _listed(part.tong_axis)
    elif isinstance(part, RigidAxial):
        parameters["door_quaternion_tong"] = _quaternion(part.door_R_tong)
    elif isinstance(part, FixedOrientation):
        parameters["fixed_quaternion"] = _quaternion(part.world_R_fixed)
    return parameters


def _rms(values):
    finite = values[np.isfinite(values)]
    return float(np.sqrt(np.mean(finite**2))) if finite.size else None


def _fits(models, residuals, iterations):
    fits = {}
    for key in MODEL_KEYS:
        if key not in models:
            continue
        fits[key] = {"parameters": _model_parameters(models[key]),
                     "rms_position_m": _rms(residuals[key]["position"]),
                     "rms_orientation_rad": _rms(residuals[key]["orientation"]),
                     "iterations": int(iterations[key])}
    return fits


def _demonstration(base_part, samples, weights):
    """The demonstration on the chosen constraint: time and coordinate of the inliers."""
    rows = np.flatnonzero(samples.has_position)[weights > 0]
    coordinate = base_part.coordinate(base_part.closest_point(samples.position[rows]))
    if base_part.base == "axial":
        coordinate = np.unwrap(coordinate)
    demonstration = {"t": _listed(samples.t[rows]), "coordinate_kind": COORDINATE_KIND[base_part.base],
                     "coordinate": coordinate.tolist()}
    if samples.world_R_tong is not None and samples.has_pose.any():
        first = np.flatnonzero(samples.has_pose)[0]
        demonstration["start_quaternion"] = _quaternion(samples.world_R_tong[first])
    return demonstration


def _friction(recording, mu_k):
    if mu_k is None or not np.isfinite(mu_k).any():
        return None
    valid = mu_k[np.isfinite(mu_k)]
    grip = recording.grip_force[np.isfinite(recording.grip_force)]
    return {"mu_k_median": float(np.median(valid)), "mu_k_mean": float(valid.mean()),
            "mu_k_std": float(valid.std()), "mu_k_q25": float(np.percentile(valid, 25)),
            "mu_k_q75": float(np.percentile(valid, 75)),
            "grip_force_median_N": float(np.median(grip)) if grip.size else None,
            "samples": int(valid.size)}


def _rounded(probabilities):
    return None if probabilities is None else {m: float(probabilities[m]) for m in INTERACTIONS}


def build_result(*, recording, samples, models, base, interaction, base_weights, residuals, iterations,
                 noise, levels, base_counts, interaction_counts, probabilities, mu_k, settings,
                 engaged, base_tests, tracker, confidence):
    """Assemble the result dictionary (see docs/architecture.md for every key)."""
    final, p_residual, p_friction = probabilities
    available = list(recording.evidence_available)
    chosen = models[f"{base}/{interaction}" if interaction else f"{base}/free"]
    parameters = chosen.base_part.to_parameters()
    if interaction == "slip":
        parameters["slip_axis"] = _listed(chosen.orientation_part.world_axis)
    result = {"base": base, "interaction": interaction, "parameters": parameters,
              "engaged": engaged.to_dict(), "confidence": confidence}
    if interaction is not None:
        result["probabilities"] = _rounded(final)
        result["probabilities_residual"] = _rounded(p_residual)
        result["probabilities_friction"] = _rounded(p_friction)
    result["evidence"] = {
        "available": available,
        "missing": [c for c in EVIDENCE_CHANNELS if c not in available],
        "samples": int(len(samples.t)),
        "noise": {"position_m": noise.position_m, "orientation_rad": noise.orientation_rad,
                  "force_N": noise.force_N, "moment_Nm": noise.moment_Nm},
        "thresholds": {"position_m": levels.position_m, "force_ratio": levels.force_ratio,
                       "force_N": levels.force_N, "orientation_rad": levels.orientation_rad,
                       "moment_Nm": levels.moment_Nm},
        "base_counts": {b: dict(base_counts[b]) for b in BASES},
        "interaction_counts": interaction_counts,
        "base_tests": base_tests,
        "tracker": tracker,
    }
    result["friction"] = _friction(recording, mu_k)
    result["fits"] = _fits(models, residuals, iterations)
    result["demonstration"] = _demonstration(chosen.base_part, samples, base_weights)
    result["settings"] = settings.to_dict()
    return result
