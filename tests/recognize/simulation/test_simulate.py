"""Tests of the tong-demonstration simulator against geometry and statics
computed here, independently of the simulator's own code."""

from __future__ import annotations

import csv
import dataclasses
import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from recognize.exceptions import RecognizeError
from recognize.simulation.scenario import Noise, Scenario, random_scenario, scenario_from_dict, toaster_door_slip
from recognize.simulation.simulate import simulate, write_demonstration
from slipkit.cli import main as slipkit
from slipkit.core import files as output_module
from slipkit.core.vocabulary import BASES, INTERACTIONS

MODELS = [(b, i) for b in BASES for i in INTERACTIONS]
QUIET = Noise(position_m=0.0, orientation_deg=0.0, force_N=0.0, moment_Nm=0.0)
GRASP_IN_TONG = np.array([0.2, 0.0, 0.0])
HANDLE_RADIUS_M = 0.025


def nominal(base, interaction, seed, **changes):
    scenario = random_scenario(base, interaction, np.random.default_rng(seed))
    return dataclasses.replace(scenario, **changes)


def stack(columns, names):
    return np.column_stack([columns[name] for name in names])


def tong_rotations(columns):
    """world_R_tong from the quaternion columns (any sign, any norm)."""
    q = stack(columns, ("qx", "qy", "qz", "qw"))
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    return Rotation.from_quat(q).as_matrix()


def grasp_points(columns):
    return stack(columns, "xyz") + tong_rotations(columns) @ GRASP_IN_TONG


def distance_to_constraint(points, truth):
    p = truth["parameters"]
    if truth["base"] == "axial":
        axis, offset = np.array(p["axis"]), points - np.array(p["center"])
        along = offset @ axis
        across = np.linalg.norm(offset - np.outer(along, axis), axis=1)
        return np.hypot(along, across - p["radius"])
    if truth["base"] == "prismatic":
        direction, offset = np.array(p["direction"]), points - np.array(p["origin"])
        return np.linalg.norm(offset - np.outer(offset @ direction, direction), axis=1)
    return np.abs((points - np.array(p["origin"])) @ np.array(p["normal"]))


def door_angles(points, truth):
    """Unwrapped angle of the grasp point about the hinge from its first position."""
    p = truth["parameters"]
    axis, offset = np.array(p["axis"]), points - np.array(p["center"])
    e0 = offset[0] - (offset[0] @ axis) * axis
    e0 /= np.linalg.norm(e0)
    return np.unwrap(np.arctan2(offset @ np.cross(axis, e0), offset @ e0))


def turn_about(world_R_tong, axis):
    """Unwrapped rotation (rad) of the tongs about a fixed ``axis`` since the first sample,
    from the angle of the tong x axis in the plane perpendicular to ``axis``."""
    x = world_R_tong[:, :, 0]
    reference = world_R_tong[0, :, 0] - (world_R_tong[0, :, 0] @ axis) * axis
    reference /= np.linalg.norm(reference)
    return np.unwrap(np.arctan2(x @ np.cross(axis, reference), x @ reference))


def pad_formula(columns, geometry, axis_key):
    """Eq. kinetic1: F_c = 1/2 (|F_L.x_L| + |F_R.x_R| - |F_L.x_L + F_R.x_R|)."""
    a, b = (stack(columns, [f"{side}_f{k}" for k in "xyz"]) @ np.array(geometry[side][axis_key])
            for side in ("left", "right"))
    return 0.5 * (np.abs(a) + np.abs(b) - np.abs(a + b))


def net_wrench_from_pads(columns, geometry):
    """World net force and moment about the grasp point, summed from the pad readings."""
    world_R_tong = tong_rotations(columns)
    force, moment = np.zeros((len(columns["t"]), 3)), np.zeros((len(columns["t"]), 3))
    for side in ("left", "right"):
        tong_R_pad = Rotation.from_quat(geometry[side]["quaternion"]).as_matrix()
        f = stack(columns, [f"{side}_f{k}" for k in "xyz"]) @ tong_R_pad.T
        m = stack(columns, [f"{side}_m{k}" for k in "xyz"]) @ tong_R_pad.T
        lever = np.array(geometry[side]["position"]) - np.array(geometry["grasp_point"])
        force += f
        moment += m + np.cross(lever, f)
    return (np.einsum("nij,nj->ni", world_R_tong, force), np.einsum("nij,nj->ni", world_R_tong, moment))


