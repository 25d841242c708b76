"""Tests of recognize.evidence: force and moment residuals, measured twists.

A wrench that is exactly a reaction of the model (Φᵀλ) plus friction along the
motion must leave nothing; a load the model can neither react nor explain by
friction must appear in the residual in full.
"""

import numpy as np
import pytest
from scipy.linalg import null_space
from scipy.spatial.transform import Rotation

from recognize import evidence
from recognize.models import (
    MODEL_KEYS,
    Arc,
    ConstraintModel,
    FixedOrientation,
    Line,
    Plane,
    RigidAxial,
    SlipAxis,
)
from recognize.samples import Samples

LENGTH_M = 0.1


def unit(v):
    return np.asarray(v, float) / np.linalg.norm(v)


def rot(axis, angle):
    return Rotation.from_rotvec(np.asarray(axis) * angle).as_matrix()


def make_model(key, rng):
    base, interaction = key.split("/")
    axis = unit(rng.normal(size=3))
    if base == "axial":
        part = Arc(rng.normal(size=3), axis, 0.3, unit(np.cross(axis, rng.normal(size=3))))
    elif base == "prismatic":
        part = Line(rng.normal(size=3), axis)
    else:
        part = Plane(rng.normal(size=3), axis)
    if interaction == "free":
        return ConstraintModel(part, "free", None)
    if interaction == "slip":
        return ConstraintModel(part, "slip", SlipAxis(unit(rng.normal(size=3)), unit(rng.normal(size=3))))
    R = Rotation.random(random_state=rng.integers(1 << 30)).as_matrix()
    if base == "axial":
        return ConstraintModel(part, "rigid", RigidAxial(part, R, 1e-3, 0.01))
    return ConstraintModel(part, "rigid", FixedOrientation(R))


def consistent_pose(model, rng):
    """One pose on the model, ``(1, 3)`` and ``(1, 3, 3)``."""
    part, orient = model.base_part, model.orientation_part
    if isinstance(orient, RigidAxial):
        theta = rng.uniform(-3, 3)
        return part.point_at(np.array([theta])), (rot(part.axis, theta) @ orient.door_R_tong)[None]
    if isinstance(part, Arc):
        r = part.point_at(np.array([rng.uniform(-3, 3)]))
    elif isinstance(part, Line):
        r = part.point_at(np.array([rng.uniform(-1, 1)]))
    else:
        r = part.point_at(rng.uniform(-1, 1, (1, 2)))
    if orient is None:
        A = Rotation.random(random_state=rng.integers(1 << 30)).as_matrix()
    elif isinstance(orient, SlipAxis):
        C = Rotation.align_vectors([orient.world_axis], [orient.tong_axis])[0].as_matrix()
        A = rot(orient.world_axis, rng.uniform(-3, 3)) @ C
    else:
        A = orient.world_R_fixed
    return r, A[None]


def allowed_twist(model, r, A, rng):
    """A random motion (v, ω) the model allows at the pose: from the null space of [Φ_r Φ_π] (scipy)."""
    phi_r, phi_pi = model.jacobians(r, A)
    basis = null_space(np.concatenate([phi_r[0], phi_pi[0]], axis=1))
    twist = basis @ rng.normal(size=basis.shape[1])
    return twist[:3], twist[3:]


@pytest.mark.parametrize("key", MODEL_KEYS)
def test_reaction_plus_friction_leaves_no_moment_residual(key):
    rng = np.random.default_rng(0)
    model = make_model(key, rng)
    for _ in range(5):
        r, A = consistent_pose(model, rng)
        phi_r, phi_pi = model.jacobians(r, A)
        lam = rng.normal(scale=10.0, size=phi_r.shape[1])
        v, omega = allowed_twist(model, r, A, rng)
        # Friction opposes the motion: a force along v and a moment along ω (each joint its own).
        force = lam @ phi_r[0] - 3.0 * unit(v)
        moment = lam @ phi_pi[0] - 0.2 * (unit(omega) if np.linalg.norm(omega) > 1e-9 else 0.0)
        left = evidence.moment_residual(model, r, A, force[None], moment[None], v[None], omega[None], LENGTH_M)
        np.testing.assert_allclose(left, 0.0, atol=1e-8)


@pytest.mark.parametrize("base", ["axial", "prismatic", "planar"])
def test_reaction_plus_friction_leaves_no_force_residual(base):
    rng = np.random.default_rng(1)
    model = make_model(f"{base}/free", rng)
    for _ in range(5):
        r, A = consistent_pose(model, rng)
        phi_r = model.base_part.position_jacobian(r)
        v = null_space(phi_r[0]) @ rng.normal(size=model.base_part.dof)
        force = rng.normal(scale=10, size=phi_r.shape[1]) @ phi_r[0] + 2.0 * unit(v)
        left = evidence.force_residual(model, r, force[None], v[None])
        np.testing.assert_allclose(left, 0.0, atol=1e-9)


