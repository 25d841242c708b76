"""Thresholds, priors and iteration counts of recognition, with their defaults.

The paper leaves the measurement-error levels (r_SE, f_SE, q_SE, n_SE) to
"the estimated error of the system (DAQ and mechanical tolerances)". Here each
is built from the noise measured on the recording itself (``recognize.noise``)
times a number of standard deviations, combined with a floor or tolerance for
what noise does not show (marker resolution, tong flex, grasp compliance).
Every field can be set from the command line (``slipkit recognize --set
KEY=VALUE``) or the API.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from recognize.exceptions import RecognizeError
from slipkit.core.vocabulary import MU_K_MEAN


@dataclass(frozen=True)
class Range:
    """The values a setting may take: from ``low`` to ``high``, each end in or out."""

    low: float
    high: float
    low_open: bool = False
    high_open: bool = False

    def holds(self, value: float) -> bool:
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below and value < float("inf")

    def __str__(self) -> str:
        return f"{'(' if self.low_open else '['}{self.low:g}, {self.high:g}{')' if self.high_open else ']'}"


@dataclass(frozen=True)
class Settings:
    # Position error level r_SE = hypot(position_sigmas * sigma_r, tolerance), where
    # tolerance = max(position_floor_m, position_tolerance_fraction * extent of the motion):
    # real mechanisms are not perfect lines and circles (hinge play, rails, grasp compliance).
    position_sigmas: float = 3.5
    position_floor_m: float = 0.5e-3
    position_tolerance_fraction: float = 0.02
    # Orientation error level q_SE = hypot(orientation_sigmas * sigma_q, tolerance), where
    # tolerance = max(orientation_tolerance_deg, orientation_tolerance_fraction * how far the
    # tongs turn): grasp compliance lets a "rigid" grasp drift a little, and trackers err
    # more the farther a body turns.
    orientation_sigmas: float = 3.5
    orientation_tolerance_deg: float = 2.5
    orientation_tolerance_fraction: float = 0.05
    # Force residual E_f (a ratio) counts when above force_ratio and above the
    # force noise: |residual| > max(force_ratio |f|, force_sigmas * sigma_f).
    force_ratio: float = 0.15
    force_sigmas: float = 3.5
    # Moment error level n_SE = hypot(moment_sigmas * sigma_n, moment_tolerance_Nm).
    moment_sigmas: float = 3.5
    moment_tolerance_Nm: float = 0.03
    # Length (m) that turns moments into forces when wrenches are split into
    # reaction, friction and residual parts (a metric on the wrench space).
    wrench_length_m: float = 0.1
    # Fraction of samples an interaction model may exceed its error levels by
    # chance (tracker bursts, outliers): its counts are taken in excess of it.
    outlier_fraction: float = 0.1
    # An interaction model must miss this many standard deviations of the count
    # difference (sign-test like) more poses than another to lose to it.
    base_margin_sigmas: float = 2.0
    # Base tests (recognize.base_tests): the arc beats the line when the line is
    # rejected at arc_test_alpha against white noise, the arc's sagitta exceeds
    # arc_sagitta_ratio times its slow residual; the plane beats the 1-DoF path when the median
    # in-plane distance from the path exceeds planar_width_ratio times the median
    # distance off the plane and planar_width_fraction of the motion's extent.
    # A hinge is no wider than hinge_max_radius_m: doors, flaps and lids are at most
    # about 1.2 m wide, while a drawer's rail bent by 4-7 deg over 0.3-0.45 m of travel
    # has a radius of 2.5-6 m (a bent rail, not a hinge). Where there is orientation,
    # tongs that turn with the arc (a scale within tracker_scale_tolerance of one over
    # at least hand_turn_min_deg) show a door in place of the sagitta: a door turns
    # the hand, a drawer does not. The sagitta must beat 3.5 slow residuals: a slow
    # wobble's bow over a pull reaches two or three times its RMS, and without the
    # former 12 deg minimum turn nothing else stops a wobbling 15 cm drawer's bow of
    # 0.9 m radius (simulated, realistic position-only set of benchmarks/calibration.py).
    arc_test_alpha: float = 1e-3
    arc_sagitta_ratio: float = 3.5
    hinge_max_radius_m: float = 1.5
    # ... and whose curvature is one circle's: two straight strokes fit no more than
    # arc_kink_ratio times better (squared distance) than the arc.
    arc_kink_ratio: float = 2.0
    hand_turn_min_deg: float = 5.0
    planar_width_ratio: float = 3.0
    planar_width_fraction: float = 0.08
    # The engaged part (recognize.engaged): gripped while the squeeze exceeds
    # engaged_grip_fraction of the demonstration's 75th-percentile squeeze,
    # engaged_grip_sigmas times the grip-force noise and engaged_min_grip_N; on the
    # path while within engaged_sigmas robust deviations of the fit (at least r_SE);
    # interruptions shorter than engaged_gap_s do not end it.
    engaged_grip_fraction: float = 0.25
    engaged_grip_sigmas: float = 5.0
    engaged_min_grip_N: float = 0.5
    engaged_sigmas: float = 4.0
    engaged_gap_s: float = 0.3
    # An approach (release) is a stroke of engaged_stroke_min_m to engaged_stroke_max_m
    # of net travel that ends (starts) in a pause of engaged_pause_min_s at a speed
    # below engaged_pause_fraction of the 90th-percentile speed: the tongs close (open).
    engaged_stroke_min_m: float = 0.02
    engaged_stroke_max_m: float = 0.1
    engaged_pause_fraction: float = 0.2
    engaged_pause_min_s: float = 0.1
    # Tracker (recognize.tracker): lags searched up to tracker_max_lag_s; a
    # rotation scale within tracker_scale_tolerance of one is the tracker's error
    # (issue 7 reports camera-tracked doors departing 6-10 deg over 54-94 deg of turn,
    # 11-19 %; the subtlest simulated slip, 10 deg over 40 deg, is a scale of 0.75).
    tracker_max_lag_s: float = 0.15
    tracker_scale_tolerance: float = 0.15
    # Confidence (recognize.confidence): each decision's margin becomes the probability
    # that its runner-up is right by a curve calibrated on simulated sets with the
    # real-world phenomena (benchmarks/calibration.py, never the benchmark's own sets);
    # a result is ambiguous when a runner-up is more probable than ambiguous_probability
    # (a risk of one in ten is worth a look before a robot replays it), and on every tie.
    ambiguous_probability: float = 0.1
    # A rigid axial model whose hinge centre is farther than this fraction of the
    # radius from the base arc's centre is not the rigid model of that base.
    rigid_centre_tolerance_fraction: float = 0.25
    # Kinetic-friction evidence (paper §IV-B).
    mu_k: float = MU_K_MEAN
    prior_rigid: float = 0.625
    prior_slip: float = 1.0
    prior_free: float = 1.0
    # Fitting (recognize.fitting): iterations of each IRLS fit; a bounded count keeps
    # recognition's time per recording bounded.
    irls_iterations: int = 10
    # Glitches (recognize.noise.glitch_mask): a sample that jumps away from both
    # neighbours by more than glitch_sigmas noise deviations and the floor is a
    # single-frame tracker error (the floors keep a quiet recording's real motion in).
    glitch_sigmas: float = 8.0
    glitch_position_floor_m: float = 0.01
    glitch_orientation_floor_deg: float = 8.0
    # Velocities (recognize.evidence) are differences over this window: longer than
    # the noise, shorter than the motion's changes.
    velocity_window_s: float = 0.1
    # Force evidence is used only while the grasp point moves faster than
    # min_speed_m_s and speed_sigmas times the velocity noise (direction known).
    min_speed_m_s: float = 0.01
    speed_sigmas: float = 8.0
    # Residuals are taken on the recording smoothed over this window (recognize.smoothing).
    smoothing_window_s: float = 0.2
    # Smallest motion (m) that counts as moving, and as a multiple of noise.
    min_motion_m: float = 0.005
    min_motion_sigmas: float = 10.0

    def __post_init__(self):
        """Refuse settings outside their :data:`RANGES`, or that leave recognition nothing
        to decide by (one line each)."""
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            valid = RANGES.get(f.name, _NON_NEGATIVE)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not valid.holds(value):
                raise RecognizeError(f"setting '{f.name}': must be a finite number in {valid}, got {value!r}",
                                     key=f.name)
        if self.engaged_stroke_min_m > self.engaged_stroke_max_m:
            raise RecognizeError(f"settings 'engaged_stroke_min_m', 'engaged_stroke_max_m': the shortest stroke "
                                 f"{self.engaged_stroke_min_m:g} m is longer than the longest "
                                 f"{self.engaged_stroke_max_m:g} m", key="engaged_stroke_min_m")
        if not self.prior_rigid + self.prior_slip + self.prior_free > 0:
            raise RecognizeError("settings 'prior_rigid', 'prior_slip', 'prior_free': at least one must be "
                                 "positive (all zero leave nothing to choose)", key="prior_rigid")
        # An error level of zero counts every sample as a misfit: each level needs
        # a noise multiple or a tolerance.
        for level, names in (("position", ("position_sigmas", "position_floor_m", "position_tolerance_fraction")),
                             ("orientation", ("orientation_sigmas", "orientation_tolerance_deg",
                                              "orientation_tolerance_fraction")),
                             ("moment", ("moment_sigmas", "moment_tolerance_Nm"))):
            if not any(getattr(self, name) > 0 for name in names):
                raise RecognizeError(f"settings {', '.join(repr(n) for n in names)}: all zero make the {level} "
                                     "error level zero; give at least one a positive value", key=names[0])

    @property
    def mu_k_sigma(self) -> float:
        """Spread of the slip and free friction curves: the paper's mu_k / 6."""
        return self.mu_k / 6.0

    def replaced(self, assignments: dict[str, str]) -> "Settings":
        """A copy with fields set from ``{"name": "text"}`` (command-line form)."""
        fields = {f.name: f for f in dataclasses.fields(self)}
        values = {}
        for name, text in assignments.items():
            if name not in fields:
                raise RecognizeError(f"unknown setting '{name}' (known: {', '.join(fields)})")
            kind = int if fields[name].type in (int, "int") else float
            try:
                values[name] = kind(text)
            except ValueError:
                raise RecognizeError(f"setting '{name}': not a {'whole ' if kind is int else ''}number: {text!r}",
                                     key=name) from None
        return dataclasses.replace(self, **values)

    def to_dict(self) -> dict:
        """Every setting by name (the result's ``settings``)."""
        # Every field is a plain number (``__post_init__``): no deep copy as ``asdict`` makes.
        values = self.__dict__
        return {name: values[name] for name in _FIELD_NAMES}


