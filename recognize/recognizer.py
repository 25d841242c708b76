"""Recognition of one recording: fit the catalogue, weigh the evidence, select.

``recognize(recording, settings, engaged)`` first prepares the samples
(``recognize.samples``: the recording's own noise, glitches left out, smoothing,
and the engaged part of the demonstration, found by ``recognize.engaged`` or
the caller's interval) and uses only the engaged part. Then it runs the paper's four steps (§IV) on it: fit all
models, choose the base (by the tests of ``recognize.base_tests``: a more
general model only when the recording needs it), measure the tracker's
orientation against the positions (``recognize.tracker``), weigh rigid / slip
/ free from orientation and moment residuals, weigh them again from kinetic
friction, and combine. It returns a ``Recognition`` holding the result (a
:class:`slipkit.core.result.Result`; contract §3 plus extras, see
``recognize.result``) and the per-sample residuals behind it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from recognize import base_tests, evidence, fitting, selection, tracker, turning
from recognize.circle_fit import principal_axes
from recognize.confidence import confidence
from recognize.exceptions import RecognizeError
from recognize.models import BASES, INTERACTIONS, MODEL_KEYS, ConstraintModel, RigidAxial
from recognize.noise import ErrorLevels
from recognize.readers.recording import Recording
from recognize.result import Decision, Fitted, Measured, build_result
from recognize.samples import prepare
from recognize.settings import Settings
from slipkit.core.result import Result
from slipkit.core.rotations import row_norms


@dataclass
class Recognition:
    """What recognition found, and why."""

    result: Result                 # slipkit.core.result.Result; .to_dict() is the JSON
    residuals: dict[str, dict[str, np.ndarray]]  # model key -> channel -> (N,), NaN = not evaluated
    mu_k: np.ndarray | None
    settings: Settings
    models: dict[str, ConstraintModel] = field(repr=False)
    t: np.ndarray = field(repr=False)


def _rigid_axial(arc, poses, weights, noise, levels, settings, pivot=None):
    """The rigid axial model of the chosen arc, and its IRLS iterations.

    Tongs and door as one body are first fitted from pose alone (the pivot
    least squares of ``fitting.fit_rigid_axial``): that gives the hinge the
    rigid hypothesis itself implies. The hierarchy fixes the base
    articulation first, so the rigid model is the rigid model of *this* arc
    only if that hinge is the arc's: centres within
    ``rigid_centre_tolerance_fraction`` of the radius. Then the model is the
    arc with the tongs' door-frame orientation fitted on it
    (``fitting.door_orientation``), so a grasp that drifts a few degrees
    shows as orientation error, not as a moved door. Otherwise the
    hypothesis needs another, imaginary door (a hand that turns less than
    the door does it: slip), and the pivot model is returned with its own
    hinge, which ``_interaction_counts`` counts as missing every pose.
    ``pivot``: that fit already made (``_hand``, on the same poses before the
    tracker's scale was taken out, which turns them about the hinge only).
    ``poses``: the samples with pose (``turning.rigid_hinge`` asks whether
    their orientation is the tongs' own).
    """
    r, A = poses.position, poses.world_R_tong
    if pivot is None:
        pivot = fitting.fit_rigid_axial(r, A, weights, max(noise.position_m, 1e-5), levels.orientation_rad,
                                        settings.irls_iterations)
    pivot, _, iterations = pivot
    if _another_hinge(pivot.arc, arc, settings):
        return ConstraintModel(pivot.arc, "rigid", pivot), iterations
    hinge = turning.rigid_hinge(pivot, arc, poses, weights)
    if _another_hinge(hinge, arc, settings):
        hinge = arc
    door = fitting.door_orientation(hinge, r, A, weights, levels.position_m, levels.orientation_rad)
    return ConstraintModel(hinge, "rigid", door), iterations


def _another_hinge(hinge, arc, settings) -> bool:
    """Whether ``hinge`` turns about another centre than the base's ``arc``
    (farther than ``rigid_centre_tolerance_fraction`` of its radius)."""
    apart = hinge.center - arc.center
    # (np.linalg.norm of a vector is this square root, behind a wrapper that costs more)
    return math.sqrt(float(apart @ apart)) > settings.rigid_centre_tolerance_fraction * arc.radius


def _fit_bases(samples, noise, settings):
    """Fit line, plane and arc; returns parts, weights and iteration counts per base."""
    r = samples.position[samples.has_position]
    w0 = np.ones(len(r))
    floor = max(noise.position_m, 1e-5)
    it = settings.irls_iterations
    frame = principal_axes(r, w0)  # where the line, the arc's first starts and the plane begin
    fits = {"prismatic": fitting.fit_line(r, w0, floor, it, frame)}
    fits["axial"] = fitting.fit_arc(r, w0, floor, it, fits["prismatic"], frame)
    special = fitting.planes_holding(r, w0, fits["prismatic"][0], fits["axial"][0], floor)
    fits["planar"] = fitting.fit_plane(r, w0, floor, it, special, frame)
    return ({b: fit[0] for b, fit in fits.items()}, {b: fit[1] for b, fit in fits.items()},
            {f"{b}/free": fit[2] for b, fit in fits.items()})


def _fit_catalogue(samples, parts, iterations, noise, levels, settings, pivot=None):
    """The nine models on the fitted base parts: orientation parts fitted to the poses."""
    models = {f"{b}/free": ConstraintModel(parts[b], "free", None) for b in BASES}
    if samples.world_R_tong is None or np.count_nonzero(samples.has_pose) < 4:
        return models
    pose_rows = samples.has_pose
    # Every row with pose (the usual case): the samples themselves, which nothing here writes to.
    pose_count = np.count_nonzero(pose_rows)
    poses = samples if pose_count == len(pose_rows) else samples.subset(pose_rows)
    A = poses.world_R_tong
    wq = np.ones(pose_count)
    it = settings.irls_iterations
    q_floor = max(noise.orientation_rad or 0.0, 1e-4)
    fixed, _, iterations["fixed"] = fitting.fit_fixed_orientation(A, wq, q_floor, it)
    models["axial/rigid"], iterations["axial/rigid"] = _rigid_axial(parts["axial"], poses, wq, noise, levels,
                                                                    settings, pivot)
    door = models["axial/rigid"].orientation_part
    special = fitting.slips_holding(fixed, door if isinstance(door, RigidAxial) else None)
    slip, _, iterations["slip"] = fitting.fit_slip_axis(A, wq, q_floor, it, special)
    slip_parts = {**parts, "axial": turning.slip_hinge(slip, parts["axial"], poses, wq)}
    for b in BASES:
        models[f"{b}/slip"] = ConstraintModel(slip_parts[b], "slip", slip)
        iterations[f"{b}/slip"] = iterations["slip"]
        if b != "axial":
            models[f"{b}/rigid"] = ConstraintModel(parts[b], "rigid", fixed)
            iterations[f"{b}/rigid"] = iterations["fixed"]
    return models


def _exceedances(channels, level) -> list:
    """How many samples of each of the equally long residual ``channels`` exceed
    ``level`` (NaN, not evaluated, compares False): one comparison for them all."""
    return np.count_nonzero(np.array(channels) > level, axis=1).tolist()


def _counts(channels, level):
    """(exceedances, samples evaluated) of each residual channel, as two lists."""
    stacked = np.array(channels)
    return np.count_nonzero(stacked > level, axis=1).tolist(), np.count_nonzero(np.isfinite(stacked), axis=1).tolist()


def _base_counts(residuals, samples, levels):
    """Exceedances of E_r and E_f per base model (the paper's base criterion)."""
    free = [residuals[f"{b}/free"] for b in BASES]
    above_r = _exceedances([res["position"] for res in free], levels.position_m)
    above_f = [0] * len(BASES)
    if samples.force is not None:
        limit = np.maximum(levels.force_ratio * row_norms(samples.force), levels.force_N or 0.0)
        above_f = _exceedances([res["force_N"] for res in free], limit)
    return {b: {"position": above_r[k], "force": above_f[k], "total": above_r[k] + above_f[k]}
            for k, b in enumerate(BASES)}


def _interaction_counts(residuals, models, base, levels, settings):
    """Exceedances of E_q and E_n per interaction of ``base`` (eq. MS), and of
    E_r: the closest consistent pose is one pose, so a model that turns the
    tongs right only by moving the grasp point off the path does not fit.
    A rigid axial model about another hinge than the base's (see
    ``_rigid_axial``) misses every pose."""
    by_model = [residuals[f"{base}/{m}"] for m in INTERACTIONS]
    above_r, n_r = _counts([channels["position"] for channels in by_model], levels.position_m)
    above_q, n_q = _counts([channels["orientation"] for channels in by_model], levels.orientation_rad)
    if levels.moment_Nm is not None:
        above_n, n_n = _counts([channels["moment"] for channels in by_model], levels.moment_Nm)
    counts = {}
    for k, m in enumerate(INTERACTIONS):
        part, own = models[f"{base}/{m}"].base_part, models[f"{base}/free"].base_part
        if part is not own and _another_hinge(part, own, settings):
            above_r[k] = n_r[k]
        entry = {"position": above_r[k], "orientation": above_q[k], "moment": 0}
        total = selection.excess(above_r[k], n_r[k], settings) + selection.excess(above_q[k], n_q[k], settings)
        if levels.moment_Nm is not None:
            entry["moment"] = above_n[k]
            total += selection.excess(above_n[k], n_n[k], settings)
        entry["total"] = total
        counts[m] = entry
    return counts



#: The settings of a call without any (frozen: one instance serves every call).
_DEFAULT_SETTINGS = Settings()


def recognize(recording, settings: Settings | None = None, engaged=None) -> Recognition:
    """Recognize base articulation, interaction and parameters of ``recording``.

    ``engaged``: ``(t_start, t_end)`` in s to use only that part of the
    recording (``method: "given"``); None finds it (``recognize.engaged``).
    """
    if not isinstance(recording, Recording):
        raise RecognizeError(f"recognize() takes a Recording (from read_recording or recording_from_columns), "
                             f"got {type(recording).__name__} {str(recording)[:60]!r}")
    settings = _DEFAULT_SETTINGS if settings is None else settings
    if not isinstance(settings, Settings):
        raise RecognizeError(f"recognize(): settings must be a recognize.settings.Settings, got "
                             f"{type(settings).__name__}")
    prepared = prepare(recording, settings, engaged)
    raw, raw_noise, glitches, noise = prepared.raw, prepared.raw_noise, prepared.glitches, prepared.noise
    part, samples, extent = prepared.part, prepared.samples, prepared.extent
    turn_rad = turning.turn(samples)
    levels = ErrorLevels.from_noise(noise, extent, turn_rad, settings)

    parts, base_weights, iterations = _fit_bases(samples, noise, settings)
    in_part = part.rows(recording.t)  # (the raw samples' own times)
    raw_rows = in_part & raw.has_position & ~glitches
    hand = turning.hand(samples, parts["axial"], noise, levels, settings)
    decision = base_tests.decide(samples.position[samples.has_position], raw.position[raw_rows], parts,
                                 base_weights, (noise.position_m, raw_noise.position_m), extent, settings, hand)
    base = decision.base
    parts = turning.door_from_pose(parts, decision, hand)
    measured = None
    if base == "axial" and hand is not None:  # measured already, against the door or the arc
        measured = {key: hand[key] for key in tracker.MEASURED} if parts["axial"] is hand["hinge"] else hand["on_arc"]
    elif base == "axial":
        measured = turning.measure_turn(samples, parts["axial"], settings)
    if measured is not None:
        samples, levels = turning.allow_for_tracker(samples, measured, parts["axial"], noise, extent, settings)
    models = _fit_catalogue(samples, parts, iterations, noise, levels, settings,
                            hand["pivot"] if hand is not None else None)
    motion = evidence.Motion.of(samples, noise, settings)
    poses, evaluation = {}, evidence.Evaluation(samples, motion)
    residuals = evidence.residuals({key: models[key] for key in MODEL_KEYS if key in models}, evaluation, poses)

    base_counts = _base_counts(residuals, samples, levels)
    mu_k = recording.mu_k
    if mu_k is not None:
        mu_k = np.where(in_part, mu_k, np.nan)
    interaction = counts = p_residual = p_friction = p_turn = probabilities = None
    if f"{base}/rigid" in models:
        if samples.has_wrench.any():  # only the chosen base's models need moments
            evidence.add_moment_residuals(residuals, {f"{base}/{m}": models[f"{base}/{m}"] for m in INTERACTIONS},
                                          evaluation, settings.wrench_length_m, poses)
        counts = _interaction_counts(residuals, models, base, levels, settings)
        p_residual = selection.residual_probabilities({m: c["total"] for m, c in counts.items()}, settings)
        valid_mu = mu_k[np.isfinite(mu_k)] if mu_k is not None else np.zeros(0)
        sliding = selection.turned_in_grasp(counts, settings)
        p_friction = selection.friction_probabilities(valid_mu, settings, sliding) if len(valid_mu) >= 10 else None
        p_turn = tracker.turn_probabilities(measured, settings)
        if base != "axial" and np.count_nonzero(samples.has_pose) >= 10:
            # samples are replaced (allow_for_tracker) only on the axial base: the turn measured above
            p_turn = selection.still_probabilities(turn_rad, levels.orientation_rad)
        probabilities = selection.combine(selection.combine(p_residual, p_friction), p_turn)
        interaction = selection.choose_interaction(probabilities)

    result = build_result(
        recording=recording, samples=samples,
        fitted=Fitted(models, base_weights[base], residuals, iterations),
        decision=Decision(base, interaction, (probabilities, p_residual, p_friction),
                          confidence(decision, interaction, probabilities, settings,
                                     "friction" if p_friction is not None else "turn" if p_turn is not None else "residual"),
                          decision.statistics),
        measured=Measured(noise, levels, base_counts, counts, turning.tracker_evidence(measured, p_turn, noise), mu_k),
        engaged=part, settings=settings)
    return Recognition(result, residuals, mu_k, settings, models, samples.t)
