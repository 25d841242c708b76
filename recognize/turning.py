"""How the tongs turn, against the door and for the tracker.

- ``hand``: the tongs' turn against the door that tongs and door as one body
  imply (the pivot fit of ``fitting.fit_rigid_axial``), the base test's
  evidence that a door turns the hand (``base_tests.hand_score``);
- ``door_from_pose``: that door as the base arc where the tongs turned with it;
- ``allow_for_tracker``: the orientation aligned by the tracker's lag and,
  where the scale is a tracker's error, with it taken out (``recognize.tracker``);
- ``tracker_evidence``: the result's ``evidence.tracker``.

Units: s, rad, m; world frame.
"""

from __future__ import annotations

import math

import numpy as np

from recognize import fitting, tracker
from recognize.noise import ErrorLevels
from recognize.order_statistics import percentile
from recognize.robust import median
from slipkit.core.rotations import angle_between, chordal_mean, ones_vector, rotate_rows, unwrapped

# A door from pose may leave the grasp point this many times the squared distance
# of the arc from positions alone (the arc minimises that distance, the door from
# pose does not): half as much again is within what wobble, noise and what is
# left of a tracker's lag add to a hinge's one circle, while a hand slipping by a
# fifth of the door's turn implies an imaginary door whose curvature the path refuses.
POSE_DOOR_RSS_RATIO = 1.5
# The most the instrumented tongs' rotation may leave one axis (RMS, deg) for a rigid
# door's hinge to come from their pose (``rigid_hinge``): the realistic sets' tongs
# (0.3 deg of noise per axis, smoothed over 0.2 s, a grasp creeping by 0-1 deg) keep
# within 0.09-0.15 deg, the hard envelope's (up to 1 deg of noise, 2-4 deg of creep)
# leave it by 0.25-1 deg, and there the path's clean curvature pins the radius better.
PIVOT_MAX_OFF_AXIS_DEG = 0.2
# A slipping door's hinge about the slip axis (``slip_hinge``) where the tongs turn about
# it by at least this much (deg: ten times the orientation's noise over the turn leaves
# the axis within a tenth of a degree) and it lies this close to the arc's axis (deg: the
# arc's plane tilts by up to about two with wobble; a slip axis further off is no hinge's).
SLIP_HINGE_MIN_TURN_DEG = 5.0
SLIP_HINGE_MAX_TILT_DEG = 5.0


def turn(samples) -> float:
    """How far the tongs turn (rad): twice the 98th percentile of the angle
    between each orientation and their mean."""
    if samples.world_R_tong is None or not samples.has_pose.any():
        return 0.0
    A = samples.world_R_tong[samples.has_pose]
    mean = chordal_mean(A, ones_vector(len(A)))
    return 2.0 * percentile(angle_between(A, mean), 98)


def aligned(samples, measured):
    """Samples with the orientation aligned by the tracker's lag."""
    lag = measured["lag_s"]
    if not lag:
        return samples
    if _last_aligned[0] is samples and _last_aligned[1] == lag:  # ``hand`` and ``allow_for_tracker`` align the same
        return _last_aligned[2]
    step = median(samples.t[1:] - samples.t[:-1]) if len(samples.t) > 1 else 0.0
    # (a shift by less than a quarter of the row spacing changes nothing noise does not)
    result = samples.orientation_advanced(lag) if abs(lag) >= 0.25 * step else samples
    _last_aligned[:] = [samples, lag, result]
    return result


# The last ``aligned`` (samples, lag, result): the samples held, so that ``is`` cannot match another.
_last_aligned: list = [None, None, None]


def allow_for_tracker(samples, measured, arc, noise, extent, settings):
    """Samples with the orientation aligned by the tracker's lag and, where
    the scale is a tracker's error, with that error taken out
    (``recognize.tracker``), and the error levels for them."""
    samples = aligned(samples, measured)
    if tracker.within_tolerance(measured, settings):
        rows = samples.has_pose
        world_R_tong = samples.world_R_tong.copy()
        angle = unwrapped(arc.coordinate(samples.position[rows]))
        world_R_tong[rows] = tracker.corrected(world_R_tong[rows], angle, arc.axis, measured["scale"])
        samples = samples.with_orientation(world_R_tong, samples.quaternion)
    return samples, ErrorLevels.from_noise(noise, extent, turn(samples), settings)