_FIELD_NAMES = tuple(f.name for f in dataclasses.fields(Settings))
_NON_NEGATIVE = Range(0.0, float("inf"), high_open=True)  # a setting without a range of its own
_SIGMAS = Range(0.0, 100.0)  # noise multiples: beyond 100 no sample ever counts
_FRACTION = Range(0.0, 1.0)
_RATIO = Range(0.0, 100.0)
_SECONDS = Range(0.0, 60.0)
_POSITIVE_SECONDS = Range(0.0, 10.0, low_open=True)
_METRES = Range(0.0, 10.0)

#: The valid range of every setting (``slipkit recognize --set`` says it when refused).
RANGES = {
    "position_sigmas": _SIGMAS, "position_floor_m": Range(0.0, 1.0), "position_tolerance_fraction": _FRACTION,
    "orientation_sigmas": _SIGMAS, "orientation_tolerance_deg": Range(0.0, 90.0),
    "orientation_tolerance_fraction": _FRACTION,
    "force_ratio": Range(0.0, 10.0), "force_sigmas": _SIGMAS,
    "moment_sigmas": _SIGMAS, "moment_tolerance_Nm": Range(0.0, 100.0),
    "wrench_length_m": Range(0.0, 10.0, low_open=True),
    # Counts in excess of every sample would make every model fit.
    "outlier_fraction": Range(0.0, 1.0, high_open=True),
    "base_margin_sigmas": _SIGMAS,
    # A significance level: 0 never rejects the line, 1 always does (and divides by zero).
    "arc_test_alpha": Range(0.0, 0.5, low_open=True),
    "arc_sagitta_ratio": _RATIO, "hinge_max_radius_m": Range(0.0, 100.0, low_open=True),
    "arc_kink_ratio": Range(0.0, 1e3, low_open=True), "hand_turn_min_deg": Range(0.0, 360.0),
    "planar_width_ratio": _RATIO, "planar_width_fraction": _FRACTION,
    "engaged_grip_fraction": _FRACTION, "engaged_grip_sigmas": _SIGMAS, "engaged_min_grip_N": Range(0.0, 1e3),
    "engaged_sigmas": Range(0.0, 100.0, low_open=True), "engaged_gap_s": _SECONDS,
    "engaged_stroke_min_m": _METRES, "engaged_stroke_max_m": _METRES,
    "engaged_pause_fraction": _FRACTION, "engaged_pause_min_s": _SECONDS,
    "tracker_max_lag_s": Range(0.0, 10.0), "tracker_scale_tolerance": Range(0.0, 1.0, high_open=True),
    # A probability that the runner-up is right: 0 calls every result ambiguous, 1 none.
    "ambiguous_probability": Range(0.0, 1.0, low_open=True, high_open=True),
    "rigid_centre_tolerance_fraction": Range(0.0, 10.0),
    "mu_k": Range(0.0, 10.0, low_open=True),
    "prior_rigid": Range(0.0, 1e6), "prior_slip": Range(0.0, 1e6), "prior_free": Range(0.0, 1e6),
    "irls_iterations": Range(1, 1000),
    "glitch_sigmas": Range(0.0, 1e3, low_open=True), "glitch_position_floor_m": _METRES,
    "glitch_orientation_floor_deg": Range(0.0, 180.0),
    "velocity_window_s": _POSITIVE_SECONDS, "min_speed_m_s": _METRES, "speed_sigmas": _SIGMAS,
    "smoothing_window_s": _POSITIVE_SECONDS,
    "min_motion_m": _METRES, "min_motion_sigmas": Range(0.0, 1e3),
}
