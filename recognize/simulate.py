"""Simulated tong demonstrations of the paper's nine models, with ground truth.

A :class:`Scenario` says what is demonstrated (constraint, interaction, timing,
noise, file quirks); :func:`simulate` makes one realisation of it from a seed;
:func:`write_demonstration` writes ``STEM.csv`` (contract §1), ``STEM.tongs.json``
(§2) and ``STEM.truth.json``. Kinematics live in :mod:`recognize.simulate_motion`,
forces in :mod:`recognize.simulate_wrench`; this module adds what the sensors do
to them (noise, dropouts, glitches, quaternion sign flips and scaling).

Units are SI; angles in names ending ``_deg`` are degrees. Vectors are in the
world (motion-capture) frame. The tongs are the contract's default geometry:
grasp point 0.2 m along tong x, pads 0.025 m either side along tong y, the
handle's axis along tong z.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from recognize.exceptions import RecognizeError
from recognize.simulate_motion import (
    Motion,
    constraint_motion,
    default_tong_rotation,
    frame_from,
    random_constraint_fields,
    rotations_about,
)
from recognize.simulate_phases import Phases, approach_and_release, pad_to, tracked_orientation, wobble
from recognize.simulate_wrench import Wrench, net_wrench, pad_wrenches
from slipkit.core.files import write_text_atomically
from slipkit.core.rotations import orthonormal_basis, unit
from slipkit.core.vocabulary import (
    BASES,
    DEFAULT_TONGS_JSON,
    INTERACTIONS,
    MU_K_MEAN,
    NET_WRENCH_COLUMNS,
    POSE_COLUMNS,
)

COLUMN_SETS = ("pads", "net_wrench", "pose_only", "position_only")
PLANAR_PATHS = ("circle", "figure8", "wipe")

#: Largest simulated recording: an hour, 10 kHz, a million samples (about 200 MB of CSV).
MAX_DURATION_S = 3600.0
MAX_RATE_HZ = 10_000.0
MAX_SAMPLES = 1_000_000

HANDLE_RADIUS_M = 0.025  # half the pad separation: the pads touch the handle's surface
# The squeeze people use: firm for a rigid grasp, light enough to let the handle turn for slip.
DEFAULT_GRIP_FORCE_N = {"rigid": (8.0, 20.0), "slip": (5.0, 12.0), "free": (5.0, 15.0)}

_VECTOR_FIELDS = ("grasp_point_m", "hinge_axis", "center_m", "zero_direction", "direction", "origin_m",
                  "normal", "slip_axis", "tong_quaternion", "grip_force_N")


@dataclass(frozen=True)
class Noise:
    """Measurement noise, standard deviations per component (white, Gaussian)."""

    position_m: float = 0.5e-3     # tong position, per axis
    orientation_deg: float = 0.3   # tong orientation, per axis of a world-frame rotation vector
    force_N: float = 0.1           # each pad force component (or net force component)
    moment_Nm: float = 0.005       # each pad moment component (or net moment component)


@dataclass(frozen=True)
class Scenario:
    """What a simulated demonstration shows. Vectors are world-frame, m; unit
    vectors need not be normalised (they are, when used)."""

    base: str                                   # "axial" | "prismatic" | "planar"
    interaction: str                            # "rigid" | "slip" | "free"
    duration_s: float = 5.0
    rate_hz: float = 200.0
    # axial: hinge axis through center_m; the grasp point starts at center + radius * zero_direction
    hinge_axis: tuple = (0.0, 0.0, 1.0)
    center_m: tuple = (0.6, 0.4, 0.9)
    radius_m: float = 0.4
    swing_deg: float = 70.0                     # signed door angle at the end, about +hinge_axis
    zero_direction: tuple = (-1.0, 0.0, 0.0)    # made perpendicular to hinge_axis when used
    # prismatic: the grasp point moves from origin_m by travel_m along direction
    direction: tuple = (0.0, -1.0, 0.0)
    travel_m: float = 0.25
    # planar: the grasp point stays on the plane through origin_m with this normal
    normal: tuple = (0.0, 0.0, 1.0)
    origin_m: tuple = (0.3, 0.4, 0.8)           # prismatic and planar start point
    patch_m: float = 0.2                        # size of the area the path covers
    planar_path: str = "circle"                 # "circle" | "figure8" | "wipe"
    # interaction
    slip_deg: float = 60.0                      # slip: handle rotation in the grasp over the demo (>= 0)
    slip_axis: tuple | None = None              # prismatic slip only; None: tong z at the start
    rigid_drift_deg: float = 0.0                # rigid: slow drift of the grasp, total angle
    free_wander_deg: float = 30.0               # free: RMS of the orientation wander per axis
    tong_quaternion: tuple | None = None        # world_q_tong at the start [qx,qy,qz,qw]; None: plausible default
    mu_k: float = MU_K_MEAN                         # kinetic friction of pads on handle
    mu_s: float = 0.8                           # static friction (bounds a rigid grasp's internal force)
    grip_force_N: tuple | None = None           # (low, high) squeeze drawn (raised where the load needs more); None: DEFAULT_GRIP_FORCE_N
    rest_s: float = 0.3                         # hand still at start and end (about)
    # what real recordings have (recognize.simulate_phases); duration_s is the engaged part
    approach_m: float = 0.0                     # approach onto the handle along the tongs' own axis; 0: none
    approach_s: float = 1.0
    release_m: float = 0.0                      # release back along the tongs' axis after; 0: none
    release_s: float = 1.0
    wobble_m: float = 0.0                       # RMS slow wobble of the grasp point off the constraint
    orientation_lag_s: float = 0.0              # tracker reports orientation this late
    orientation_scale: float = 1.0              # tracker reports rotation from the start scaled by this
    grasp_point_m: tuple = (0.2, 0.0, 0.0)      # tong frame; (0, 0, 0): the tracked marker is on the handle
    # sensors and file
    noise: Noise = field(default_factory=Noise)
    dropout_fraction: float = 0.0               # rows missing per group (pose; wrench separately)
    glitches: int = 0                           # single-frame pose glitches
    columns: str = "pads"                       # "pads" | "net_wrench" | "pose_only" | "position_only"
    quaternion_flip_fraction: float = 0.1       # rows written as -q
    quaternion_nonunit_fraction: float = 0.05   # rows written scaled by 0.97-1.03

    def __post_init__(self):
        for name in _VECTOR_FIELDS:
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, tuple(float(v) for v in value))
        if isinstance(self.noise, dict):
            object.__setattr__(self, "noise", Noise(**self.noise))
        _check_scenario(self)

    @property
    def samples(self) -> int:
        return int(round(self.duration_s * self.rate_hz)) + 1


def _check_scenario(s: Scenario) -> None:
    def fail(key, message):
        raise RecognizeError(f"scenario: {key}: {message}")

    for key, value, choices in (("base", s.base, BASES), ("interaction", s.interaction, INTERACTIONS),
                                ("columns", s.columns, COLUMN_SETS),
                                ("planar_path", s.planar_path, PLANAR_PATHS)):
        if value not in choices:
            fail(key, f"must be one of {', '.join(choices)}, not {value!r}")
    for key in ("duration_s", "rate_hz", "radius_m", "travel_m", "patch_m", "mu_k", "mu_s", "orientation_scale"):
        if not 0 < getattr(s, key) < float("inf"):
            fail(key, f"must be positive and finite, not {getattr(s, key)!r}")
    if s.samples < 20:
        fail("duration_s", f"{s.duration_s} s at {s.rate_hz} Hz gives fewer than 20 samples")
    if not (s.duration_s <= MAX_DURATION_S and s.rate_hz <= MAX_RATE_HZ and s.samples <= MAX_SAMPLES):
        fail("duration_s" if s.duration_s > MAX_DURATION_S else "rate_hz",
             f"{s.duration_s:g} s at {s.rate_hz:g} Hz: at most {MAX_DURATION_S:g} s, {MAX_RATE_HZ:g} Hz and "
             f"{MAX_SAMPLES} samples")
    for key in ("slip_deg", "rigid_drift_deg", "free_wander_deg", "rest_s", "approach_m", "approach_s",
                "release_m", "release_s", "wobble_m", "orientation_lag_s"):
        if not getattr(s, key) >= 0:
            fail(key, f"must be zero or positive, not {getattr(s, key)!r}")
    for key in ("dropout_fraction", "quaternion_flip_fraction", "quaternion_nonunit_fraction"):
        if not 0.0 <= getattr(s, key) <= 0.5:
            fail(key, f"must be between 0 and 0.5, not {getattr(s, key)!r}")
    if not (isinstance(s.glitches, (int, np.integer)) and 0 <= s.glitches <= s.samples // 10):
        fail("glitches", f"must be an integer from 0 to {s.samples // 10}, not {s.glitches!r}")
    for key in ("hinge_axis", "zero_direction", "direction", "normal", "slip_axis"):
        value = getattr(s, key)
        if value is not None and (len(value) != 3 or not np.linalg.norm(value) > 1e-9):
            fail(key, f"must be a non-zero 3-vector, not {value!r}")
    if np.linalg.norm(np.cross(unit(s.hinge_axis), unit(s.zero_direction))) < 1e-3:
        fail("zero_direction", "must not be parallel to hinge_axis")
    for key, value in dataclasses.asdict(s.noise).items():
        if not value >= 0:
            fail(f"noise.{key}", f"must be zero or positive, not {value!r}")
    if s.grip_force_N is not None and not 0 < s.grip_force_N[0] <= s.grip_force_N[1]:
        fail("grip_force_N", f"must be (low, high) with 0 < low <= high, not {s.grip_force_N!r}")
    if s.tong_quaternion is not None and (len(s.tong_quaternion) != 4
                                          or not np.linalg.norm(s.tong_quaternion) > 1e-9):
        fail("tong_quaternion", f"must be a non-zero [qx, qy, qz, qw], not {s.tong_quaternion!r}")
    if s.interaction == "slip":
        required = {"axial": s.hinge_axis, "planar": s.normal, "prismatic": s.slip_axis}[s.base]
        tong_z = start_rotation(s)[:, 2]
        if required is not None and abs(abs(unit(required) @ tong_z) - 1.0) > 1e-6:
            fail("tong_quaternion", "for slip the tong z axis (the handle) must lie along the slip "
                 "axis: the hinge axis (axial), slip_axis (prismatic) or the normal (planar)")


def start_rotation(scenario: Scenario) -> np.ndarray:
    """world_R_tong at the start (3x3)."""
    if scenario.tong_quaternion is not None:
        return Rotation.from_quat(scenario.tong_quaternion).as_matrix()
    return default_tong_rotation(scenario)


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
        from recognize.recording import recording_from_columns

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

    pose_missing = _dropout_mask(len(t), scenario.dropout_fraction, event_rng)
    wrench_missing = _dropout_mask(len(t), scenario.dropout_fraction, event_rng)
    glitch_rows = _glitch_rows(pose_missing, scenario.glitches, event_rng)
    columns = {"t": t}
    if scenario.columns == "position_only":
        position = motion.grasp_position + pose_noise_rng.normal(0, scenario.noise.position_m, (len(t), 3))
        position[glitch_rows] += _jumps(len(glitch_rows), event_rng)
        columns.update(_masked(dict(zip("xyz", position.T)), pose_missing))
    else:
        columns.update(_measured_pose(motion, geometry, scenario, glitch_rows, pose_missing,
                                      pose_noise_rng, event_rng))
    if scenario.columns == "pads":
        pads = pad_wrenches(motion.world_R_tong, wrench.force, wrench.moment, wrench.grip_force,
                            wrench.internal_friction, geometry)
        columns.update(_masked(_add_wrench_noise(pads, scenario.noise, wrench_noise_rng), wrench_missing))
    elif scenario.columns == "net_wrench":
        net = dict(zip(NET_WRENCH_COLUMNS, np.column_stack([wrench.force, wrench.moment]).T))
        columns.update(_masked(_add_wrench_noise(net, scenario.noise, wrench_noise_rng), wrench_missing))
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


def _measured_pose(motion, geometry, scenario, glitch_rows, missing, noise_rng, event_rng) -> dict:
    """Tong pose columns as a motion-capture system writes them."""
    noise = scenario.noise
    n = len(motion.grasp_position)
    grasp_in_tong = np.asarray(geometry["grasp_point"], float)
    tong_position = motion.grasp_position - motion.world_R_tong @ grasp_in_tong
    tong_position = tong_position + noise_rng.normal(0.0, noise.position_m, (n, 3))
    jitter = Rotation.from_rotvec(noise_rng.normal(0.0, np.radians(noise.orientation_deg), (n, 3)))
    tracked = tracked_orientation(np.arange(n) / scenario.rate_hz, motion.world_R_tong,
                                  scenario.orientation_lag_s, scenario.orientation_scale)
    world_q_tong = (jitter * Rotation.from_matrix(tracked)).as_quat()
    # Glitches: the tracker mislabels markers for one frame; position, orientation or both jump.
    kinds = event_rng.integers(0, 3, len(glitch_rows))  # 0: position, 1: orientation, 2: both
    jumps = _jumps(len(glitch_rows), event_rng)
    flips = Rotation.from_rotvec(unit(event_rng.normal(size=(len(glitch_rows), 3)))
                                 * np.radians(event_rng.uniform(15.0, 60.0, (len(glitch_rows), 1))))
    for k, row in enumerate(glitch_rows):
        if kinds[k] != 1:
            tong_position[row] += jumps[k]
        if kinds[k] != 0:
            world_q_tong[row] = (flips[k] * Rotation.from_quat(world_q_tong[row])).as_quat()
    world_q_tong = _file_quaternion_quirks(world_q_tong, scenario, event_rng)
    values = np.column_stack([tong_position, world_q_tong])
    return _masked(dict(zip(POSE_COLUMNS, values.T)), missing)


def _jumps(count: int, rng) -> np.ndarray:
    """Position jumps of several centimetres in random directions, ``(count, 3)``."""
    return unit(rng.normal(size=(count, 3))) * rng.uniform(0.03, 0.08, (count, 1))


def _file_quaternion_quirks(quaternions: np.ndarray, scenario: Scenario, rng) -> np.ndarray:
    """Sign flips and slightly non-unit rows, as real exporters write them."""
    q = quaternions.copy()
    n = len(q)
    q[rng.random(n) < scenario.quaternion_flip_fraction] *= -1.0
    scaled = rng.random(n) < scenario.quaternion_nonunit_fraction
    q[scaled] *= rng.uniform(0.97, 1.03, (int(scaled.sum()), 1))
    return q


def _add_wrench_noise(columns: dict, noise: Noise, rng) -> dict:
    noisy = {}
    for name, values in columns.items():
        sigma = noise.moment_Nm if name.split("_")[-1].startswith("m") else noise.force_N
        noisy[name] = values + rng.normal(0.0, sigma, len(values))
    return noisy


def _masked(columns: dict, missing: np.ndarray) -> dict:
    masked = {}
    for name, values in columns.items():
        values = np.array(values, dtype=float)
        values[missing] = np.nan
        masked[name] = values
    return masked


def _dropout_mask(n: int, fraction: float, rng) -> np.ndarray:
    """Missing rows: single samples and short runs (2-8 rows), about ``fraction`` of all."""
    missing = np.zeros(n, dtype=bool)
    target = int(round(fraction * n))
    while missing.sum() < target:
        length = 1 if rng.random() < 0.6 else int(rng.integers(2, 9))
        length = min(length, target - int(missing.sum()))
        start = int(rng.integers(0, n - length + 1))
        missing[start:start + length] = True
    return missing


def _glitch_rows(missing: np.ndarray, count: int, rng) -> np.ndarray:
    """``count`` rows, each between two valid rows that are no glitch themselves."""
    chosen: list[int] = []
    blocked = missing.copy()
    blocked[:2] = blocked[-2:] = True
    while len(chosen) < count:
        free = np.flatnonzero(~blocked[1:-1] & ~blocked[:-2] & ~blocked[2:]) + 1
        if len(free) == 0:
            raise RecognizeError(f"scenario: glitches: no room for {count} single-frame glitches")
        row = int(rng.choice(free))
        chosen.append(row)
        blocked[row - 1:row + 2] = True
    return np.array(sorted(chosen), dtype=int)


def scenario_to_dict(scenario: Scenario) -> dict:
    """JSON-ready dictionary of a scenario (inverse of :func:`scenario_from_dict`)."""
    return json.loads(json.dumps(dataclasses.asdict(scenario)))


def scenario_from_dict(data: dict) -> Scenario:
    """Scenario from :func:`scenario_to_dict`'s output (e.g. a truth file's ``scenario``)."""
    names = {f.name for f in dataclasses.fields(Scenario)}
    unknown = sorted(set(data) - names)
    if unknown:
        raise RecognizeError(f"scenario: unknown key {unknown[0]!r}")
    try:
        return Scenario(**data)
    except TypeError as error:
        raise RecognizeError(f"scenario: {error}") from None


def random_scenario(base: str, interaction: str, rng: np.random.Generator,
                    envelope: bool = False, realistic: bool = False) -> Scenario:
    """A realistic random scenario of one of the nine models.

    Nominal: random constraint geometry (vertical, horizontal and oblique axes;
    doors of 0.2-0.6 m swinging 40-100 deg, sometimes a crank turned a full
    revolution; drawers of 0.1-0.4 m; planar patches of 0.1-0.3 m), slip of
    30-90 deg on doors. ``envelope=True``: the hard operating envelope instead:
    2.5-5 s, 20-200 Hz, orientation noise up to 1 deg, force noise up to 0.5 N,
    small motions (25-40 deg swing, 6-10 cm travel, 4-10 cm patch), subtle
    slip (10-20 deg), rigid grasps drifting by 2-4 deg. ``realistic=True``
    adds what real recordings have (``recognize.simulate_phases``): an
    approach and a release of 3-8 cm along the tongs' axis (0.5-1.2 s each),
    and a slow wobble of 1-3 mm. (A camera tracker's orientation lag and
    scale, ``orientation_lag_s`` and ``orientation_scale``, are set apart: they
    belong to marker-tracked recordings, ``grasp_point_m`` zero.)
    """
    if base not in BASES:
        raise RecognizeError(f"base must be one of {', '.join(BASES)}, not {base!r}")
    if interaction not in INTERACTIONS:
        raise RecognizeError(f"interaction must be one of {', '.join(INTERACTIONS)}, not {interaction!r}")
    fields = random_constraint_fields(base, interaction, rng, envelope)
    if envelope:
        fields.update(duration_s=rng.uniform(2.5, 5.0), rate_hz=float(np.exp(rng.uniform(np.log(20), np.log(200)))),
                      noise=Noise(position_m=rng.uniform(0.5e-3, 1.0e-3), orientation_deg=rng.uniform(0.3, 1.0),
                                  force_N=rng.uniform(0.1, 0.5), moment_Nm=rng.uniform(0.005, 0.015)),
                      rigid_drift_deg=rng.uniform(2.0, 4.0), free_wander_deg=rng.uniform(10.0, 25.0))
    else:
        fields.update(duration_s=rng.uniform(4.0, 6.0), rigid_drift_deg=rng.uniform(0.0, 1.0),
                      free_wander_deg=rng.uniform(20.0, 45.0))
    if realistic:
        fields.update(approach_m=rng.uniform(0.03, 0.08), approach_s=rng.uniform(0.5, 1.2),
                      release_m=rng.uniform(0.03, 0.08), release_s=rng.uniform(0.5, 1.2),
                      wobble_m=rng.uniform(1e-3, 3e-3))
    return Scenario(base, interaction, **fields)


def toaster_door_slip() -> Scenario:
    """The built-in demonstration: a toaster-oven door opened with orientation slip.

    World z up, the user at -y. The door is hinged at the bottom about the
    horizontal x axis, its handle 0.25 m above the hinge and parallel to it; it
    swings 80 deg down towards the user while the hand turns only about 15 deg:
    the handle turns 65 deg in the grasp.
    """
    hinge, up = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    # Tongs pointing at the door (+y), tilted 15 deg down onto the handle.
    world_R_tong = rotations_about(hinge, np.radians([-15.0]))[0] @ frame_from(np.array([0.0, 1.0, 0.0]), hinge)
    return Scenario("axial", "slip", duration_s=5.0, rate_hz=200.0, hinge_axis=tuple(hinge),
                    center_m=(0.1, 0.45, 0.9), radius_m=0.25, swing_deg=80.0, zero_direction=tuple(up),
                    slip_deg=65.0, grip_force_N=(4.0, 8.0),
                    tong_quaternion=tuple(Rotation.from_matrix(world_R_tong).as_quat()))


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
