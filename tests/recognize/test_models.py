"""Tests of recognize.models: the nine constraint models of the catalogue.

Every Jacobian is checked against central finite differences, every closest
consistent pose against a brute-force search over the model's consistent
poses, and every model's degrees of freedom against the rank of its
constraint Jacobian at a consistent pose.
"""

import numpy as np
import pytest
from scipy.optimize import minimize, minimize_scalar
from scipy.spatial.transform import Rotation

from recognize.models import (
    BASES,
    INTERACTIONS,
    MODEL_KEYS,
    Arc,
    ConstraintModel,
    FixedOrientation,
    Line,
    Plane,
    RigidAxial,
    SlipAxis,
)
from recognize.models.orientation_parts import best_turn_about_axis

EXPECTED_DOF = {"axial/rigid": 1, "axial/slip": 2, "axial/free": 4,
                "prismatic/rigid": 1, "prismatic/slip": 2, "prismatic/free": 4,
                "planar/rigid": 2, "planar/slip": 3, "planar/free": 5}


def unit(v):
    return np.asarray(v, float) / np.linalg.norm(v)


def rot(axis, angle):
    """Rotation matrix about a unit axis, by scipy (independent of slipkit.core.rotations)."""
    return Rotation.from_rotvec(np.asarray(axis) * angle).as_matrix()


def perpendicular(axis, rng):
    v = rng.normal(size=3)
    return unit(v - (v @ axis) * axis)


def make_arc(rng):
    axis = unit(rng.normal(size=3))
    return Arc(center=rng.normal(size=3), axis=axis, radius=float(rng.uniform(0.1, 0.5)),
               zero_direction=perpendicular(axis, rng))


def make_base(base, rng):
    if base == "axial":
        return make_arc(rng)
    if base == "prismatic":
        return Line(origin=rng.normal(size=3), direction=unit(rng.normal(size=3)))
    return Plane(origin=rng.normal(size=3), normal=unit(rng.normal(size=3)))


def make_model(key, rng):
    base, interaction = key.split("/")
    part = make_base(base, rng)
    if interaction == "free":
        return ConstraintModel(part, "free", None)
    if interaction == "slip":
        return ConstraintModel(part, "slip", SlipAxis(tong_axis=unit(rng.normal(size=3)),
                                                      world_axis=unit(rng.normal(size=3))))
    if base == "axial":
        door_R_tong = Rotation.random(random_state=rng.integers(1 << 30)).as_matrix()
        return ConstraintModel(part, "rigid", RigidAxial(part, door_R_tong, 0.002, np.radians(1.0)))
    return ConstraintModel(part, "rigid",
                           FixedOrientation(Rotation.random(random_state=rng.integers(1 << 30)).as_matrix()))


def consistent_positions(part, n, rng):
    if isinstance(part, Arc):
        return part.point_at(rng.uniform(-np.pi, np.pi, n))
    if isinstance(part, Line):
        return part.point_at(rng.uniform(-0.5, 0.5, n))
    return part.point_at(rng.uniform(-0.5, 0.5, (n, 2)))


def slip_orientations(slip, n, rng):
    """Rotations ``Rot(s, psi) C`` with ``C s_bar = s``: every one keeps the tong axis on the world axis."""
    C = Rotation.align_vectors([slip.world_axis], [slip.tong_axis])[0].as_matrix()
    return np.stack([rot(slip.world_axis, psi) @ C for psi in rng.uniform(-np.pi, np.pi, n)])


def consistent_poses(model, n, rng):
    """Poses that satisfy ``model`` exactly, built from its definition."""
    part = model.orientation_part
    if isinstance(part, RigidAxial):
        theta = rng.uniform(-np.pi, np.pi, n)
        A = np.stack([rot(part.arc.axis, a) @ part.door_R_tong for a in theta])
        return part.arc.point_at(theta), A
    r = consistent_positions(model.base_part, n, rng)
    if part is None:
        return r, Rotation.random(n, random_state=rng.integers(1 << 30)).as_matrix()
    if isinstance(part, SlipAxis):
        return r, slip_orientations(part, n, rng)
    return r, np.broadcast_to(part.world_R_fixed, (n, 3, 3)).copy()


def perturbed(r, A, rng, position_m=0.01, angle_rad=0.05):
    dr = rng.normal(scale=position_m, size=r.shape)
    dq = Rotation.from_rotvec(rng.normal(scale=angle_rad, size=(len(r), 3))).as_matrix()
    return r + dr, dq @ A


def geodesic(A, B):
    return Rotation.from_matrix(np.swapaxes(A, -1, -2) @ B).magnitude()


