"""The constraint classes: point and coordinate are inverse, the tangent is
the derivative of the point, the normal is perpendicular to it, and the
handle's turn moves the grasp point along the constraint."""

import numpy as np
import pytest

from slipkit.core.constraints import CONSTRAINTS, Hinge, Plane, Rail
from slipkit.core.rotations import unit


def _hinge(rng) -> Hinge:
    axis = unit(rng.normal(size=3))
    zero = unit(np.cross(axis, rng.normal(size=3)))
    return Hinge(rng.normal(size=3), axis, float(rng.uniform(0.1, 0.6)), zero)


def _rail(rng) -> Rail:
    return Rail(rng.normal(size=3), unit(rng.normal(size=3)))


def _plane(rng) -> Plane:
    return Plane(rng.normal(size=3), unit(rng.normal(size=3)))


MAKERS = {"axial": _hinge, "prismatic": _rail, "planar": _plane}


def _coordinates(base, rng, n=9):
    if base == "axial":
        return rng.uniform(-3.0, 3.0, n)    # rad, inside (-pi, pi]
    if base == "prismatic":
        return rng.uniform(-0.5, 0.5, n)    # m
    return rng.uniform(-0.5, 0.5, (n, 2))   # (u, v), m


def _closest_point(constraint, point):
    """The nearest point of the constraint, computed without the class."""
    if constraint.base == "axial":
        offset = point - constraint.center
        radial = offset - (offset @ constraint.axis) * constraint.axis
        return constraint.center + constraint.radius * radial / np.linalg.norm(radial)
    if constraint.base == "prismatic":
        return constraint.origin + ((point - constraint.origin) @ constraint.direction) * constraint.direction
    return point - ((point - constraint.origin) @ constraint.normal) * constraint.normal


@pytest.mark.parametrize("base", sorted(MAKERS))
def test_point_at_and_coordinate_are_inverse(base):
    rng = np.random.default_rng(1)
    constraint = MAKERS[base](rng)
    assert isinstance(constraint, CONSTRAINTS[base])
    coordinate = _coordinates(base, rng)
    points = constraint.point_at(coordinate)
    assert points.shape == (len(coordinate), 3)
    np.testing.assert_allclose(constraint.coordinate(points), coordinate, atol=1e-12)
    # A point off the constraint: its coordinate is that of its projection.
    for point in rng.normal(size=(6, 3)):
        np.testing.assert_allclose(constraint.point_at(constraint.coordinate(point)),
                                   _closest_point(constraint, point), atol=1e-12)


@pytest.mark.parametrize("base", sorted(MAKERS))
def test_one_coordinate_gives_one_point(base):
    rng = np.random.default_rng(2)
    constraint = MAKERS[base](rng)
    coordinate = _coordinates(base, rng, 1)[0]
    point = constraint.point_at(coordinate)
    assert point.shape == (3,)
    np.testing.assert_allclose(point, constraint.point_at(np.array([coordinate]))[0], atol=0)
    np.testing.assert_allclose(constraint.coordinate(point), coordinate, atol=1e-12)


@pytest.mark.parametrize("base", ["axial", "prismatic"])
def test_tangent_is_the_finite_difference_of_point_at(base):
    rng = np.random.default_rng(3)
    constraint = MAKERS[base](rng)
    c, h = _coordinates(base, rng), 1e-6
    derivative = (constraint.point_at(c + h) - constraint.point_at(c - h)) / (2 * h)
    scale = constraint.radius if base == "axial" else 1.0  # |d point / d angle| = radius
    np.testing.assert_allclose(constraint.tangent_at(c), derivative / scale, atol=1e-8)
    np.testing.assert_allclose(np.linalg.norm(constraint.tangent_at(c), axis=1), 1.0, atol=1e-12)


