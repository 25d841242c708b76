"""What the sensors and the file do to a simulated demonstration: measurement
noise, dropouts (missing rows), single-frame tracker glitches, and quaternions
written with flipped signs or slightly off unit length, as real exporters write them.

Positions in m, forces in N, moments in N·m, all in the world frame; a missing
value is NaN.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from recognize.exceptions import RecognizeError
from recognize.simulation.phases import tracked_orientation
from recognize.simulation.scenario import Noise, Scenario
from slipkit.core.rotations import unit
from slipkit.core.vocabulary import POSE_COLUMNS


def measured_pose(motion, geometry, scenario, glitch_rows, missing, noise_rng, event_rng) -> dict:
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
    jumps = position_jumps(len(glitch_rows), event_rng)
    flips = Rotation.from_rotvec(unit(event_rng.normal(size=(len(glitch_rows), 3)))
                                 * np.radians(event_rng.uniform(15.0, 60.0, (len(glitch_rows), 1))))
    for k, row in enumerate(glitch_rows):
        if kinds[k] != 1:
            tong_position[row] += jumps[k]
        if kinds[k] != 0:
            world_q_tong[row] = (flips[k] * Rotation.from_quat(world_q_tong[row])).as_quat()
    world_q_tong = _file_quaternion_quirks(world_q_tong, scenario, event_rng)
    values = np.column_stack([tong_position, world_q_tong])
    return masked(dict(zip(POSE_COLUMNS, values.T)), missing)


def position_jumps(count: int, rng) -> np.ndarray:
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


def add_wrench_noise(columns: dict, noise: Noise, rng) -> dict:
    noisy = {}
    for name, values in columns.items():
        sigma = noise.moment_Nm if name.split("_")[-1].startswith("m") else noise.force_N
        noisy[name] = values + rng.normal(0.0, sigma, len(values))
    return noisy


def masked(columns: dict, missing: np.ndarray) -> dict:
    masked = {}
    for name, values in columns.items():
        values = np.array(values, dtype=float)
        values[missing] = np.nan
        masked[name] = values
    return masked


def dropout_mask(n: int, fraction: float, rng) -> np.ndarray:
    """Missing rows: single samples and short runs (2-8 rows), about ``fraction`` of all."""
    missing = np.zeros(n, dtype=bool)
    target = int(round(fraction * n))
    while missing.sum() < target:
        length = 1 if rng.random() < 0.6 else int(rng.integers(2, 9))
        length = min(length, target - int(missing.sum()))
        start = int(rng.integers(0, n - length + 1))
        missing[start:start + length] = True
    return missing


def glitch_rows(missing: np.ndarray, count: int, rng) -> np.ndarray:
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