def angular_velocity(world_R, t):
    """World angular velocity from finite differences of the rotation matrices."""
    dR = np.gradient(world_R, t, axis=0)
    W = dR @ np.swapaxes(world_R, 1, 2)
    return np.column_stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]])


@pytest.mark.parametrize("base,interaction", MODELS)
def test_grasp_point_lies_on_the_true_constraint(base, interaction):
    scenario = nominal(base, interaction, seed=11)
    demo = simulate(scenario, seed=5)
    exact = distance_to_constraint(demo.signals["grasp_position"], demo.truth)
    assert exact.max() < 1e-9
    # Measured: mocap noise on the tong pose, amplified through the 0.2 m lever arm.
    sigma = np.hypot(scenario.noise.position_m, 0.2 * np.radians(scenario.noise.orientation_deg))
    dofs = 1 if base == "planar" else 2
    rms = np.sqrt(np.mean(distance_to_constraint(grasp_points(demo.columns), demo.truth) ** 2))
    assert 0.3 * sigma < rms < 1.5 * np.sqrt(dofs) * sigma
    # The motion covers what the scenario asks for.
    points = demo.signals["grasp_position"]
    if base == "axial":
        assert abs(door_angles(points, demo.truth)[-1]) == pytest.approx(abs(np.radians(scenario.swing_deg)), rel=1e-6)
    elif base == "prismatic":
        assert np.linalg.norm(points[-1] - points[0]) == pytest.approx(scenario.travel_m, rel=1e-6)
    else:  # a real 2-D path, not a line: it must not look prismatic
        in_plane = (points - points[0]) @ np.array(demo.truth["parameters"]["plane_axes"]).T
        spread = np.linalg.svd(in_plane - in_plane.mean(axis=0), compute_uv=False) / np.sqrt(len(points))
        assert spread[1] > 0.1 * scenario.patch_m


@pytest.mark.parametrize("base", BASES)
def test_slip_axis_is_fixed_and_the_handle_turns_by_slip_deg(base):
    scenario = nominal(base, "slip", seed=3)
    demo = simulate(scenario, seed=8)
    slip_axis = np.array(demo.truth["parameters"]["slip_axis"])
    exact_z = demo.signals["world_R_tong"][:, :, 2]
    assert np.abs(exact_z @ slip_axis).min() > 1 - 1e-12
    measured_z = tong_rotations(demo.columns)[:, :, 2]
    deviation = np.arccos(np.clip(np.abs(measured_z @ slip_axis), 0, 1))
    assert np.sqrt(np.mean(deviation**2)) < 2.0 * np.radians(scenario.noise.orientation_deg)
    # Handle rotation in the grasp = door angle minus tong rotation about the (parallel) axis.
    tong_turn = turn_about(demo.signals["world_R_tong"], slip_axis)
    if base == "axial":
        axis = np.array(demo.truth["parameters"]["axis"])
        handle_turn = door_angles(demo.signals["grasp_position"], demo.truth) * (axis @ slip_axis)
    else:
        handle_turn = np.zeros_like(tong_turn)
    assert abs(handle_turn[-1] - tong_turn[-1]) == pytest.approx(np.radians(scenario.slip_deg), rel=1e-6)
    # The same from the noisy recording, averaging the rests at both ends.
    noisy_turn = turn_about(tong_rotations(demo.columns), slip_axis)
    noisy_handle = (door_angles(grasp_points(demo.columns), demo.truth) * (axis @ slip_axis)
                    if base == "axial" else np.zeros_like(noisy_turn))
    relative = noisy_handle - noisy_turn
    assert abs(relative[-10:].mean() - relative[:10].mean()) == pytest.approx(np.radians(scenario.slip_deg),
                                                                              abs=np.radians(1.0))


