"""Tests of recognize.noise: noise levels measured on the recording, and glitches."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from recognize import noise
from recognize.noise import (
    NoiseLevels,
    estimate_noise,
    glitch_mask,
    third_difference_sigma,
    third_difference_sigmas,
)
from recognize.settings import Settings

RATE_HZ = 200.0
N = 1200


def smooth_path(t):
    """A door-like sweep of the grasp point (m): well below the noise in its third differences."""
    return np.column_stack([0.3 * np.cos(0.8 * t), 0.3 * np.sin(0.8 * t), 0.05 * np.sin(0.3 * t)])


def smooth_rotations(t):
    return Rotation.from_rotvec(np.column_stack([0.6 * np.sin(0.5 * t), 0.3 * t, 0.2 * np.cos(0.7 * t)]))


def recording(rng, sigma_m=1e-3, sigma_rad=np.radians(0.5), sigma_n=0.2):
    t = np.arange(N) / RATE_HZ
    position = smooth_path(t) + rng.normal(scale=sigma_m, size=(N, 3))
    noise = Rotation.from_rotvec(rng.normal(scale=sigma_rad, size=(N, 3)))
    world_R_tong = (noise * smooth_rotations(t)).as_matrix()
    force = np.column_stack([5 * np.sin(t), 2 + t, np.cos(2 * t)]) + rng.normal(scale=sigma_n, size=(N, 3))
    moment = 0.1 * np.column_stack([np.sin(t), np.cos(t), t]) + rng.normal(scale=0.01, size=(N, 3))
    return t, position, world_R_tong, force, moment


@pytest.mark.parametrize("seed", [0, 1])
def test_estimate_noise_recovers_white_noise_levels(seed):
    rng = np.random.default_rng(seed)
    _, position, world_R_tong, force, moment = recording(rng)
    noise = estimate_noise(position, world_R_tong, force, moment)
    assert noise.position_m == pytest.approx(1e-3, rel=0.1)
    assert noise.orientation_rad == pytest.approx(np.radians(0.5), rel=0.1)
    assert noise.force_N == pytest.approx(0.2, rel=0.1)
    assert noise.moment_Nm == pytest.approx(0.01, rel=0.1)


def test_estimate_noise_scales_with_the_noise():
    """Doubling the noise doubles the estimate (and a smooth signal alone gives ~0)."""
    t = np.arange(N) / RATE_HZ
    clean = estimate_noise(smooth_path(t), smooth_rotations(t).as_matrix(), None, None)
    assert clean.position_m < 1e-6 and clean.orientation_rad < 1e-5
    assert clean.force_N is None and clean.moment_Nm is None
    levels = [estimate_noise(recording(np.random.default_rng(3), sigma_m=s)[1], None, None, None).position_m
              for s in (0.5e-3, 1e-3, 2e-3)]
    assert levels[1] / levels[0] == pytest.approx(2.0, rel=0.1)
    assert levels[2] / levels[1] == pytest.approx(2.0, rel=0.1)


def test_estimate_noise_is_robust_to_glitches_and_dropouts():
    rng = np.random.default_rng(4)
    _, position, world_R_tong, force, moment = recording(rng)
    reference = estimate_noise(position, world_R_tong, force, moment)
    rows = rng.choice(np.arange(5, N - 5), 8, replace=False)
    position[rows] += 0.05
    world_R_tong[rows] = Rotation.from_rotvec([0.0, 0.0, np.radians(30)]).as_matrix() @ world_R_tong[rows]
    force[rows] += 30.0
    dropped = rng.choice(np.arange(5, N - 5), 40, replace=False)
    position[dropped] = np.nan
    world_R_tong[dropped] = np.nan
    force[dropped] = np.nan
    noisy = estimate_noise(position, world_R_tong, force, moment)
    assert noisy.position_m == pytest.approx(reference.position_m, rel=0.1)
    assert noisy.orientation_rad == pytest.approx(reference.orientation_rad, rel=0.1)
    assert noisy.force_N == pytest.approx(reference.force_N, rel=0.1)


def test_estimate_noise_without_enough_samples():
    rng = np.random.default_rng(5)
    position = rng.normal(size=(6, 3))
    position[[1, 4]] = np.nan  # no run of four valid samples
    noise = estimate_noise(position, None, position.copy(), None)
    assert noise.position_m == 0.0
    assert noise.orientation_rad is None and noise.force_N is None and noise.moment_Nm is None


def test_scaled_noise_levels():
    levels = NoiseLevels(1e-3, 0.01, None, 0.2)
    scaled = levels.scaled({"position": 0.5, "orientation": 0.25, "force": 0.1, "moment": 2.0})
    assert scaled == NoiseLevels(0.5e-3, 0.0025, None, 0.4)


def test_glitch_mask_finds_single_frame_jumps():
    rng = np.random.default_rng(6)
    _, position, world_R_tong, force, moment = recording(rng)
    position_rows = np.array([100, 400, 401 + 300, 1000])
    orientation_rows = np.array([250, 850])
    position[position_rows] += 0.03 * np.array([0.0, 0.6, 0.8])
    world_R_tong[orientation_rows] = (Rotation.from_rotvec([np.radians(20), 0.0, 0.0]).as_matrix()
                                      @ world_R_tong[orientation_rows])
    noise = estimate_noise(position, world_R_tong, force, moment)
    mask = glitch_mask(position, world_R_tong, noise, Settings())
    np.testing.assert_array_equal(np.flatnonzero(mask), np.sort(np.r_[position_rows, orientation_rows]))


def test_glitch_mask_finds_nothing_on_clean_fast_data():
    """A fast motion (1.5 m/s, 7.5 mm per frame; 90 deg/s) is not a glitch."""
    rng = np.random.default_rng(7)
    t = np.arange(N) / RATE_HZ
    position = np.column_stack([1.5 * t, 0.1 * np.sin(3 * t), np.zeros(N)]) + rng.normal(scale=1e-3, size=(N, 3))
    world_R_tong = Rotation.from_rotvec(np.outer(np.radians(90) * t, [0, 0, 1])).as_matrix()
    noise = estimate_noise(position, world_R_tong, None, None)
    assert not glitch_mask(position, world_R_tong, noise, Settings()).any()
    _, position, world_R_tong, force, moment = recording(rng)
    noise = estimate_noise(position, world_R_tong, force, moment)
    assert not glitch_mask(position, world_R_tong, noise, Settings()).any()


def test_glitch_mask_leaves_steps_alone():
    """A jump that stays (the marker moved, or the object was bumped) is not a single-frame glitch."""
    position = np.zeros((50, 3))
    position[25:] += [0.05, 0.0, 0.0]
    noise = NoiseLevels(1e-3, None, None, None)
    assert not glitch_mask(position, None, noise, Settings()).any()
    position[10] += [0.0, 0.05, 0.0]
    np.testing.assert_array_equal(np.flatnonzero(glitch_mask(position, None, noise, Settings())), [10])


@pytest.mark.parametrize("every", [2, 3, 5])
def test_estimate_noise_across_regular_dropouts(every):
    """Blank every 2nd or 3rd row leaves no run of four consecutive samples: the
    noise is then measured by divided differences across the gaps, and still
    comes out right (and a smooth motion alone still gives ~0)."""
    t, position, world_R_tong, force, moment = recording(np.random.default_rng(5))
    for values in (position, world_R_tong, force):
        values[::every] = np.nan
    noise = estimate_noise(position, world_R_tong, force, None, t)
    assert noise.position_m == pytest.approx(1e-3, rel=0.1)
    assert noise.orientation_rad == pytest.approx(np.radians(0.5), rel=0.1)
    assert noise.force_N == pytest.approx(0.2, rel=0.1)
    clean_position, clean_R = smooth_path(t), smooth_rotations(t).as_matrix()
    clean_position[::every], clean_R[::every] = np.nan, np.nan
    clean = estimate_noise(clean_position, clean_R, None, None, t)
    assert clean.position_m < 1e-6 and clean.orientation_rad < 1e-5


def test_estimate_noise_across_gaps_needs_times_when_uneven():
    """Uneven gaps with the times given: the divided differences cancel the motion."""
    t = np.arange(N) / RATE_HZ
    position = smooth_path(t)
    position[np.r_[1:N:3, 2:N:7]] = np.nan
    assert estimate_noise(position, None, None, None, t).position_m < 1e-6


def test_sigmas_of_signals_valid_together_are_each_ones_own():
    """The one-pass third_difference_sigmas against third_difference_sigma of each signal."""
    rng = np.random.default_rng(5)
    t = np.arange(400) * 0.005
    smooth = np.column_stack([np.sin(t), t**2, np.cos(3 * t)])
    signals = [smooth + rng.normal(0, 1e-3, (400, 3)), None, 10 * smooth + rng.normal(0, 0.5, (400, 3)),
               rng.normal(0, 0.02, (400, 2))]
    for gaps in (None, [5, 6, 200]):  # the same dropouts in every signal, or in one only
        if gaps is not None:
            signals[3] = signals[3].copy()
            signals[3][gaps] = np.nan
        together = third_difference_sigmas(signals, t)
        assert together[1] is None
        for values, sigma in zip(signals, together):
            if values is not None:
                assert sigma == pytest.approx(third_difference_sigma(values, t), rel=1e-12)
    assert third_difference_sigmas([signals[0]], t)[0] == pytest.approx(1e-3, rel=0.15)


@pytest.mark.parametrize("gaps", [[], [10, 11, 300]])
def test_third_difference_sigma_is_the_mad_of_numpys_third_differences(gaps):
    """Against np.diff(n=3) and np.median over the windows of four valid rows: the
    per-axis MAD over sqrt(20), as a root mean square over the axes."""
    rng = np.random.default_rng(8)
    t = np.arange(500) * 0.005
    values = np.column_stack([np.sin(t), t**2, np.cos(2 * t)]) + rng.normal(0, [1e-3, 2e-3, 5e-4], (500, 3))
    values[gaps] = np.nan
    third = np.diff(values, n=3, axis=0)
    windows = np.all(np.isfinite(third), axis=1)
    mad = np.median(np.abs(third[windows]), axis=0)
    expected = np.sqrt(np.mean((1.4826 * mad / np.sqrt(20.0)) ** 2))
    assert third_difference_sigma(values, t) == pytest.approx(expected, rel=1e-9)
    assert third_difference_sigmas([values, None], t)[0] == pytest.approx(expected, rel=1e-9)


def test_orientation_increments_are_half_the_vee_of_each_relative_rotation():
    # Reference: the relative rotation A_iᵀ A_(i+1) as a matrix product, vee((R - Rᵀ) / 2),
    # which is sin(angle) times the unit axis of the step's rotation vector (scipy).
    steps = Rotation.from_rotvec(np.random.default_rng(11).normal(scale=0.2, size=(50, 3)))
    rotations = [Rotation.random(random_state=4)]
    for step in steps:
        rotations.append(rotations[-1] * step)  # body-frame steps
    world_R_tong = Rotation.concatenate(rotations).as_matrix()
    increments = noise._orientation_increments(world_R_tong)
    relative = np.swapaxes(world_R_tong[:-1], 1, 2) @ world_R_tong[1:]
    expected = 0.5 * np.stack([relative[:, 2, 1] - relative[:, 1, 2], relative[:, 0, 2] - relative[:, 2, 0],
                               relative[:, 1, 0] - relative[:, 0, 1]], axis=1)
    np.testing.assert_allclose(increments, expected, rtol=0, atol=1e-15)
    rotvec = steps.as_rotvec()
    angle = np.linalg.norm(rotvec, axis=1)
    np.testing.assert_allclose(increments, rotvec * (np.sin(angle) / angle)[:, None], rtol=0, atol=1e-14)