# --- catalogue -------------------------------------------------------------------------------

def test_model_keys_are_the_nine_base_interaction_pairs():
    assert len(MODEL_KEYS) == 9 and len(set(MODEL_KEYS)) == 9
    assert set(MODEL_KEYS) == {f"{b}/{i}" for b in ("axial", "prismatic", "planar")
                               for i in ("rigid", "slip", "free")}
    assert set(BASES) == {"axial", "prismatic", "planar"} and set(INTERACTIONS) == {"rigid", "slip", "free"}


@pytest.mark.parametrize("key", MODEL_KEYS)
def test_model_key_and_dof(key):
    model = make_model(key, np.random.default_rng(1))
    assert model.key == key
    assert model.dof == EXPECTED_DOF[key]


# --- Φ, Φ_r, Φ_π ----------------------------------------------------------------------------

@pytest.mark.parametrize("key", MODEL_KEYS)
def test_constraints_vanish_on_consistent_poses(key):
    rng = np.random.default_rng(2)
    model = make_model(key, rng)
    r, A = consistent_poses(model, 25, rng)
    phi = model.constraints(r, A)
    assert phi.shape[0] == 25
    np.testing.assert_allclose(phi, 0.0, atol=1e-12)
    # ... and do not vanish off them (the check above could not fail otherwise).
    r_off, A_off = perturbed(r, A, rng)
    assert np.all(np.linalg.norm(model.constraints(r_off, A_off), axis=1) > 1e-5)


@pytest.mark.parametrize("key", MODEL_KEYS)
def test_jacobians_match_central_differences(key):
    rng = np.random.default_rng(3)
    model = make_model(key, rng)
    r, A = perturbed(*consistent_poses(model, 6, rng), rng, position_m=0.05, angle_rad=0.3)
    phi_r, phi_pi = model.jacobians(r, A)
    k = model.constraints(r, A).shape[1]
    assert phi_r.shape == phi_pi.shape == (6, k, 3)
    h = 1e-6
    for axis in range(3):
        step = np.zeros(3)
        step[axis] = h
        fd_r = (model.constraints(r + step, A) - model.constraints(r - step, A)) / (2 * h)
        np.testing.assert_allclose(phi_r[:, :, axis], fd_r, atol=1e-7)
        plus, minus = rot(np.eye(3)[axis], h), rot(np.eye(3)[axis], -h)
        fd_pi = (model.constraints(r, plus @ A) - model.constraints(r, minus @ A)) / (2 * h)
        np.testing.assert_allclose(phi_pi[:, :, axis], fd_pi, atol=1e-7)


@pytest.mark.parametrize("key", MODEL_KEYS)
def test_dof_is_six_minus_jacobian_rank(key):
    rng = np.random.default_rng(4)
    model = make_model(key, rng)
    r, A = consistent_poses(model, 5, rng)
    phi_r, phi_pi = model.jacobians(r, A)
    for J in np.concatenate([phi_r, phi_pi], axis=2):
        singular = np.linalg.svd(J, compute_uv=False)
        rank = int(np.sum(singular > 1e-9 * max(singular.max(), 1.0)))
        assert 6 - rank == model.dof == EXPECTED_DOF[key]


def test_rigid_axial_jacobian_annihilates_the_door_motion():
    """Turning the door by dθ moves the grasp point R dθ along the tangent and turns the
    tongs by dθ about the axis: a motion the constraint must allow to first order."""
    rng = np.random.default_rng(5)
    model = make_model("axial/rigid", rng)
    arc = model.base_part
    r, A = consistent_poses(model, 8, rng)
    phi_r, phi_pi = model.jacobians(r, A)
    twist_r = arc.radius * arc.tangent_at(arc.coordinate(r))
    residual = np.einsum("nkj,nj->nk", phi_r, twist_r) + phi_pi @ arc.axis
    np.testing.assert_allclose(residual, 0.0, atol=1e-12)


def test_slip_jacobian_allows_rotation_about_the_world_axis_only():
    rng = np.random.default_rng(6)
    model = make_model("prismatic/slip", rng)
    r, A = consistent_poses(model, 4, rng)
    _, phi_pi = model.jacobians(r, A)
    s = model.orientation_part.world_axis
    np.testing.assert_allclose(phi_pi @ s, 0.0, atol=1e-12)
    other = perpendicular(s, rng)
    assert np.all(np.linalg.norm(phi_pi @ other, axis=1) > 0.5)


# --- base parts: closest points, coordinates ----------------------------------------------------