def test_axial_slip_keeps_most_of_the_hand_orientation():
    scenario = nominal("axial", "slip", seed=21)
    demo = simulate(scenario, seed=2)
    axis = np.array(demo.truth["parameters"]["axis"])
    swing = abs(door_angles(demo.signals["grasp_position"], demo.truth)[-1])
    hand = abs(turn_about(demo.signals["world_R_tong"], axis)[-1])
    assert hand == pytest.approx(swing - np.radians(scenario.slip_deg), abs=1e-6)


def test_rigid_axial_tongs_turn_with_the_door():
    scenario = nominal("axial", "rigid", seed=4, rigid_drift_deg=0.0)
    demo = simulate(scenario, seed=1)
    axis = np.array(demo.truth["parameters"]["axis"])
    theta = door_angles(demo.signals["grasp_position"], demo.truth)
    world_R = demo.signals["world_R_tong"]
    expected = Rotation.from_rotvec(np.outer(theta, axis)).as_matrix() @ world_R[0]
    assert np.abs(world_R - expected).max() < 1e-9
    # A drifting grasp departs from the door's rotation by about the drift, no more.
    drifting = simulate(dataclasses.replace(scenario, rigid_drift_deg=3.0), seed=1)
    expected = Rotation.from_rotvec(np.outer(theta, axis)).as_matrix() @ drifting.signals["world_R_tong"][0]
    departure = Rotation.from_matrix(np.swapaxes(expected, 1, 2) @ drifting.signals["world_R_tong"]).magnitude()
    assert np.degrees(departure.max()) == pytest.approx(3.0, abs=0.2)


@pytest.mark.parametrize("base", BASES)
def test_pad_formula_gives_grip_force_and_kinetic_friction_while_slipping(base):
    scenario = nominal(base, "slip", seed=6, noise=QUIET)
    demo = simulate(scenario, seed=4)
    columns, geometry, s = demo.columns, demo.geometry, demo.signals
    grip, friction = pad_formula(columns, geometry, "grip_axis"), pad_formula(columns, geometry, "friction_axis")
    # The formula keeps the smaller of the two pads' internal loads: N minus half the
    # external load along that axis (tong y for grip, tong x for friction).
    tong_force = np.einsum("nji,nj->ni", s["world_R_tong"], s["force_N"])
    assert grip == pytest.approx(s["grip_force_N"] - 0.5 * np.abs(tong_force[:, 1]), abs=1e-9)
    slipping = np.abs(s["handle_slip_rate_rad_s"]) > np.radians(4.0)
    assert slipping.mean() > 0.3
    expected = np.maximum(scenario.mu_k * s["grip_force_N"] - 0.5 * np.abs(tong_force[:, 0]), 0.0)
    assert friction[slipping] == pytest.approx(expected[slipping], abs=2e-3 * s["grip_force_N"].max())
    # With sensor noise: mu_k = F_f / F_g sits near the kinetic friction coefficient,
    # lowered only by the external load along the pads that eq. kinetic1 subtracts.
    noisy = simulate(dataclasses.replace(scenario, noise=Noise()), seed=4).columns
    ratio = pad_formula(noisy, geometry, "friction_axis") / pad_formula(noisy, geometry, "grip_axis")
    assert np.median(ratio[slipping]) == pytest.approx(np.median((friction / grip)[slipping]), abs=0.03)
    assert 0.35 < np.median(ratio[slipping]) < 0.75
    # Adding back the external halves recovers mu_k itself, sample by sample.
    internal = (friction + 0.5 * np.abs(tong_force[:, 0])) / (grip + 0.5 * np.abs(tong_force[:, 1]))
    assert internal[slipping] == pytest.approx(scenario.mu_k, rel=1e-3)
    assert np.median(pad_formula(noisy, geometry, "grip_axis") / s["grip_force_N"]) > 0.75


@pytest.mark.parametrize("base", ("axial", "prismatic"))
def test_friction_ratio_is_small_for_free_and_below_static_for_rigid(base):
    free = simulate(nominal(base, "free", seed=9), seed=3)
    ratio = pad_formula(free.columns, free.geometry, "friction_axis") / pad_formula(free.columns, free.geometry, "grip_axis")
    assert 0.02 < np.median(ratio) < 0.2
    rigid_scenario = nominal(base, "rigid", seed=9, noise=QUIET)
    rigid = simulate(rigid_scenario, seed=3)
    ratio = (pad_formula(rigid.columns, rigid.geometry, "friction_axis")
             / pad_formula(rigid.columns, rigid.geometry, "grip_axis"))
    assert ratio.max() < rigid_scenario.mu_s


