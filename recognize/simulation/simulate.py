"""One seeded realisation of a :class:`~recognize.simulation.scenario.Scenario`,
with ground truth, and its files.

:func:`simulate` makes the demonstration; :func:`write_demonstration` writes
``STEM.csv`` (contract §1), ``STEM.tongs.json`` (§2) and ``STEM.truth.json``.
Kinematics live in :mod:`recognize.simulation.motion`, forces in
:mod:`recognize.simulation.wrench`, approach / release / wobble in
:mod:`recognize.simulation.phases`, and what the sensors do to them (noise,
dropouts, glitches, quaternion sign flips and scaling) in
:mod:`recognize.simulation.sensors`.

Units are SI; vectors are in the world (motion-capture) frame.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from recognize.exceptions import RecognizeError
from recognize.simulation import sensors
from recognize.simulation.motion import Motion, constraint_motion
from recognize.simulation.phases import Phases, approach_and_release, pad_to, wobble
from recognize.simulation.scenario import DEFAULT_GRIP_FORCE_N, Scenario, scenario_to_dict, start_rotation
from recognize.simulation.wrench import Wrench, net_wrench, pad_wrenches
from slipkit.core.files import write_text_atomically
from slipkit.core.rotations import orthonormal_basis, unit
from slipkit.core.vocabulary import DEFAULT_TONGS_JSON, NET_WRENCH_COLUMNS, POSE_COLUMNS

HANDLE_RADIUS_M = 0.025  # half the pad separation: the pads touch the handle's surface


@dataclass(frozen=True)
class SimulatedRecording:
    """One simulated recording.

    ``columns``: contract §1 column name -> (N,) array, NaN where missing;
    ``geometry``: contract §2 dictionary; ``truth``: base, interaction,
    ``parameters`` (contract §3 names), ``mu_k``, ``seed``, ``scenario`` and the
    rows made missing or glitched; ``signals``: noise-free per-sample arrays
    (grasp_position, world_R_tong, coordinate, grip_force_N, internal_friction_N,
    handle_slip_rad, handle_slip_rate_rad_s, force_N, moment_Nm, motion_direction,
    drive_force_N) for tests and teaching.
    """

    columns: dict
    geometry: dict
    truth: dict
    signals: dict

    def to_recording(self, path: str = "<simulated>"):
        """The demonstration as the reader would give it (a ``recognize.Recording``),
        without writing a file: the same checks and conversion as a CSV's."""
        from recognize.readers.recording import recording_from_columns

        return recording_from_columns(self.columns, self.geometry, path=path)