def test_arc_closest_point_against_dense_search():
    rng = np.random.default_rng(7)
    arc = make_arc(rng)
    r = arc.point_at(rng.uniform(-np.pi, np.pi, 10)) + rng.normal(scale=0.1, size=(10, 3))
    r_star = arc.closest_point(r)
    grid = np.linspace(-np.pi, np.pi, 20001)
    circle = arc.point_at(grid)
    for p, p_star in zip(r, r_star):
        best = grid[np.argmin(np.linalg.norm(circle - p, axis=1))]
        refined = minimize_scalar(lambda a: np.linalg.norm(arc.point_at(np.array([a]))[0] - p),
                                  bounds=(best - 1e-3, best + 1e-3), method="bounded",
                                  options={"xatol": 1e-12}).x
        np.testing.assert_allclose(p_star, arc.point_at(np.array([refined]))[0], atol=1e-7)
    # The distance to the closest point is sqrt(h^2 + (rho - R)^2) (closed form).
    q = r - arc.center
    h = q @ arc.axis
    rho = np.linalg.norm(q - np.outer(h, arc.axis), axis=1)
    np.testing.assert_allclose(np.linalg.norm(r - r_star, axis=1), np.hypot(h, rho - arc.radius), rtol=1e-12)


def test_arc_coordinate_round_trip_and_sign():
    rng = np.random.default_rng(8)
    arc = make_arc(rng)
    angles = np.linspace(-np.pi + 1e-6, np.pi - 1e-6, 37)
    np.testing.assert_allclose(arc.coordinate(arc.point_at(angles)), angles, atol=1e-12)
    np.testing.assert_allclose(arc.point_at([0.0])[0], arc.center + arc.radius * arc.zero_direction, atol=1e-15)
    # Positive angles turn about the axis by the right-hand rule (scipy's rotation).
    for a in (0.3, 1.2, -2.0):
        expected = arc.center + arc.radius * rot(arc.axis, a) @ arc.zero_direction
        np.testing.assert_allclose(arc.point_at([a])[0], expected, atol=1e-12)
    off = arc.point_at(angles) + 0.05 * arc.axis + 0.02 * (arc.point_at(angles) - arc.center)
    np.testing.assert_allclose(arc.coordinate(off), angles, atol=1e-12)
    np.testing.assert_allclose(arc.point_at(arc.coordinate(off)), arc.closest_point(off), atol=1e-12)


def test_arc_tangent_is_the_derivative_of_point_at():
    rng = np.random.default_rng(9)
    arc = make_arc(rng)
    angles = rng.uniform(-3, 3, 8)
    h = 1e-6
    fd = (arc.point_at(angles + h) - arc.point_at(angles - h)) / (2 * h)
    np.testing.assert_allclose(arc.tangent_at(angles), fd / arc.radius, atol=1e-8)


def test_line_closest_point_coordinate_and_constraints():
    rng = np.random.default_rng(10)
    line = make_base("prismatic", rng)
    r = rng.normal(size=(10, 3))
    r_star = line.closest_point(r)
    for p, p_star in zip(r, r_star):
        s = minimize_scalar(lambda s: np.linalg.norm(line.origin + s * line.direction - p)).x
        np.testing.assert_allclose(p_star, line.origin + s * line.direction, atol=1e-6)
    # |Φ| is the distance to the line: Φ's rows are orthonormal and ⊥ direction.
    np.testing.assert_allclose(np.linalg.norm(line.constraints(r), axis=1),
                               np.linalg.norm(np.cross(r - line.origin, line.direction), axis=1), rtol=1e-12)
    travel = rng.uniform(-1, 1, 9)
    np.testing.assert_allclose(line.coordinate(line.point_at(travel)), travel, atol=1e-12)
    np.testing.assert_allclose(line.tangent_at(line.coordinate(r_star)), np.broadcast_to(line.direction, r.shape))


def test_plane_closest_point_coordinate_and_axes():
    rng = np.random.default_rng(11)
    plane = make_base("planar", rng)
    axes = plane.plane_axes
    np.testing.assert_allclose(axes @ axes.T, np.eye(2), atol=1e-12)
    np.testing.assert_allclose(np.cross(axes[0], axes[1]), plane.normal, atol=1e-12)
    params = plane.to_parameters()
    np.testing.assert_allclose(np.cross(*params["plane_axes"]), params["normal"], atol=1e-12)
    r = rng.normal(size=(6, 3))
    r_star = plane.closest_point(r)
    for p, p_star in zip(r, r_star):
        uv = minimize(lambda uv: np.sum((plane.origin + uv @ axes - p) ** 2), np.zeros(2), tol=1e-14).x
        np.testing.assert_allclose(p_star, plane.origin + uv @ axes, atol=1e-6)
    np.testing.assert_allclose(np.abs(plane.constraints(r)[:, 0]), np.linalg.norm(r - r_star, axis=1), rtol=1e-12)
    uv = rng.uniform(-1, 1, (7, 2))
    np.testing.assert_allclose(plane.coordinate(plane.point_at(uv)), uv, atol=1e-12)