@pytest.mark.parametrize("base,interaction", MODELS)
def test_net_wrench_obeys_the_constraint_statics(base, interaction):
    scenario = nominal(base, interaction, seed=13, noise=QUIET)
    demo = simulate(scenario, seed=7)
    s, p = demo.signals, demo.truth["parameters"]
    force, moment = net_wrench_from_pads(demo.columns, demo.geometry)
    assert force == pytest.approx(s["force_N"], abs=1e-6)
    assert moment == pytest.approx(s["moment_Nm"], abs=1e-6)
    t, points = s["t"], s["grasp_position"]
    velocity = np.gradient(points, t, axis=0)
    speed = np.linalg.norm(velocity, axis=1)
    moving = speed > 0.3 * speed.max()
    if base == "axial":
        # Moment balance about the hinge: the tongs supply torque in the sense of
        # motion, to overcome the hinge's friction (inertia neglected).
        axis, center = np.array(p["axis"]), np.array(p["center"])
        torque = np.einsum("ni,ni->n", np.cross(points - center, force), np.ones_like(force) * axis) + moment @ axis
        omega = np.gradient(door_angles(points, demo.truth), t)
        assert np.all(torque[moving] * omega[moving] > 0)
    elif base == "prismatic":
        direction = np.array(p["direction"])
        assert np.all((force @ direction)[moving] * (velocity @ direction)[moving] > 0)
    else:
        # Reaction along the normal only (pushing), the rest along the motion.
        normal, heading = np.array(p["normal"]), velocity / np.maximum(speed, 1e-12)[:, None]
        in_plane = force - np.outer(force @ normal, normal)
        sideways = in_plane - heading * np.einsum("ni,ni->n", in_plane, heading)[:, None]
        assert np.linalg.norm(sideways[moving], axis=1).max() < 1e-6 * np.linalg.norm(force, axis=1).max()
        assert np.all(force @ normal < 0) or np.all(force @ normal > 0)
    if interaction == "free":
        assert np.abs(moment).max() < 1e-9
    elif interaction == "slip":
        slip_axis = np.array(p["slip_axis"])
        handle_omega = (np.gradient(door_angles(points, demo.truth), t)[:, None] * np.array(p["axis"])
                        if base == "axial" else np.zeros((len(t), 3)))
        relative = (handle_omega - angular_velocity(s["world_R_tong"], t)) @ slip_axis
        slipping = np.abs(relative) > np.radians(4.0)
        couple = moment @ slip_axis
        assert slipping.mean() > 0.3
        assert np.all(couple[slipping] * relative[slipping] < 0)  # friction opposes the slip
        assert np.abs(couple[slipping]) == pytest.approx(
            2 * scenario.mu_k * s["grip_force_N"][slipping] * HANDLE_RADIUS_M, rel=1e-3)
    else:
        assert np.linalg.norm(moment, axis=1).mean() > 0.01  # the grasp carries moments


def test_same_seed_same_demonstration():
    scenario = nominal("planar", "slip", seed=2, dropout_fraction=0.05, glitches=3)
    first, again, other = simulate(scenario, 17), simulate(scenario, 17), simulate(scenario, 18)
    assert first.columns.keys() == again.columns.keys()
    for name in first.columns:
        np.testing.assert_array_equal(first.columns[name], again.columns[name])
    assert first.truth == again.truth
    assert not np.allclose(first.columns["x"], other.columns["x"], equal_nan=True)