def test_plane_tangents_are_the_partial_derivatives_of_point_at():
    rng = np.random.default_rng(4)
    plane = _plane(rng)
    uv, h = _coordinates("planar", rng), 1e-6
    tangents = plane.tangent_at(uv)
    assert tangents.shape == (len(uv), 2, 3)
    for k, step in enumerate(np.eye(2) * h):
        derivative = (plane.point_at(uv + step) - plane.point_at(uv - step)) / (2 * h)
        np.testing.assert_allclose(tangents[:, k], derivative, atol=1e-8)
    np.testing.assert_allclose(np.cross(tangents[0, 0], tangents[0, 1]), plane.normal, atol=1e-12)


@pytest.mark.parametrize("base", sorted(MAKERS))
def test_normal_is_a_unit_vector_orthogonal_to_the_motion(base):
    rng = np.random.default_rng(5)
    constraint = MAKERS[base](rng)
    c = _coordinates(base, rng)
    normal, tangent = constraint.normal_at(c), constraint.tangent_at(c)
    np.testing.assert_allclose(np.linalg.norm(normal, axis=1), 1.0, atol=1e-12)
    along = np.einsum("nj,nj->n", normal, tangent) if base != "planar" else np.einsum("nj,nkj->nk", normal, tangent)
    np.testing.assert_allclose(along, 0.0, atol=1e-12)
    if base == "axial":  # the arc's normal points at the centre
        np.testing.assert_allclose(constraint.point_at(c) + constraint.radius * normal,
                                   np.broadcast_to(constraint.center, (len(c), 3)), atol=1e-12)


def test_the_hinge_turn_carries_the_grasp_point_along_the_arc():
    rng = np.random.default_rng(6)
    hinge = _hinge(rng)
    angles = np.sort(_coordinates("axial", rng))
    turned = hinge.turn(angles) @ (hinge.point_at(angles[0]) - hinge.center) + hinge.center
    np.testing.assert_allclose(turned, hinge.point_at(angles), atol=1e-12)
    for straight, c in ((_rail(rng), _coordinates("prismatic", rng)), (_plane(rng), _coordinates("planar", rng))):
        np.testing.assert_allclose(straight.turn(c), np.broadcast_to(np.eye(3), (len(c), 3, 3)), atol=0)


def test_orthonormal_repairs_hand_typed_vectors_and_keeps_the_circle():
    """An axis typed to three decimals and a zero direction slightly off
    perpendicular: the orthonormal hinge has exact unit, perpendicular axes,
    the same centre and radius, and its angle 0 still points the typed way."""
    hinge = Hinge(np.array([0.5, 0.0, 0.4]), np.array([0.0, 0.0, 1.0004]), 0.3, np.array([0.9996, 0.0, 0.02]))
    exact = hinge.orthonormal()
    assert np.linalg.norm(exact.axis) == pytest.approx(1.0, abs=1e-15)
    assert np.linalg.norm(exact.zero_direction) == pytest.approx(1.0, abs=1e-15)
    assert abs(exact.axis @ exact.zero_direction) < 1e-15
    np.testing.assert_allclose(exact.point_at(0.0), [0.8, 0.0, 0.4], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(exact.point_at(np.linspace(0, 6, 7)) - hinge.center, axis=1), 0.3)


def test_a_hinge_without_zero_direction_takes_angle_zero_towards_a_given_point():
    hinge = Hinge(np.zeros(3), np.array([0.0, 0.0, 1.0]), 0.25)
    np.testing.assert_allclose(hinge.orthonormal(toward=[0.0, 2.0, 5.0]).point_at(0.0), [0.0, 0.25, 0.0],
                               atol=1e-12)
    free = hinge.orthonormal()
    assert abs(free.zero_direction @ free.axis) < 1e-15  # some direction across the axis
    assert "zero_direction" not in hinge.to_parameters()


@pytest.mark.parametrize("base", sorted(MAKERS))
def test_parameters_come_back_as_given(base):
    constraint = MAKERS[base](np.random.default_rng(7))
    parameters = constraint.to_parameters()
    again = CONSTRAINTS[base].from_parameters(parameters)
    assert again.to_parameters() == parameters
