"""Tests of recognize.models.parts: every base and orientation part of the
catalogue is what its Protocol says, in members and in meaning (checked on
poses built here, not by the parts' own fitting)."""

import dataclasses
import inspect

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from recognize.models import Arc, BasePart, FixedOrientation, Line, OrientationPart, Plane, RigidAxial, SlipAxis

AXIS = np.array([0.0, 0.0, 1.0])
BASE_PARTS = {
    "arc": Arc(center=np.array([0.6, 0.4, 0.9]), axis=AXIS, radius=0.4, zero_direction=np.array([-1.0, 0.0, 0.0])),
    "line": Line(origin=np.array([0.3, 0.4, 0.8]), direction=np.array([0.0, -1.0, 0.0])),
    "plane": Plane(origin=np.array([0.3, 0.4, 0.8]), normal=np.array([0.0, 0.6, 0.8])),
}
ORIENTATION_PARTS = {
    "rigid axial": RigidAxial(BASE_PARTS["arc"], Rotation.from_rotvec([0.1, -0.2, 0.3]).as_matrix(), 1e-3, 1e-2),
    "fixed": FixedOrientation(Rotation.from_rotvec([0.4, 0.1, -0.2]).as_matrix()),
    "slip": SlipAxis(tong_axis=AXIS, world_axis=np.array([0.0, 1.0, 0.0])),
}


def _protocol_methods(protocol):
    return {name: value for name, value in vars(protocol).items()
            if inspect.isfunction(value) and not name.startswith("_")}


def _poses(n=25, seed=0):
    rng = np.random.default_rng(seed)
    return rng.normal([0.5, 0.3, 0.9], 0.2, (n, 3)), Rotation.random(n, random_state=seed).as_matrix()


@pytest.mark.parametrize("name", BASE_PARTS)
def test_every_base_part_is_a_base_part_and_no_orientation_part(name):
    part = BASE_PARTS[name]
    assert isinstance(part, BasePart)
    assert not isinstance(part, OrientationPart)
    assert part.base in ("axial", "prismatic", "planar") and part.dof in (1, 2)


@pytest.mark.parametrize("name", ORIENTATION_PARTS)
def test_every_orientation_part_is_an_orientation_part_and_no_base_part(name):
    part = ORIENTATION_PARTS[name]
    assert isinstance(part, OrientationPart)
    assert not isinstance(part, BasePart)


@pytest.mark.parametrize("protocol, parts", [(BasePart, BASE_PARTS), (OrientationPart, ORIENTATION_PARTS)])
def test_each_method_takes_the_protocols_number_of_arguments(protocol, parts):
    for method_name, declared in _protocol_methods(protocol).items():
        expected = len(inspect.signature(declared).parameters)
        for part in parts.values():
            assert len(inspect.signature(getattr(type(part), method_name)).parameters) == expected, \
                f"{type(part).__name__}.{method_name}"


def test_a_part_missing_one_member_is_none():
    class NoJacobian:
        base, dof = "axial", 1

        def constraints(self, r):
            return r[:, :1]

        def closest_point(self, r):
            return r

        def coordinate(self, r):
            return r[:, 0]

        def point_at(self, coordinate):
            return np.outer(coordinate, [1.0, 0.0, 0.0])

        def to_parameters(self):
            return {}

    assert not isinstance(NoJacobian(), BasePart)
    NoJacobian.position_jacobian = lambda self, r: np.zeros((len(r), 1, 3))
    assert isinstance(NoJacobian(), BasePart)


@pytest.mark.parametrize("name", BASE_PARTS)
def test_a_base_part_means_what_the_protocol_says(name):
    part = BASE_PARTS[name]
    r, _ = _poses()
    on = part.closest_point(r)
    phi = part.constraints(on)
    assert phi.ndim == 2 and len(phi) == len(r)
    np.testing.assert_allclose(phi, 0.0, atol=1e-12)  # closest points lie on the constraint
    np.testing.assert_allclose(part.point_at(part.coordinate(on)), on, atol=1e-12)  # and back
    np.testing.assert_allclose(part.closest_point(on), on, atol=1e-12)
    assert np.all(np.linalg.norm(r - on, axis=1) <= np.linalg.norm(r - np.roll(on, 1, axis=0), axis=1) + 1e-12)
    jacobian = part.position_jacobian(r)
    assert jacobian.shape == phi.shape + (3,)
    step = 1e-6 * np.array([0.3, -0.5, 0.8])
    finite_difference = (part.constraints(r + step) - part.constraints(r - step)) / 2.0
    np.testing.assert_allclose(finite_difference, jacobian @ step, atol=1e-12)
    assert set(part.to_parameters()) >= {"origin", "direction"} or set(part.to_parameters()) >= {"axis", "center"} \
        or set(part.to_parameters()) >= {"normal", "origin"}


@pytest.mark.parametrize("name", ORIENTATION_PARTS)
def test_an_orientation_part_means_what_the_protocol_says(name):
    part = ORIENTATION_PARTS[name]
    r, A = _poses()
    r_star, A_star = part.closest_pose(r, A)
    r_star = BASE_PARTS["arc"].closest_point(r) if r_star is None else r_star
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", A_star, A_star), np.broadcast_to(np.eye(3), A.shape),
                               atol=1e-12)  # rotations
    phi = part.constraints(r_star, A_star)
    np.testing.assert_allclose(phi, 0.0, atol=1e-9)  # the closest pose is consistent
    phi_r, phi_pi = part.jacobians(r, A)
    assert phi_r.shape == phi_pi.shape == part.constraints(r, A).shape + (3,)
    turn = 1e-6 * np.array([0.2, 0.7, -0.4])
    turned = Rotation.from_rotvec(turn).as_matrix()
    finite_difference = (part.constraints(r, turned @ A) - part.constraints(r, turned.T @ A)) / 2.0
    np.testing.assert_allclose(finite_difference, phi_pi @ turn, atol=1e-10)


@pytest.mark.parametrize("name", ["arc", "line"])
def test_closest_points_asked_again_are_the_first_answer_and_new_points_get_their_own(name):
    """A line's and an arc's closest points are kept for the points they were asked
    for (the base test, the evidence and the result ask for the same rows): asked
    again for equal points (a copy), the same read-only answer; for other points, or
    the first points changed in place afterwards, a fresh one, equal to what a part
    that never answered gives."""
    part, (r, _) = BASE_PARTS[name], _poses(seed=3)
    fresh = dataclasses.replace(part)  # the same fields, nothing kept
    first = part.closest_point(r)
    assert part.closest_point(r.copy()) is first
    assert not first.flags.writeable
    np.testing.assert_array_equal(first, fresh.closest_point(r))
    r[4] += 0.1  # the caller's array changed in place: the kept copy of its points no longer matches
    moved = part.closest_point(r)
    assert moved is not first
    np.testing.assert_array_equal(moved, dataclasses.replace(part).closest_point(r))
    assert np.linalg.norm(moved[4] - first[4]) > 1e-3
