"""Calibration of recognition's confidence on simulated sets with real-world phenomena.

    python benchmarks/calibration.py [--per-set 40] [--seed 4242]

``recognize.confidence`` turns each decision's margin (log10) into the
probability that its runner-up is right, ``1 / (1 + 10^(offset + slope * margin))``.
This script simulates sets with what real recordings have, recognizes them,
fits each curve by maximum likelihood on whether the decision was right, and
prints the curves, a reliability table (predicted probability of the whole
answer against the observed accuracy) and how often the ambiguous flag falls
on right and on wrong answers at the fitted curves.

The sets (seeds apart from ``benchmarks/recognition.py``'s, so the reported
figures are not the calibration's own): realistic (approach and release,
wobble; pose and pads), realistic position-only at 10 Hz, camera-tracked fronts
(pose only, orientation lag and scale), the operating envelope, doors opened
8-15 deg and drawers on rails bent 4-7 deg (position only and camera).
Run by hand; nothing here is a test.
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np
from scipy.optimize import minimize

from recognize.confidence import ARC_CURVES, INTERACTION_CURVES
from recognize.models import MODEL_KEYS
from recognize.readers.recording import recording_from_columns
from recognize.readers.tongs import geometry_from_dict
from recognize.recognizer import recognize
from recognize.settings import Settings
from recognize.simulation.scenario import Noise, random_scenario
from recognize.simulation.simulate import simulate


def camera(scenario, rng):
    """A marker on the front tracked by a camera: pose only, 30 Hz, orientation lag and scale,
    no approach (the marker is on the front all along)."""
    return dataclasses.replace(scenario, columns="pose_only", rate_hz=30.0, grasp_point_m=(0.0, 0.0, 0.0),
                               approach_m=0.0, release_m=0.0, orientation_lag_s=rng.uniform(0.0, 0.1),
                               orientation_scale=rng.uniform(0.88, 1.12),
                               noise=Noise(position_m=rng.uniform(0.3e-3, 1e-3), orientation_deg=rng.uniform(0.3, 1.0)))


def bend_rail(demo, bend_deg, rng):
    """A drawer whose rail bends by ``bend_deg`` over its travel: the grasp
    point is displaced sideways by s^2 / 2R (s the travel, R = travel / bend)."""
    truth = demo.truth
    direction, origin = np.array(truth["parameters"]["direction"]), np.array(truth["parameters"]["origin"])
    side = np.cross(direction, rng.normal(size=3))
    side /= np.linalg.norm(side)
    radius = truth["scenario"]["travel_m"] / np.radians(bend_deg)
    columns = dict(demo.columns)
    position = np.column_stack([columns["x"], columns["y"], columns["z"]])
    travel = (position - origin) @ direction
    columns["x"], columns["y"], columns["z"] = (position + np.outer(travel**2 / (2 * radius), side)).T
    return dataclasses.replace(demo, columns=columns)


def _scenario(set_name, key, rng):
    base, interaction = key.split("/")
    realistic = set_name != "envelope"
    scenario = random_scenario(base, interaction, rng, envelope=set_name == "envelope", realistic=realistic)
    if set_name.startswith("small doors"):
        scenario = dataclasses.replace(scenario, swing_deg=float(np.sign(scenario.swing_deg) * rng.uniform(8, 15)),
                                       radius_m=rng.uniform(0.25, 0.7))
    if set_name.startswith("bent rails"):
        scenario = dataclasses.replace(scenario, travel_m=rng.uniform(0.2, 0.45))
    if set_name.endswith("position-only"):
        scenario = dataclasses.replace(scenario, columns="position_only", rate_hz=10.0)
    if set_name.endswith("camera"):
        scenario = camera(scenario, rng)
    return scenario


SETS = {
    "realistic": list(MODEL_KEYS),
    "envelope": list(MODEL_KEYS),
    "realistic position-only": ["axial/rigid", "prismatic/rigid", "planar/rigid"],
    "camera": ["axial/rigid", "prismatic/rigid"],
    "small doors position-only": ["axial/rigid"],
    "small doors camera": ["axial/rigid"],
    "bent rails position-only": ["prismatic/rigid"],
    "bent rails camera": ["prismatic/rigid"],
}


def collect(per_set, seed):
    """One row per recording: set, base margin and right, interaction margin and right (None: none)."""
    rng = np.random.default_rng(seed)
    rows = []
    for set_name, keys in SETS.items():
        for k in range(per_set):
            key = keys[k % len(keys)]
            scenario = _scenario(set_name, key, rng)
            demo = simulate(scenario, seed=int(rng.integers(2**31)))
            if set_name.startswith("bent rails"):
                demo = bend_rail(demo, rng.uniform(4.0, 7.0), rng)
            result = recognize(recording_from_columns(demo.columns, geometry_from_dict(demo.geometry, "sim"))).result
            c = result["confidence"]
            interaction_right = None
            if result["interaction"] is not None and result["base"] == scenario.base:
                interaction_right = result["interaction"] == scenario.interaction
            tests = result["evidence"]["base_tests"]
            arc, plane = tests["line_vs_arc"], tests["path_vs_plane"]
            arc_right = None if scenario.base == "planar" else (arc["score"] > 0) == (scenario.base == "axial")
            line_answer = result["base"] == "prismatic" and arc.get("hinge_exclusion") is not None
            rows.append({"set": set_name, "base_margin": c["base_margin"], "base_right": result["base"] == scenario.base,
                         "arc_margin": arc["hinge_exclusion"] if line_answer else abs(arc["score"]),
                         "arc_test": "exclusion" if line_answer else arc["deciding"], "arc_right": arc_right,
                         "plane_margin": abs(plane["score"]), "plane_right": (plane["score"] > 0) == (scenario.base == "planar"),
                         "planar_answer": result["base"] == "planar", "interaction_evidence": c["interaction_evidence"],
                         "interaction_margin": c["interaction_margin"], "interaction_right": interaction_right})
    return rows


def fit_curve(margins, right):
    """Maximum-likelihood (offset, slope) of P(right) = 1 / (1 + 10^(-(offset + slope * margin))),
    with one right and one wrong answer at margin 0 as the prior."""
    margins = np.concatenate([np.asarray(margins, float), [0.0, 0.0]])
    right = np.concatenate([np.asarray(right, bool), [True, False]])

    def negative_log_likelihood(x):
        z = np.clip((x[0] + x[1] * margins) * np.log(10.0), -700, 700)
        return float(np.sum(np.where(right, np.logaddexp(0, -z), np.logaddexp(0, z))))

    fit = minimize(negative_log_likelihood, x0=[0.0, 3.0], bounds=[(-3.0, 5.0), (0.05, 30.0)])
    return round(float(fit.x[0]), 2), round(float(fit.x[1]), 2)


def _risk(margin, curve):
    return 1.0 / (1.0 + 10.0 ** np.clip(curve[0] + curve[1] * np.asarray(margin, float), -300, 300))


def curves(rows):
    """The calibrated curves per deciding base statistic and per interaction evidence."""
    arcs = [r for r in rows if r["arc_right"] is not None]
    arc = {test: fit_curve([r["arc_margin"] for r in arcs if r["arc_test"] == test],
                           [r["arc_right"] for r in arcs if r["arc_test"] == test]) for test in (*ARC_CURVES, "exclusion")}
    plane = fit_curve([r["plane_margin"] for r in rows], [r["plane_right"] for r in rows])
    labelled = [r for r in rows if r["interaction_right"] is not None]
    interaction = {kind: fit_curve([r["interaction_margin"] for r in labelled if r["interaction_evidence"] == kind],
                                   [r["interaction_right"] for r in labelled if r["interaction_evidence"] == kind])
                   for kind in INTERACTION_CURVES}
    return arc, plane, interaction


def _base_risk(r, arc_curves, plane_curve):
    plane_risk = _risk(r["plane_margin"], plane_curve)
    if r["planar_answer"]:  # as recognize.confidence.base_runner_up_risk
        return plane_risk
    return 1.0 - (1.0 - _risk(r["arc_margin"], arc_curves[r["arc_test"]])) * (1.0 - plane_risk)


def report(rows, settings):
    arc_curves, plane_curve, interaction_curves = curves(rows)
    print(f"ARC_CURVES = { {k: v for k, v in arc_curves.items() if k != 'exclusion'} }")
    print(f"EXCLUSION_CURVE = {arc_curves['exclusion']}")
    print(f"PLANE_CURVE = {plane_curve}")
    print(f"INTERACTION_CURVES = {interaction_curves}")
    for test in (*ARC_CURVES, "exclusion"):
        mine = [r for r in rows if r["arc_test"] == test and r["arc_right"] is not None]
        print(f"  line against arc decided by {test:<12} {len(mine):4d} recordings, wrong "
              f"{sum(not r['arc_right'] for r in mine)}")
    print(f"  path against plane: wrong {sum(not r['plane_right'] for r in rows)} of {len(rows)}")
    predicted, observed, flagged = [], [], []
    for r in rows:
        risks = [_base_risk(r, arc_curves, plane_curve)]
        right = r["base_right"]
        if r["interaction_margin"] is not None:
            risks.append(_risk(r["interaction_margin"], interaction_curves[r["interaction_evidence"]]))
            right = right and r["interaction_right"] is not False
        tie = r["base_margin"] < 1e-9 or (r["interaction_margin"] is not None and r["interaction_margin"] < 1e-9)
        predicted.append(float(np.prod([1 - x for x in risks])))
        observed.append(bool(right))
        flagged.append(tie or max(risks) > settings.ambiguous_probability)
    predicted, observed, flagged = np.array(predicted), np.array(observed), np.array(flagged)
    print("reliability (predicted probability of the answer being right against the observed accuracy):")
    edges = [0.0, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99, 1.0001]
    for low, high in zip(edges[:-1], edges[1:]):
        inside = (predicted >= low) & (predicted < high)
        if inside.any():
            print(f"  {low:4.2f}-{min(high, 1):4.2f}: {inside.sum():4d} recordings, mean predicted "
                  f"{predicted[inside].mean():.3f}, observed {observed[inside].mean():.3f}")
    print(f"flagged at ambiguous_probability {settings.ambiguous_probability:g}: {flagged[observed].sum()}/"
          f"{observed.sum()} right answers ({flagged[observed].mean():.1%}), {flagged[~observed].sum()}/"
          f"{(~observed).sum()} wrong ones")
    for set_name in SETS:
        mine = np.array([r["set"] == set_name for r in rows])
        print(f"  {set_name:<28} {observed[mine].sum():3d}/{mine.sum():3d} right, flagged right "
              f"{flagged[mine & observed].sum()}, wrong unflagged {(~flagged[mine & ~observed]).sum()}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--per-set", type=int, default=40)
    parser.add_argument("--seed", type=int, default=4242)
    args = parser.parse_args()
    report(collect(args.per_set, args.seed), Settings())


if __name__ == "__main__":
    main()
