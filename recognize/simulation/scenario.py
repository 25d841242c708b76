"""What a simulated tong demonstration shows: the :class:`Scenario` (constraint,
interaction, timing, noise, file quirks), its checks, its JSON form, and the
scenarios the benchmarks and demos draw (:func:`random_scenario`,
:func:`toaster_door_slip`).

Units are SI; angles in names ending ``_deg`` are degrees. Vectors are in the
world (motion-capture) frame. The tongs are the contract's default geometry:
grasp point 0.2 m along tong x, pads 0.025 m either side along tong y, the
handle's axis along tong z.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from recognize.exceptions import RecognizeError
from recognize.simulation.motion import default_tong_rotation, frame_from, random_constraint_fields, rotations_about
from slipkit.core.rotations import unit
from slipkit.core.vocabulary import BASES, INTERACTIONS, MU_K_MEAN

COLUMN_SETS = ("pads", "net_wrench", "pose_only", "position_only")
PLANAR_PATHS = ("circle", "figure8", "wipe")

#: Largest simulated recording: an hour, 10 kHz, a million samples (about 200 MB of CSV).
MAX_DURATION_S = 3600.0
MAX_RATE_HZ = 10_000.0
MAX_SAMPLES = 1_000_000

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
    rail_bend_deg: float = 0.0                  # prismatic: the rail bends sideways by this much over the travel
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
    # what real recordings have (recognize.simulation.phases); duration_s is the engaged part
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
    for key in ("slip_deg", "rigid_drift_deg", "free_wander_deg", "rest_s", "approach_m", "approach_s", "rail_bend_deg",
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
    adds what real recordings have (``recognize.simulation.phases``): an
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