# --- interactions: closest orientations -------------------------------------------------------

@pytest.mark.parametrize("base", BASES)
def test_slip_closest_pose_against_dense_search(base):
    rng = np.random.default_rng(12)
    model = make_model(f"{base}/slip", rng)
    slip = model.orientation_part
    r, A = perturbed(*consistent_poses(model, 8, rng), rng, angle_rad=0.4)
    r_star, A_star = model.closest_pose(r, A)
    np.testing.assert_allclose(A_star @ slip.tong_axis, np.broadcast_to(slip.world_axis, (8, 3)), atol=1e-12)
    np.testing.assert_allclose(np.swapaxes(A_star, 1, 2) @ A_star, np.broadcast_to(np.eye(3), A.shape), atol=1e-12)
    np.testing.assert_allclose(r_star, model.base_part.closest_point(r), atol=1e-15)
    C = Rotation.align_vectors([slip.world_axis], [slip.tong_axis])[0].as_matrix()
    psi = np.linspace(-np.pi, np.pi, 36001)
    candidates = Rotation.from_rotvec(np.outer(psi, slip.world_axis)).as_matrix() @ C
    for a, a_star in zip(A, A_star):
        angles = geodesic(candidates, np.broadcast_to(a, candidates.shape))
        assert geodesic(a_star, a) <= angles.min() + 1e-9
        best = candidates[np.argmin(angles)]
        assert geodesic(best, a_star) < 2e-4
        # The optimum is the angle between the tong axis and the world axis (closed form).
        np.testing.assert_allclose(geodesic(a_star, a), np.arccos(np.clip((a @ slip.tong_axis) @ slip.world_axis,
                                                                          -1, 1)), atol=1e-9)


@pytest.mark.parametrize("base", ("prismatic", "planar"))
def test_fixed_orientation_closest_pose(base):
    rng = np.random.default_rng(13)
    model = make_model(f"{base}/rigid", rng)
    r, A = perturbed(*consistent_poses(model, 5, rng), rng)
    r_star, A_star = model.closest_pose(r, A)
    np.testing.assert_allclose(A_star, np.broadcast_to(model.orientation_part.world_R_fixed, A.shape))
    np.testing.assert_allclose(r_star, model.base_part.closest_point(r))
    np.testing.assert_allclose(model.constraints(r_star, A_star), 0.0, atol=1e-12)


@pytest.mark.parametrize("base", BASES)
def test_free_closest_pose_keeps_the_orientation(base):
    rng = np.random.default_rng(14)
    model = make_model(f"{base}/free", rng)
    r, A = perturbed(*consistent_poses(model, 5, rng), rng)
    r_star, A_star = model.closest_pose(r, A)
    np.testing.assert_array_equal(A_star, A)
    np.testing.assert_allclose(model.constraints(r_star, A_star), 0.0, atol=1e-12)
    r_only, none = model.closest_pose(r, None)
    assert none is None
    np.testing.assert_allclose(r_only, r_star)


def test_slip_closest_pose_without_orientation_gives_the_base_point():
    rng = np.random.default_rng(15)
    model = make_model("axial/slip", rng)
    r = rng.normal(size=(4, 3))
    r_star, A_star = model.closest_pose(r, None)
    assert A_star is None
    np.testing.assert_allclose(r_star, model.base_part.closest_point(r))


def test_rigid_axial_parameters_follow_the_paper():
    rng = np.random.default_rng(16)
    model = make_model("axial/rigid", rng)
    rigid, arc = model.orientation_part, model.base_part
    assert np.isclose(np.linalg.norm(rigid.l_bar), arc.radius)
    assert np.isclose(rigid.l_bar @ rigid.t_bar, 0.0, atol=1e-12)  # eq. 4
    assert np.isclose(np.linalg.norm(rigid.t_bar), 1.0)
    r, A = consistent_poses(model, 10, rng)
    # eq. 1: the tong-frame vector l_bar reaches from the grasp point to the centre.
    np.testing.assert_allclose(r + A @ rigid.l_bar, np.broadcast_to(arc.center, r.shape), atol=1e-12)