def hand(samples, arc, noise, levels, settings):
    """The tongs' turn against the door (``recognize.tracker.measure``, with
    that door as ``hinge`` and its ``radius_m``), or None without orientation.

    The door is the one tongs and door as one body imply
    (``fitting.fit_rigid_axial``: the hinge from pose, so a short arc's loose
    radius does not spoil the angle) when it keeps the grasp point about as
    close as the arc from positions alone does (squared distances at most
    ``POSE_DOOR_RSS_RATIO`` times the arc's): a hand that slips implies an
    imaginary larger door, whose curvature the positions refuse. Otherwise it
    is the arc.
    """
    if samples.world_R_tong is None or np.count_nonzero(samples.has_pose) < 10:
        return None
    rows = samples.has_pose
    r = samples.position[rows]
    lagged = measure_turn(samples, arc, settings)  # the lag first: a rigid body needs pose at one time
    lag_free = aligned(samples, lagged) if lagged is not None else samples
    pivot = fitting.fit_rigid_axial(r, lag_free.world_R_tong[rows], np.ones(np.count_nonzero(rows)),
                                    max(noise.position_m, 1e-5), levels.orientation_rad, settings.irls_iterations)
    rss_pivot = float(((pivot[0].arc.closest_point(r) - r) ** 2).sum())
    rss_arc = float(((arc.closest_point(r) - r) ** 2).sum())
    hinge = pivot[0].arc if rss_pivot <= POSE_DOOR_RSS_RATIO * rss_arc else arc
    measured = measure_turn(samples, hinge, settings) if hinge is not arc else lagged
    if measured is None:
        return None
    return {**measured, "radius_m": float(hinge.radius), "hinge": hinge, "pivot": pivot, "on_arc": lagged}


def tongs_own_orientation(samples) -> bool:
    """Whether the orientation is the instrumented tongs' own: the recording
    carries the pads' (or the net) wrench, so its pose is the tongs' rigid
    body, tracked with the pads' frame. Such an orientation turns exactly as
    the tongs do (noise and the grasp's own drift apart); a marker seen by a
    camera (pose only) may report its rotation scaled by a few percent
    (``recognize.tracker``), which would scale a door's radius with it."""
    return bool(samples.has_wrench.any())


def rigid_hinge(pivot, arc, poses, weights):
    """The rigid door's hinge (a circle): the one tongs and door as one body
    imply (``pivot``, a ``RigidAxial`` from ``fitting.fit_rigid_axial``) where
    the orientation is the tongs' own and turns about one axis; otherwise the
    circle closest to the positions about the axis the tongs' rotation gives.

    The physics: a hand that holds the handle rigidly turns with the door, so
    the tongs' rotation measures the door's angle directly, and the pivot
    least squares (paper eq. 1) pins the centre by the chords between poses.
    The positions alone pin it by the path's curvature, which a slow wobble
    of the hand bends (a bow of the wobble's size on the sagitta
    ``R (1 - cos(Δ/2))``, and a slow wobble does not average out): on rigid
    doors with 1-3 mm of it (``random_scenario(realistic=True)``, seeds
    7000-7059) the circle from positions about the pivot's axis is 3.8 mm from
    the true centre in the median and 13 mm at the 90th percentile, and the
    door's angle about it (the rigid hand's turn in a plan) 0.54 deg off in
    the median, above 1 deg on 19 of 60; the pivot's hinge 2.0 and 6.0 mm,
    0.21 deg, above 1 deg on 2.

    The tongs' angle is the door's only where nothing else turns them. A
    camera's marker may report its rotation scaled by a few percent
    (``recognize.tracker``), which scales the pivot's radius by as much: only
    the instrumented tongs' orientation (with their pads) is taken. Noise and
    a grasp that creeps in the hand turn the tongs off the hinge's one axis:
    the pivot is used while their RMS angle off it (``off_axis_rms``) stays
    within ``PIVOT_MAX_OFF_AXIS_DEG``. (A creep that follows the door's own
    progress composes with the door's turn into a turn about one tilted axis
    and does not show: a creep of D over a swing Δ then scales the radius by D/Δ.)
    ``poses``: the samples with pose; ``weights``: theirs."""
    axis = pivot.arc.axis if pivot.arc.axis @ arc.axis >= 0 else -pivot.arc.axis
    r = poses.position
    if tongs_own_orientation(poses) and off_axis_rms(poses, pivot) <= math.radians(PIVOT_MAX_OFF_AXIS_DEG):
        return fitting.arc_from(r, weights, pivot.arc.center, axis, pivot.arc.radius)
    # About the axis the tongs' rotation gives: a path of a few tens of degrees
    # with wobble tilts the arc's plane by degrees, the tongs' rotation by less than one.
    return fitting.arc_about(r, weights, axis)