def test_plane_in_plane_force_across_the_motion_is_unexplained():
    rng = np.random.default_rng(2)
    plane = Plane(rng.normal(size=3), unit(rng.normal(size=3)))
    model = ConstraintModel(plane, "free", None)
    r = plane.point_at(rng.uniform(-1, 1, (6, 2)))
    u, w = plane.plane_axes
    v = 0.2 * u  # moving along u
    across = 4.0 * w  # in the plane, ⊥ the motion: neither reaction nor friction
    force = 25.0 * plane.normal - 1.5 * u + across
    left = evidence.force_residual(model, r, np.tile(force, (6, 1)), np.tile(v, (6, 1)))
    np.testing.assert_allclose(left, np.tile(across, (6, 1)), atol=1e-9)
    # A velocity that is slightly off the plane (measurement) is projected onto it first.
    v_measured = v + 0.01 * plane.normal
    left = evidence.force_residual(model, r, np.tile(force, (6, 1)), np.tile(v_measured, (6, 1)))
    np.testing.assert_allclose(left, np.tile(across, (6, 1)), atol=1e-9)


def test_one_dof_base_explains_every_force_while_moving():
    rng = np.random.default_rng(3)
    arc = Arc(np.zeros(3), np.array([0.0, 0.0, 1.0]), 0.4, np.array([1.0, 0.0, 0.0]))
    r = arc.point_at(np.linspace(0, 1, 5))
    v = 0.3 * arc.tangent_at(np.linspace(0, 1, 5)) + rng.normal(scale=0.01, size=r.shape)  # noisy measured velocity
    force = rng.normal(scale=10, size=(5, 3))
    left = evidence.force_residual(ConstraintModel(arc, "free", None), r, force, v)
    np.testing.assert_allclose(left, 0.0, atol=1e-9)


def test_slip_moment_about_the_axis_without_turning_is_unexplained():
    rng = np.random.default_rng(4)
    model = make_model("prismatic/slip", rng)
    r, A = consistent_pose(model, rng)
    phi_r, phi_pi = model.jacobians(r, A)
    lam = rng.normal(size=phi_r.shape[1])
    s = model.orientation_part.world_axis
    v = 0.1 * model.base_part.direction
    force = lam @ phi_r[0] - 2.0 * unit(v)
    moment = lam @ phi_pi[0] + 0.7 * s
    still = evidence.moment_residual(model, r, A, force[None], moment[None], v[None], np.zeros((1, 3)), LENGTH_M)
    np.testing.assert_allclose(still[0], 0.7 * s, atol=1e-9)
    # Turning about the slip axis: the same moment is the slip's friction.
    turning = evidence.moment_residual(model, r, A, force[None], moment[None], v[None], (0.5 * s)[None], LENGTH_M)
    np.testing.assert_allclose(turning, 0.0, atol=1e-9)
    # A moment ⊥ the axis is reacted by the grasp (Φ_π's rows span ⊥ s).
    across = unit(np.cross(s, rng.normal(size=3)))
    reacted = evidence.moment_residual(model, r, A, force[None], (moment + across)[None], v[None],
                                       (0.5 * s)[None], LENGTH_M)
    np.testing.assert_allclose(reacted, 0.0, atol=1e-9)


def test_free_model_reacts_no_moment():
    rng = np.random.default_rng(5)
    model = make_model("planar/free", rng)
    r, A = consistent_pose(model, rng)
    u = model.base_part.plane_axes[0]
    moment = np.array([0.3, -0.2, 0.5])
    left = evidence.moment_residual(model, r, A, (10 * model.base_part.normal)[None], moment[None],
                                    (0.1 * u)[None], np.zeros((1, 3)), LENGTH_M)
    np.testing.assert_allclose(left[0], moment, atol=1e-9)
    # Turning about z: the moment's part along ω is friction, the rest stays.
    omega = np.array([0.0, 0.0, 1.0])
    left = evidence.moment_residual(model, r, A, (10 * model.base_part.normal)[None], moment[None],
                                    (0.1 * u)[None], omega[None], LENGTH_M)
    np.testing.assert_allclose(left[0], [0.3, -0.2, 0.0], atol=1e-9)


def test_window_indices():
    t = np.arange(100) * 0.01
    lower, upper = evidence.window_indices(t, 0.101)  # edges between samples
    i = np.arange(100)
    np.testing.assert_array_equal(lower, np.clip(i - 5, 0, None))
    np.testing.assert_array_equal(upper, np.clip(i + 5, None, 99))
    # A window shorter than the sampling still reaches one neighbour each side.
    lower, upper = evidence.window_indices(t, 0.001)
    np.testing.assert_array_equal(lower, np.clip(i - 1, 0, None))
    np.testing.assert_array_equal(upper, np.clip(i + 1, None, 99))


