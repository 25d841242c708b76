"""The collision-avoidance rows (execute.qp.collision_avoidance_limit) against finite differences of
coal's distances: each row's distance change, its sign and the obstacle's own motion."""

import numpy as np
import pinocchio as pin
import pytest

from execute.environment import Environment, Obstacle
from execute.environment_check import EnvironmentCheck
from execute.qp.collision_avoidance_limit import CollisionAvoidanceLimit
from robots.arms import load_arm


def _box(centre, R=np.eye(3)):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, centre
    return T


def _scene(panda):
    """A fixed wall beside the arm and a leaf that slides 2 cm per sample along y."""
    wall = Obstacle("wall", np.array([0.6, 0.05, 0.8]), _box([0.35, 0.28, 0.4]))
    slide = np.array([_box([0.45, -0.3 + 0.02 * k, 0.35]) for k in range(4)])
    leaf = Obstacle("leaf", np.array([0.1, 0.02, 0.4]), slide)
    environment = Environment([wall, leaf], np.array([-1.0, 0, 0]), "test")
    return EnvironmentCheck(panda, environment, pin.SE3.Identity())


def _close_configuration(limit, panda, rng, want, k=0):
    for _ in range(400):
        q = rng.uniform(panda.lower_limits, panda.upper_limits)
        pairs = [p for p in limit.pairs(q, k, k + 1) if want(p) and p["distance"] > 0.005]
        if pairs:
            return q, pairs
    raise AssertionError("no configuration with a close pair of that kind")


def _finite_difference_check(limit, q, pairs, rng, k, k_next):
    epsilon = 1e-4
    for pair in pairs:
        along = pair["G"] / np.linalg.norm(pair["G"])
        for dq in (epsilon * along, -epsilon * along, epsilon * _unit(rng.normal(size=len(q)))):
            limit._place(q + dq, k_next)
            after = limit._distance(*pair["ids"])[0]
            # G dq <= h says -(d_after - d) <= h: the row's G is minus the distance's gradient
            # (along G the distance falls, against it it grows: the sign).
            predicted = -pair["G"] @ dq
            assert after - pair["distance"] == pytest.approx(predicted, abs=2e-7 + 0.05 * abs(predicted)), \
                pair["names"]
        assert -pair["G"] @ along < -1e-3  # a gradient that says something


def _unit(v):
    return v / np.linalg.norm(v)


def test_rows_against_fixed_obstacles_and_self_pairs_match_finite_differences():
    panda = load_arm("panda")
    rng = np.random.default_rng(3)
    limit = CollisionAvoidanceLimit(panda, _scene(panda), influence_m=0.1)
    for want in (lambda p: p["names"][1] == "wall", lambda p: p["names"][1].startswith("panda")):
        q, pairs = _close_configuration(limit, panda, rng, want)
        _finite_difference_check(limit, q, [p for p in pairs if want(p)], rng, 0, 0)


def test_a_moving_obstacle_is_fed_forward():
    panda = load_arm("panda")
    rng = np.random.default_rng(5)
    limit = CollisionAvoidanceLimit(panda, _scene(panda), influence_m=0.1, self_pairs=False)
    q, pairs = _close_configuration(limit, panda, rng, lambda p: p["names"][1] == "leaf", k=1)
    pair = next(p for p in pairs if p["names"][1] == "leaf")
    # Standing still (dq = 0) while the leaf slides 2 cm: the distance changes by the
    # feed-forward n^T db, which h carries: h - gain max(d - d_s, 0) = -n^T db.
    moved = limit.pairs(q, 1, 2)
    pair = next(p for p in moved if p["ids"] == pair["ids"])
    feed_forward = pair["h"] - limit.gain * max(pair["distance"] - limit.safety, 0.0)
    limit._place(q, 2)
    after = limit._distance(*pair["ids"])[0]
    assert after - pair["distance"] == pytest.approx(feed_forward, abs=2e-3)  # a 2 cm slide, first order
    assert abs(feed_forward) > 1e-3


def test_the_row_keeps_a_pair_from_closing_faster_than_the_damper_allows():
    panda = load_arm("panda")
    rng = np.random.default_rng(3)
    limit = CollisionAvoidanceLimit(panda, _scene(panda), influence_m=0.1, self_pairs=False)
    q, pairs = _close_configuration(limit, panda, rng, lambda p: p["names"][1] == "wall")
    pair = pairs[0]
    # The step straight into the wall that the row allows at most: distance falls by h.
    direction = pair["G"] / (pair["G"] @ pair["G"])
    dq = direction * pair["h"] * 0.01  # a hundredth of it: the linearisation holds
    limit._place(q + dq, 0)
    after = limit._distance(*pair["ids"])[0]
    assert after == pytest.approx(pair["distance"] - 0.01 * pair["h"], abs=1e-6)
    assert pair["h"] == pytest.approx(limit.gain * (pair["distance"] - limit.safety))


def test_broadphase_measures_only_pairs_that_can_be_close():
    panda = load_arm("panda")
    limit = CollisionAvoidanceLimit(panda, _scene(panda), influence_m=0.05)
    calls = []
    measure = limit._distance
    limit._distance = lambda first, second: calls.append((first, second)) or measure(first, second)
    rng = np.random.default_rng(1)
    total = len(limit.arm_ids) * 2 + len(limit.self_pairs)
    for _ in range(20):
        q = rng.uniform(panda.lower_limits, panda.upper_limits)
        calls.clear()
        rows = limit.pairs(q, 0, 1)
        assert len(calls) < total
        # Every pair within d_i is found: check against measuring all obstacle pairs.
        limit._place(q, 0)
        for m, first in enumerate(limit.arm_ids):
            for index, _ in limit.obstacles:
                if measure(first, index)[0] < 0.05:
                    assert (first, index) in [r["ids"] for r in rows] or len(rows) == limit.max_rows


@pytest.mark.parametrize("arm_name", ["panda", "ur5"])
def test_distances_to_the_hulls_are_never_more_than_to_the_meshes(arm_name):
    """The rows measure each link mesh's convex hull, which contains the mesh: its distance to a
    box is at most the mesh's (coal's BVH distance), and the hull reaches every mesh vertex."""
    import coal

    from execute.qp.collision_avoidance_limit import convex_hull

    arm = load_arm(arm_name)
    rng = np.random.default_rng(5)
    box, request, identity = coal.Box(0.4, 0.4, 0.02), coal.DistanceRequest(), coal.Transform3s()
    meshes = [g.geometry for g in arm.collision_model.geometryObjects if hasattr(g.geometry, "buildConvexHull")]
    assert meshes
    closer = 0
    for mesh in meshes:
        hull = convex_hull(mesh)
        vertices = np.array(mesh.vertices())
        for _ in range(40):
            R = pin.exp3(rng.normal(size=3))
            placed = coal.Transform3s(R, rng.normal(scale=0.3, size=3))
            to_mesh = coal.distance(mesh, identity, box, placed, request, coal.DistanceResult())
            to_hull = coal.distance(hull, identity, box, placed, request, coal.DistanceResult())
            assert to_hull <= to_mesh + 1e-6  # GJK stops within its tolerance (about 1e-7 m here)
            closer += to_hull < to_mesh - 1e-4
        # every vertex lies in the hull: its support in any direction reaches the vertices' furthest
        for direction in rng.normal(size=(20, 3)):
            points = np.array(hull.points())
            assert (points @ direction).max() >= (vertices @ direction).max() - 1e-9
    assert closer > 0  # the hull is not the mesh itself: concave links are closer as hulls