def test_dropouts_are_missing_cells_in_runs_not_zeros(tmp_path):
    scenario = nominal("axial", "rigid", seed=1, dropout_fraction=0.1)
    demo = simulate(scenario, seed=2)
    n = len(demo.columns["t"])
    pose = stack(demo.columns, ("x", "y", "z", "qx", "qy", "qz", "qw"))
    pads = stack(demo.columns, [c for c in demo.columns if c.startswith(("left_", "right_"))])
    pose_missing, pad_missing = np.isnan(pose).any(axis=1), np.isnan(pads).any(axis=1)
    for missing, values, key in ((pose_missing, pose, "pose"), (pad_missing, pads, "wrench")):
        assert missing.sum() == round(0.1 * n)
        assert np.isnan(values[missing]).all()  # the whole group, never a zero fill
        assert np.flatnonzero(missing).tolist() == demo.truth["dropout_indices"][key]
        assert np.any(missing[1:] & missing[:-1])  # some short runs
    assert not np.array_equal(pose_missing, pad_missing)
    assert not np.any(np.all(pose == 0, axis=1)) and np.isfinite(demo.columns["t"]).all()
    write_demonstration(demo, tmp_path / "d.csv")
    with open(tmp_path / "d.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    row = rows[int(np.flatnonzero(pose_missing)[0])]
    assert row["qw"] == "" and row["x"] == ""
    row = rows[int(np.flatnonzero(pad_missing)[0])]
    assert row["left_fx"].lower() == "nan"


def single_frame_jumps(columns):
    """Rows that jump > 2 cm or > 10 deg away from both neighbours, which agree."""
    points, world_R = grasp_points(columns), tong_rotations(columns)
    def jump(a, b):
        return np.linalg.norm(points[a] - points[b], axis=1), Rotation.from_matrix(
            np.swapaxes(world_R[a], 1, 2) @ world_R[b]).magnitude()
    mid, before, after = np.arange(1, len(points) - 1), np.arange(len(points) - 2), np.arange(2, len(points))
    (p_before, q_before), (p_after, q_after), (p_across, q_across) = jump(mid, before), jump(mid, after), jump(before, after)
    glitch = ((p_before > 0.02) & (p_after > 0.02) & (p_across < 0.01)) | (
        (q_before > np.radians(10)) & (q_after > np.radians(10)) & (q_across < np.radians(5)))
    return (mid[glitch]).tolist()


def test_glitches_are_single_frames_of_large_jumps():
    scenario = nominal("prismatic", "slip", seed=5, glitches=6)
    demo = simulate(scenario, seed=3)
    assert single_frame_jumps(demo.columns) == demo.truth["glitch_indices"]
    assert len(demo.truth["glitch_indices"]) == 6
    assert single_frame_jumps(simulate(dataclasses.replace(scenario, glitches=0), seed=3).columns) == []


def test_quaternions_flip_sign_and_are_not_always_unit():
    demo = simulate(nominal("axial", "free", seed=3), seed=3)
    q = stack(demo.columns, ("qx", "qy", "qz", "qw"))
    assert np.sum(np.einsum("ni,ni->n", q[1:], q[:-1]) < 0) > 10
    norms = np.linalg.norm(q, axis=1)
    assert 0.01 < np.mean(np.abs(norms - 1) > 1e-4) < 0.15 and np.abs(norms - 1).max() <= 0.03 + 1e-9
    # Yet the rotations are the true ones, to within noise.
    error = Rotation.from_matrix(np.swapaxes(tong_rotations(demo.columns), 1, 2) @ demo.signals["world_R_tong"])
    assert np.degrees(error.magnitude()).max() < 3.0


def test_files_are_written_whole_and_parse(tmp_path):
    demo = simulate(nominal("axial", "slip", seed=1), seed=1)
    paths = write_demonstration(demo, tmp_path / "door.csv")
    assert [p.name for p in paths] == ["door.csv", "door.tongs.json", "door.truth.json"]
    with open(paths[0], newline="") as stream:
        rows = list(csv.reader(stream))
    assert rows[0] == list(demo.columns)
    table = np.array([[float(cell) if cell else np.nan for cell in row] for row in rows[1:]])
    np.testing.assert_allclose(table, stack(demo.columns, rows[0]), rtol=1e-8, atol=1e-12)
    assert json.loads(paths[1].read_text()) == demo.geometry
    truth = json.loads(paths[2].read_text())
    assert truth["base"] == "axial" and truth["interaction"] == "slip" and truth["mu_k"] == 0.58
    # The truth file reproduces the demonstration.
    again = simulate(scenario_from_dict(truth["scenario"]), truth["seed"])
    np.testing.assert_array_equal(again.columns["left_fx"], demo.columns["left_fx"])


def test_a_failed_write_leaves_no_partial_file(tmp_path, monkeypatch):
    target = tmp_path / "door.csv"
    target.write_text("old recording\n")
    demo = simulate(nominal("axial", "slip", seed=1), seed=1)

    def refuse(source, destination):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(output_module.os, "replace", refuse)
    with pytest.raises(RecognizeError, match="door.csv: cannot write: No space left"):
        write_demonstration(demo, target)
    assert target.read_text() == "old recording\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["door.csv"]
    with pytest.raises(RecognizeError, match="STEM.csv"):
        write_demonstration(demo, tmp_path / "door.txt")


def test_envelope_scenarios_respect_their_ranges():
    rng = np.random.default_rng(0)
    for base, interaction in MODELS:
        draws = [random_scenario(base, interaction, rng, envelope=True) for _ in range(40)]
        for s in draws:
            assert 2.5 <= s.duration_s <= 5.0 and 20.0 <= s.rate_hz <= 200.0
            assert 0.3 <= s.noise.orientation_deg <= 1.0 and 0.1 <= s.noise.force_N <= 0.5
            if base == "axial":
                assert 25.0 <= abs(s.swing_deg) <= 40.0
            elif base == "prismatic":
                assert 0.06 <= s.travel_m <= 0.1
            else:
                assert 0.04 <= s.patch_m <= 0.1
            if interaction == "slip":
                assert 10.0 <= s.slip_deg <= 20.0
            if interaction == "rigid":
                assert 2.0 <= s.rigid_drift_deg <= 4.0
        assert min(s.duration_s for s in draws) < 2.8 and min(s.rate_hz for s in draws) < 30.0
        assert max(s.noise.orientation_deg for s in draws) > 0.85
    short = random_scenario("axial", "slip", np.random.default_rng(5), envelope=True)
    short = dataclasses.replace(short, duration_s=2.5, rate_hz=20.0)
    demo = simulate(short, seed=0)
    assert len(demo.columns["t"]) == 51
    assert distance_to_constraint(demo.signals["grasp_position"], demo.truth).max() < 1e-9


def test_toaster_door_is_hinged_at_the_bottom_and_slips():
    scenario = toaster_door_slip()
    demo = simulate(scenario, seed=0)
    p = demo.truth["parameters"]
    axis, up = np.array(p["axis"]), np.array([0.0, 0.0, 1.0])
    assert abs(axis @ up) < 1e-9  # horizontal hinge
    assert np.array(p["zero_direction"]) @ up == pytest.approx(1.0)  # handle above the hinge
    assert p["radius"] == pytest.approx(0.25, abs=0.05)
    assert abs(np.array(p["slip_axis"]) @ axis) == pytest.approx(1.0)  # handle parallel to the hinge
    points = demo.signals["grasp_position"]
    assert np.degrees(abs(door_angles(points, demo.truth)[-1])) == pytest.approx(80.0, abs=10.0)
    assert points[-1, 2] < points[0, 2] - 0.15  # the door falls open, downwards
    hand = np.degrees(abs(turn_about(demo.signals["world_R_tong"], axis)[-1]))
    assert hand < 30.0  # the hand keeps roughly its orientation


@pytest.mark.parametrize("columns", ("net_wrench", "pose_only", "position_only"))
def test_column_variants(columns):
    scenario = nominal("prismatic", "rigid", seed=2, columns=columns)
    demo = simulate(scenario, seed=2)
    names = set(demo.columns)
    assert not any(name.startswith(("left_", "right_")) for name in names)
    if columns == "net_wrench":
        assert {"fx", "fy", "fz", "mx", "my", "mz"} <= names
        residual = stack(demo.columns, ("fx", "fy", "fz")) - demo.signals["force_N"]
        assert np.std(residual) == pytest.approx(scenario.noise.force_N, rel=0.2)
    elif columns == "pose_only":
        assert names == {"t", "x", "y", "z", "qx", "qy", "qz", "qw"}
    else:
        assert names == {"t", "x", "y", "z"}
        tracked = stack(demo.columns, "xyz")  # the grasp point itself
        rms = np.sqrt(np.mean(distance_to_constraint(tracked, demo.truth) ** 2))
        assert rms < 2.0 * np.sqrt(2) * scenario.noise.position_m


def test_a_seed_that_is_no_non_negative_integer_is_refused():
    for seed in (-1, 1.5, True):
        with pytest.raises(RecognizeError, match="seed"):
            simulate(Scenario("axial", "rigid"), seed=seed)


@pytest.mark.parametrize("args, message", [
    (["--duration", "1e9"], "duration_s: 1e+09 s at 200 Hz: at most 3600 s, 10000 Hz and 1000000 samples"),
    (["--rate", "1e9"], "rate_hz: "),
    (["--duration", "inf"], "duration_s: must be positive and finite, not inf"),
    (["--duration", "nan"], "duration_s: must be positive and finite, not nan"),
])
def test_cli_sizes_are_bounded_in_one_line(tmp_path, capsys, args, message):
    out = tmp_path / "door.csv"
    assert slipkit(["simulate", "axial", "slip", "-o", str(out), *args]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("slipkit simulate: error: scenario: ") and message in error and "\n" not in error
    assert not out.exists()


def test_cli_writes_recordings_and_sets_that_parse(tmp_path, capsys):
    out = tmp_path / "door.csv"
    assert slipkit(["simulate", "axial", "slip", "-o", str(out), "--seed", "4", "--glitches", "2",
                    "--dropouts", "0.05", "--rate", "100", "--slip-deg", "45"]) == 0
    truth = json.loads((tmp_path / "door.truth.json").read_text())
    assert truth["scenario"]["slip_deg"] == 45.0 and len(truth["glitch_indices"]) == 2
    with open(out, newline="") as stream:
        rows = list(csv.reader(stream))
    assert len(rows) - 1 == truth["samples"] and abs(float(rows[2][0]) - float(rows[1][0]) - 0.01) < 1e-9
    assert slipkit(["simulate", "--set", "2", "--dir", str(tmp_path / "set"), "--seed", "1"]) == 0
    written = sorted(p.name for p in (tmp_path / "set").glob("*.csv"))
    assert len(written) == 18 and "planar-free-001.csv" in written
    truths = [json.loads(p.read_text()) for p in (tmp_path / "set").glob("*.truth.json")]
    assert {(t["base"], t["interaction"]) for t in truths} == set(MODELS)
    assert len({t["seed"] for t in truths}) == 18
    capsys.readouterr()
    assert slipkit(["simulate", "axial", "sliding", "-o", str(out)]) == 2
    assert slipkit(["simulate", "axial", "slip"]) == 2
    assert slipkit(["simulate", "--set", "1"]) == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 3 and all(line.startswith("slipkit simulate: error: ") for line in error)


def test_round_trip_through_the_recording_reader(tmp_path):
    from recognize.readers import recording
    scenario = nominal("axial", "slip", seed=12, dropout_fraction=0.03)
    demo = simulate(scenario, seed=9)
    write_demonstration(demo, tmp_path / "door.csv")
    read = recording.read_recording(tmp_path / "door.csv")
    assert read.geometry_source == "sidecar"
    pose_ok = np.isfinite(read.position).all(axis=1)
    assert pose_ok.tolist() == np.isfinite(demo.columns["qw"]).tolist()
    sigma = np.hypot(scenario.noise.position_m, 0.2 * np.radians(scenario.noise.orientation_deg))
    error = np.linalg.norm(read.position[pose_ok] - demo.signals["grasp_position"][pose_ok], axis=1)
    assert np.sqrt(np.mean(error**2)) < 3.0 * sigma
    pads_ok = np.isfinite(demo.columns["left_fx"])
    grip = pad_formula(demo.columns, demo.geometry, "grip_axis")
    np.testing.assert_allclose(read.grip_force[pads_ok], grip[pads_ok], atol=1e-6)
    q = read.quaternion[pose_ok]
    assert np.all(np.einsum("ni,ni->n", q[1:], q[:-1]) >= 0)
    in_memory = recording.recording_from_columns(demo.columns, demo.geometry)
    np.testing.assert_allclose(in_memory.position, read.position, atol=1e-7)
    both = pads_ok & pose_ok
    np.testing.assert_allclose(read.force[both], demo.signals["force_N"][both], atol=1.0)