def test_linear_velocity_of_a_quadratic_motion():
    rng = np.random.default_rng(6)
    t = np.cumsum(rng.uniform(0.004, 0.006, 400))
    p0, v0, a = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)
    r = p0 + np.outer(t, v0) + 0.5 * np.outer(t**2, a)
    velocity = evidence.linear_velocity(t, r, 0.1)
    lower, upper = evidence.window_indices(t, 0.1)
    # A chord of a parabola has the slope of the tangent at the chord's mid-time.
    middle = 0.5 * (t[lower] + t[upper])
    np.testing.assert_allclose(velocity, v0 + np.outer(middle, a), atol=1e-10)
    uniform = np.arange(400) * 0.005
    r = p0 + np.outer(uniform, v0) + 0.5 * np.outer(uniform**2, a)
    v_uniform = evidence.linear_velocity(uniform, r, 0.101)  # edges between samples: a centred chord
    np.testing.assert_allclose(v_uniform[20:-20], v0 + np.outer(uniform[20:-20], a), atol=1e-9)


def test_angular_velocity_of_steady_turns():
    t = np.arange(300) * 0.005
    A0 = Rotation.random(random_state=7)
    omega_world = np.array([0.3, -1.2, 0.5])
    A = (Rotation.from_rotvec(np.outer(t, omega_world)) * A0).as_matrix()
    np.testing.assert_allclose(evidence.angular_velocity(t, A, 0.1), np.tile(omega_world, (300, 1)), atol=1e-9)
    # A steady turn about a body axis: the world angular velocity is A(t) ω_body (= A0 ω_body here).
    omega_body = np.array([2.0, 0.4, -0.7])
    A = (A0 * Rotation.from_rotvec(np.outer(t, omega_body))).as_matrix()
    expected = np.einsum("nij,j->ni", A, omega_body)
    np.testing.assert_allclose(evidence.angular_velocity(t, A, 0.1), expected, atol=1e-9)


def _evaluation(rng, n=40):
    """An Evaluation of random poses, wrenches and twists (rows 3 and 9 without a rotation rate)."""
    t = np.arange(n) * 0.05
    quaternion = Rotation.random(n, random_state=3).as_quat()
    samples = Samples.build(t, rng.normal(size=(n, 3)), Rotation.from_quat(quaternion).as_matrix(),
                            rng.normal(size=(n, 3)) * 5.0, rng.normal(size=(n, 3)), quaternion)
    motion = evidence.Motion(rng.normal(size=(n, 3)), rng.normal(size=(n, 3)), np.ones(n, bool))
    motion.omega[[3, 9]] = np.nan  # rows without a measured rotation are left out
    return samples, motion, evidence.Evaluation(samples, motion)


@pytest.mark.parametrize("base", ["axial", "prismatic", "planar"])
def test_moments_of_a_base_in_one_batch_are_each_models_own(base):
    """add_moment_residuals pads the models' constraint rows to one batch: each model's
    E_n must be what moment_residual gives it alone."""
    rng = np.random.default_rng(7)
    samples, motion, evaluation = _evaluation(rng)
    n = len(samples.t)
    models = {f"{base}/{m}": make_model(f"{base}/{m}", rng) for m in ("rigid", "slip", "free")}
    poses = {key: evaluation.pose(model) for key, model in models.items()}
    residuals = {key: {"moment": np.full(n, np.nan)} for key in models}
    evidence.add_moment_residuals(residuals, models, evaluation, LENGTH_M, poses)
    use = np.flatnonzero(np.isfinite(motion.omega[:, 0]))
    for key, model in models.items():
        alone = evidence.moment_residual(model, *(pose[use] for pose in poses[key]), samples.force[use],
                                         samples.moment[use], motion.velocity[use], motion.omega[use], LENGTH_M)
        np.testing.assert_allclose(residuals[key]["moment"][use], np.linalg.norm(alone, axis=1), rtol=1e-9, atol=1e-12)
        assert np.all(np.isnan(residuals[key]["moment"][[3, 9]]))


def test_forces_of_the_free_models_in_one_batch_are_each_models_own():
    """residuals batches the free models' force projections (constraint rows 2, 2, 1):
    each E_f must be what force_residual gives the model alone."""
    rng = np.random.default_rng(8)
    samples, motion, evaluation = _evaluation(rng)
    models = {f"{b}/free": make_model(f"{b}/free", rng) for b in ("axial", "prismatic", "planar")}
    models["axial/slip"] = make_model("axial/slip", rng)
    out = evidence.residuals(models, evaluation)
    for key, model in models.items():
        if model.interaction != "free":
            assert np.all(np.isnan(out[key]["force_N"]))
            continue
        r_star = model.base_part.closest_point(samples.position)
        alone = np.linalg.norm(evidence.force_residual(model, r_star, samples.force, motion.velocity), axis=1)
        np.testing.assert_allclose(out[key]["force_N"], alone, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(out[key]["force"], alone / np.linalg.norm(samples.force, axis=1), rtol=1e-9)