def simulate(scenario: Scenario, seed: int) -> SimulatedRecording:
    """One realisation of ``scenario``; the same seed gives the same arrays."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise RecognizeError(f"seed must be a non-negative integer, not {seed!r}")
    streams = [np.random.default_rng(child) for child in np.random.SeedSequence(seed).spawn(6)]
    motion_rng, wrench_rng, pose_noise_rng, wrench_noise_rng, event_rng, phase_rng = streams
    t = np.arange(scenario.samples) / scenario.rate_hz  # the engaged part
    world_R_start = start_rotation(scenario)
    plane_axes = _plane_axes(scenario, motion_rng)
    motion = constraint_motion(scenario, t, world_R_start, plane_axes, motion_rng)
    geometry = json.loads(json.dumps(DEFAULT_TONGS_JSON))
    geometry["grasp_point"] = list(scenario.grasp_point_m)
    grip_range = scenario.grip_force_N or DEFAULT_GRIP_FORCE_N[scenario.interaction]
    wrench = net_wrench(scenario, motion, t, wrench_rng, grip_range, 2.0 * HANDLE_RADIUS_M)
    engaged_start = motion.grasp_position[0]  # on the constraint, before wobble
    phases = Phases.of(scenario)
    t = np.arange(phases.total) / scenario.rate_hz
    motion, wrench = _with_phases(scenario, motion, wrench, phases, t, phase_rng)

    pose_missing = sensors.dropout_mask(len(t), scenario.dropout_fraction, event_rng)
    wrench_missing = sensors.dropout_mask(len(t), scenario.dropout_fraction, event_rng)
    glitch_rows = sensors.glitch_rows(pose_missing, scenario.glitches, event_rng)
    columns = {"t": t}
    if scenario.columns == "position_only":
        position = motion.grasp_position + pose_noise_rng.normal(0, scenario.noise.position_m, (len(t), 3))
        position[glitch_rows] += sensors.position_jumps(len(glitch_rows), event_rng)
        columns.update(sensors.masked(dict(zip("xyz", position.T)), pose_missing))
    else:
        columns.update(sensors.measured_pose(motion, geometry, scenario, glitch_rows, pose_missing,
                                      pose_noise_rng, event_rng))
    if scenario.columns == "pads":
        pads = pad_wrenches(motion.world_R_tong, wrench.force, wrench.moment, wrench.grip_force,
                            wrench.internal_friction, geometry)
        columns.update(sensors.masked(sensors.add_wrench_noise(pads, scenario.noise, wrench_noise_rng), wrench_missing))
    elif scenario.columns == "net_wrench":
        net = dict(zip(NET_WRENCH_COLUMNS, np.column_stack([wrench.force, wrench.moment]).T))
        columns.update(sensors.masked(sensors.add_wrench_noise(net, scenario.noise, wrench_noise_rng), wrench_missing))
    else:
        wrench_missing[:] = False

    truth = {
        "base": scenario.base, "interaction": scenario.interaction,
        "parameters": _true_parameters(scenario, engaged_start, world_R_start, plane_axes),
        "mu_k": scenario.mu_k, "seed": int(seed), "columns": scenario.columns,
        "samples": len(t), "glitch_indices": [int(i) for i in glitch_rows],
        "dropout_indices": {"pose": np.flatnonzero(pose_missing).tolist(),
                            "wrench": np.flatnonzero(wrench_missing).tolist()},
        "grip_force_median_N": float(np.median(wrench.grip_force)),
        "scenario": scenario_to_dict(scenario),
        "engaged": {"t_start": float(t[phases.engaged_rows][0]), "t_end": float(t[phases.engaged_rows][-1])},
    }
    signals = {"t": t, "grasp_position": motion.grasp_position, "world_R_tong": motion.world_R_tong,
               "coordinate": motion.coordinate, "handle_slip_rad": motion.handle_slip_rad,
               "handle_slip_rate_rad_s": motion.handle_slip_rate, "grip_force_N": wrench.grip_force,
               "internal_friction_N": wrench.internal_friction, "force_N": wrench.force,
               "moment_Nm": wrench.moment, "motion_direction": wrench.motion_direction,
               "drive_force_N": wrench.drive_force}
    return SimulatedRecording(columns, geometry, truth, signals)


def _with_phases(scenario, motion, wrench, phases, t, rng):
    """Motion and wrench with approach, release and wobble added (no contact
    outside the engaged rows)."""
    position, rotation = approach_and_release(motion.grasp_position, motion.world_R_tong, phases,
                                              scenario.approach_m, scenario.release_m)
    position = position + wobble(t, rng, scenario.wobble_m)

    def edge(values):
        return np.concatenate([np.repeat(values[:1], phases.approach, axis=0), values,
                               np.repeat(values[-1:], phases.release, axis=0)])

    motion = Motion(position, rotation, edge(motion.coordinate), edge(motion.handle_slip_rad),
                    pad_to(motion.handle_slip_rate, phases))
    wrench = Wrench(pad_to(wrench.force, phases), pad_to(wrench.moment, phases), pad_to(wrench.grip_force, phases),
                    pad_to(wrench.internal_friction, phases), edge(wrench.motion_direction),
                    pad_to(wrench.drive_force, phases))
    return motion, wrench


def _plane_axes(scenario: Scenario, rng) -> np.ndarray | None:
    """In-plane orthonormal basis (rows), randomly turned about the normal."""
    if scenario.base != "planar":
        return None
    normal = unit(scenario.normal)
    e1, e2 = orthonormal_basis(normal)
    turn = rng.uniform(0.0, 2.0 * np.pi)
    first = np.cos(turn) * e1 + np.sin(turn) * e2
    return np.array([first, np.cross(normal, first)])


def _true_parameters(scenario, start, world_R_start, plane_axes) -> dict:
    if scenario.base == "axial":
        axis = unit(scenario.hinge_axis)
        zero = unit(start - np.asarray(scenario.center_m, float))
        parameters = {"axis": axis, "center": np.asarray(scenario.center_m, float),
                      "radius": scenario.radius_m, "zero_direction": zero}
    elif scenario.base == "prismatic":
        parameters = {"direction": unit(scenario.direction), "origin": start}
    else:
        parameters = {"normal": unit(scenario.normal), "origin": start, "plane_axes": plane_axes}
    if scenario.interaction == "slip":
        parameters["slip_axis"] = world_R_start[:, 2]
    return {key: (value.tolist() if isinstance(value, np.ndarray) else float(value))
            for key, value in parameters.items()}


def demonstration_csv_text(demo: SimulatedRecording) -> str:
    """The recording CSV: pose-group gaps as empty cells, wrench-group gaps as ``nan``."""
    names = list(demo.columns)
    table = np.char.mod("%.9g", np.column_stack([demo.columns[name] for name in names]))
    for k, name in enumerate(names):
        if name in POSE_COLUMNS:
            table[:, k] = np.where(table[:, k] == "nan", "", table[:, k])
    lines = [",".join(names)] + [",".join(row) for row in table]
    return "\n".join(lines) + "\n"


def write_demonstration(demo: SimulatedRecording, csv_path) -> tuple[Path, Path, Path]:
    """Write ``STEM.csv``, ``STEM.tongs.json`` and ``STEM.truth.json``, each whole or not at all."""
    csv_path = Path(csv_path)
    if csv_path.suffix.lower() != ".csv":
        raise RecognizeError(f"{csv_path}: the recording must be named STEM.csv")
    stem = csv_path.with_suffix("")
    outputs = (
        (csv_path, demonstration_csv_text(demo)),
        (stem.with_name(stem.name + ".tongs.json"), json.dumps(demo.geometry, indent=1) + "\n"),
        (stem.with_name(stem.name + ".truth.json"), json.dumps(demo.truth, indent=1) + "\n"),
    )
    for path, text in outputs:
        write_text_atomically(path, text, RecognizeError)
    return tuple(path for path, _ in outputs)