def test_rigid_axial_closest_pose_against_dense_search():
    """The closed form minimises the documented weighted cost to second order."""
    rng = np.random.default_rng(17)
    model = make_model("axial/rigid", rng)
    rigid, arc = model.orientation_part, model.base_part
    sp, so = rigid.position_scale_m, rigid.orientation_scale_rad
    r, A = consistent_poses(model, 12, rng)
    # Position and orientation pulled in different directions along the door (a few noise levels).
    theta = arc.coordinate(r)
    r = arc.point_at(theta + rng.normal(scale=0.01, size=12)) + rng.normal(scale=0.002, size=r.shape)
    A = Rotation.from_rotvec(rng.normal(scale=0.02, size=(12, 3))).as_matrix() @ A
    r_star, A_star = model.closest_pose(r, A)
    np.testing.assert_allclose(model.constraints(r_star, A_star), 0.0, atol=1e-12)
    theta_star = arc.coordinate(r_star)
    np.testing.assert_allclose(A_star, np.stack([rot(arc.axis, a) @ rigid.door_R_tong for a in theta_star]),
                               atol=1e-12)

    def cost(th, p, a):
        points = arc.point_at(th)
        turned = Rotation.from_rotvec(np.outer(th, arc.axis)).as_matrix() @ rigid.door_R_tong
        return (np.sum((points - p) ** 2, axis=1) / sp**2
                + geodesic(turned, np.broadcast_to(a, turned.shape)) ** 2 / so**2)

    for p, a, th0, th_star in zip(r, A, theta, theta_star):
        grid = th0 + np.linspace(-0.2, 0.2, 4001)
        values = cost(grid, p, a)
        best = grid[np.argmin(values)]
        assert abs(np.angle(np.exp(1j * (th_star - best)))) < 1.5e-3
        assert cost(np.array([th_star]), p, a)[0] <= values.min() * 1.01 + 1e-6


def test_rigid_axial_weights_follow_the_scales():
    """With a precise tracker orientation the door angle follows the orientation; with a
    precise position it follows the position."""
    rng = np.random.default_rng(18)
    arc = make_arc(rng)
    door_R_tong = Rotation.random(random_state=3).as_matrix()
    r = arc.point_at(np.array([0.5]))
    A = rot(arc.axis, 0.55)[None] @ door_R_tong
    trust_orientation = RigidAxial(arc, door_R_tong, 1.0, 1e-6)
    trust_position = RigidAxial(arc, door_R_tong, 1e-6, 1.0)
    np.testing.assert_allclose(trust_orientation.angles(r, A), 0.55, atol=1e-6)
    np.testing.assert_allclose(trust_position.angles(r, A), 0.5, atol=1e-6)


def test_best_turn_about_axis_against_grid():
    rng = np.random.default_rng(19)
    axis = unit(rng.normal(size=3))
    C = Rotation.random(6, random_state=4).as_matrix()
    theta = best_turn_about_axis(axis, C)
    grid = np.linspace(-np.pi, np.pi, 72001)
    turns = Rotation.from_rotvec(np.outer(grid, axis)).as_matrix()
    for c, th in zip(C, theta):
        traces = np.einsum("gji,ji->g", turns, c)
        best = grid[np.argmax(traces)]
        assert abs(np.angle(np.exp(1j * (th - best)))) < 2e-4


def test_best_turn_about_axis_of_a_product_is_that_of_the_product():
    rng = np.random.default_rng(20)
    axis = unit(rng.normal(size=3))
    A, R = Rotation.random(10, random_state=5).as_matrix(), Rotation.random(random_state=6).as_matrix()
    np.testing.assert_allclose(best_turn_about_axis(axis, A, R), best_turn_about_axis(axis, A @ R), atol=1e-12)


def test_slip_closest_pose_is_kept_for_equal_orientations_only():
    """The models that share one slip part ask it in turn for the same
    orientations: equal ones get the kept (read-only) answer, others their own."""
    rng = np.random.default_rng(21)
    slip = SlipAxis(tong_axis=unit(rng.normal(size=3)), world_axis=unit(rng.normal(size=3)))
    A = Rotation.random(12, random_state=7).as_matrix()
    _, first = slip.closest_pose(None, A)
    _, again = slip.closest_pose(None, A.copy())
    assert again is first and not first.flags.writeable
    B = A.copy()
    B[3] = rot(unit(rng.normal(size=3)), 0.3) @ B[3]
    _, other = slip.closest_pose(None, B)
    fresh = SlipAxis(tong_axis=slip.tong_axis, world_axis=slip.world_axis).closest_pose(None, B)[1]
    np.testing.assert_allclose(other, fresh, atol=0)
    assert not np.allclose(other[3], first[3])