def slip_hinge(slip, arc, poses, weights):
    """The slipping door's hinge: the circle closest to the positions about the
    world axis the handle slips about (``slip``, a ``SlipAxis``), where the
    tongs turn about it by at least ``SLIP_HINGE_MIN_TURN_DEG`` and it lies
    within ``SLIP_HINGE_MAX_TILT_DEG`` of the arc's own axis; otherwise ``arc``.

    The physics: the handle is carried about the hinge, so the one world axis
    it can slip about is parallel to the hinge, and the tongs, turning with
    the handle less its slip, turn about that axis too. Their rotation gives
    the direction as precisely as the orientation is measured, while the arc's
    plane tilts with the hand's slow wobble: on slip doors with 1-3 mm of it
    (``random_scenario(realistic=True)``, seeds 7000-7059) the arc's axis is
    0.59 deg from the true hinge in the median, the slip axis 0.09 deg, and
    the circle about it keeps closer to the true one (largest distance over
    the demonstration 1.18 -> 0.95 mm median). A hand that barely turns
    leaves the axis undetermined; an axis far from the arc's is not a door's
    slip. ``poses``: the samples with pose; ``weights``: theirs."""
    axis = slip.world_axis if slip.world_axis @ arc.axis >= 0 else -slip.world_axis
    if math.degrees(math.acos(min(float(axis @ arc.axis), 1.0))) > SLIP_HINGE_MAX_TILT_DEG:
        return arc
    turned = tracker.turn_about(poses.world_R_tong, axis)
    if turned.max() - turned.min() < math.radians(SLIP_HINGE_MIN_TURN_DEG):  # (np.ptp's wrapper: 10 us)
        return arc
    return fitting.arc_about(poses.position, weights, axis)


def off_axis_rms(poses, pivot) -> float:
    """RMS angle (rad) between the ``pivot`` door's hinge axis and the tong-frame
    axis that door keeps on it, over ``poses``: how far the tongs' rotation
    leaves one axis."""
    tong_axis = pivot.door_R_tong.T @ pivot.arc.axis
    cosine = np.minimum(rotate_rows(poses.world_R_tong, tong_axis) @ pivot.arc.axis, 1.0)
    squares = np.arccos(np.maximum(cosine, -1.0)) ** 2
    return math.sqrt(float(squares.sum()) / squares.size)  # (np.mean: this sum and division, behind a wrapper)


def door_from_pose(parts, decision, turned):
    """The base parts with the arc replaced by the door ``turned`` (from ``hand``) was measured
    against where the tongs turned with it (the base test's hand score): a
    short arc's radius and centre from positions alone are loose, the tongs'
    rotation pins them."""
    score = decision.statistics["line_vs_arc"].get("hand_score")
    if decision.base != "axial" or turned is None or score is None or score <= 0:
        return parts
    return {**parts, "axial": turned["hinge"]}


def measure_turn(samples, arc, settings):
    """The tracker's orientation against the arc's rotation, or None off a door."""
    if arc is None or np.count_nonzero(samples.has_pose) < 10:
        return None
    rows = samples.has_pose
    angle = unwrapped(arc.coordinate(samples.position[rows]))
    return tracker.measure(samples.t[rows], angle, samples.world_R_tong[rows], arc.axis, settings)


def tracker_evidence(measured, p_turn, noise):
    """``evidence.tracker`` of the result: what ``recognize.tracker`` measured
    (None entries off a door), the interaction probabilities from the tongs'
    turn (``probabilities``, None where the turn says nothing) and the
    orientation's own noise (rad)."""
    if noise.orientation_rad is None:
        return None
    entry = dict(measured) if measured is not None else {
        "lag_s": None, "scale": None, "bias_rad": None, "residual_rad": None, "departure_p95_rad": None,
        "door_turn_rad": None}
    entry["probabilities"] = p_turn
    entry["orientation_noise_rad"] = noise.orientation_rad
    return entry
