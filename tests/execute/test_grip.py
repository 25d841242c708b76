"""Grip force: the contact-model inequalities the profiles must satisfy."""

import numpy as np
import pytest

from execute.grip import GripSettings, grip_profile, path_acceleration, task_mu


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


def test_given_mu_is_labelled_given_and_overrides_the_recognized_one():
    t, p = path()
    grip = grip_profile("rigid", t, p, mu_k=0.4, settings=GripSettings(mu=0.8))
    assert grip.mu == 0.8 and grip.mu_source == "given"
    recognized = grip_profile("rigid", t, p, mu_k=0.4)
    assert grip.force_N == pytest.approx(recognized.force_N * 0.4 / 0.8)


def test_the_gripper_rating_bounds_the_force():
    t, p = path()
    # A vanishing mu needs an enormous grip: beyond the Panda hand's 70 N continuous.
    weak = grip_profile("rigid", t, p, mu_k=None, settings=GripSettings(mu=1e-9, max_force_N=70.0))
    assert weak.force_N.max() > 1e9 and not weak.within_rating
    ok = grip_profile("rigid", t, p, mu_k=0.5, settings=GripSettings(max_force_N=70.0))
    assert ok.within_rating and ok.force_N.max() <= 70.0
    # A gripper that cannot grip gently: the commanded force is its minimum.
    floor = grip_profile("slip", t, p, mu_k=0.5, settings=GripSettings(min_force_N=20.0))
    assert np.all(floor.force_N >= 20.0)
    assert floor.window_ok == bool(np.all(floor.force_N < floor.turn_limit_N))


def test_a_slip_demonstration_measures_mu_a_rigid_one_only_bounds_it():
    t, p = path()
    slid = grip_profile("rigid", t, p, mu_k=0.4, slid=True)
    assert slid.mu == 0.4 and slid.mu_source == "recognized" and slid.mu_lower_bound is None
    # A gentle rigid demonstration: friction / grip 0.019 never slid, so mu >= 0.019 is all it says.
    held = grip_profile("rigid", t, p, mu_k=0.019, slid=False, settings=GripSettings(max_force_N=70.0))
    assert held.mu == pytest.approx(0.58) and held.mu_source == "default"
    assert held.mu_lower_bound == 0.019 and held.within_rating
    # Taking the ratio as mu asks 0.58 / 0.019 = 30x the force, far beyond the rating.
    wrong = grip_profile("rigid", t, p, mu_k=0.019, slid=True, settings=GripSettings(max_force_N=70.0))
    assert wrong.force_N == pytest.approx(held.force_N * 0.58 / 0.019) and not wrong.within_rating


def test_a_lower_bound_above_the_default_is_used_and_labelled():
    t, p = path()
    grip = grip_profile("rigid", t, p, mu_k=0.9, slid=False)
    assert grip.mu == 0.9 and grip.mu_source == "recognized lower bound"
    given = grip_profile("rigid", t, p, mu_k=0.9, slid=False, settings=GripSettings(mu=0.3))
    assert given.mu == 0.3 and given.mu_source == "given" and given.summary()["mu_lower_bound"] == 0.9


def test_a_tasks_mu_is_the_grip_profiles():
    """The planner, the grasp ranking and the slip schedule take a task's mu by task_mu: the
    same coefficient the grip profile of that task's demonstration uses."""
    from types import SimpleNamespace

    t, p = path()
    for mu_k, slid, settings in ((0.4, True, GripSettings()), (0.019, False, GripSettings()),
                                 (0.9, False, GripSettings()), (0.4, True, GripSettings(mu=0.3))):
        task = SimpleNamespace(mu_k=mu_k, pads_slid=slid)
        assert task_mu(task, settings) == grip_profile("slip", t, p, mu_k=mu_k, slid=slid, settings=settings).mu
    assert task_mu(SimpleNamespace(mu_k=0.019, pads_slid=False), GripSettings()) == pytest.approx(0.58)


def test_travel_departure_is_the_error_across_the_path_along_the_finger_travel():
    # a door's circle (r 0.3 m about z); the plan 1 mm outside it and 3 mm ahead along it
    angle = np.linspace(0.0, np.radians(110), 111)
    radial = np.column_stack([np.cos(angle), np.sin(angle), np.zeros_like(angle)])
    tangent = np.column_stack([-np.sin(angle), np.cos(angle), np.zeros_like(angle)])
    targets = 0.3 * radial
    planned = targets + 1e-3 * radial + 3e-3 * tangent
    from execute.grip import travel_departure

    assert np.allclose(travel_departure(planned, targets, radial), 1e-3, atol=1e-6)   # radial travel: all of it
    assert np.allclose(travel_departure(planned, targets, tangent), 0.0, atol=1e-6)   # the door's free direction
    oblique = (radial + tangent) / np.sqrt(2)
    assert np.allclose(travel_departure(planned, targets, oblique), 1e-3 / np.sqrt(2), atol=1e-6)


def test_the_grip_keeps_the_far_pad_on_against_the_arms_squeeze():
    s = GripSettings()
    t, p = path()
    departure = np.linspace(0.0, 2e-3, len(t))        # up to the 2 mm position tolerance
    for strategy in ("rigid", "slip"):
        plain = grip_profile(strategy, t, p, mu_k=None, settings=s)
        squeezed = grip_profile(strategy, t, p, mu_k=None, settings=s, departure_m=departure)
        # the far pad keeps contact: 2 N >= s K |e|, and never less than without the squeeze
        assert np.all(2 * squeezed.force_N >= s.safety_factor * s.arm_stiffness_N_m * departure - 1e-9)
        assert np.all(squeezed.force_N >= plain.force_N)
        assert np.allclose(squeezed.force_N[:5], plain.force_N[:5])   # a plan on the path: as before
    slip = grip_profile("slip", t, p, mu_k=None, settings=s, departure_m=departure)
    assert not slip.window_ok          # at 2 mm the squeeze's grip no longer lets the handle turn
