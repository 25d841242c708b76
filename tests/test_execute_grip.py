"""Grip force: the contact-model inequalities the profiles must satisfy."""

import numpy as np
import pytest

from execute.grip import GripSettings, grip_profile, path_acceleration


def path(n=201, duration=2.0):
    t = np.linspace(0, duration, n)
    return t, np.column_stack([0.5 * 0.3 * t**2, np.zeros(n), np.zeros(n)])  # a = 0.3 m/s^2


def test_path_acceleration_of_a_parabola():
    t, p = path()
    assert np.allclose(path_acceleration(t, p)[2:-2], 0.3, atol=1e-9)


def test_slip_grip_holds_translation_and_lets_the_handle_turn():
    s = GripSettings()
    t, p = path()
    grip = grip_profile("slip", t, p, mu_k=0.4, settings=s)
    f_t = s.load_force_N + s.handle_mass_kg * path_acceleration(t, p)
    assert np.all(2 * 0.4 * grip.force_N >= s.safety_factor * f_t - 1e-9)  # holds, with margin
    # Limit surface: at this grip the handle torque makes it slip.
    surface = (f_t / (2 * 0.4 * grip.force_N)) ** 2 + (
        s.handle_torque_Nm / (2 * 0.4 * grip.force_N * s.handle_radius_m)) ** 2
    assert np.all(surface > 1) and grip.window_ok and grip.mu_source == "recognized"


def test_rigid_grip_keeps_the_handle_from_turning_and_exceeds_slip():
    s = GripSettings()
    t, p = path()
    rigid = grip_profile("rigid", t, p, mu_k=None, settings=s)
    slip = grip_profile("slip", t, p, mu_k=None, settings=s)
    f_t = s.load_force_N + s.handle_mass_kg * path_acceleration(t, p)
    surface = (f_t / (2 * s.default_mu * rigid.force_N)) ** 2 + (
        s.handle_torque_Nm / (2 * s.default_mu * rigid.force_N * s.handle_radius_m)) ** 2
    assert np.all(surface <= 1 / s.safety_factor**2 + 1e-12)
    assert np.all(rigid.force_N > slip.force_N) and rigid.mu == pytest.approx(0.58)


def test_heavy_load_with_a_weak_handle_torque_has_no_slip_window():
    s = GripSettings(load_force_N=200.0, handle_torque_Nm=0.05)
    t, p = path()
    assert not grip_profile("slip", t, p, mu_k=0.5, settings=s).window_ok
