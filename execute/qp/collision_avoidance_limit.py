"""Limit: the arm kept clear of the environment and of itself (a velocity damper, displacement form).

For each close pair, an arm geometry against an obstacle or the two arm geometries of a
self-collision pair, at signed distance ``d`` (coal) with witness points ``a`` (on the
arm) and ``b``, and ``n`` the unit normal from ``b`` to ``a``:

    -n^T (J_a - J_b) dq  <=  xi max(d - d_s, 0) - n^T db          (for d < d_i)

``J_a`` (3, n) is the linear Jacobian of the point ``a`` fixed on its link (base frame),
``J_b`` the same for ``b`` on a self pair (zero for an obstacle), ``db`` the obstacle's own
displacement at ``b`` over the step: a door leaf, crank arm or drawer front moves with
the handle from one sample to the next, and its motion is fed forward (zero for fixed
obstacles). To first order the distance after the step is ``d + n^T (J_a - J_b) dq -
n^T db``, so a pair closes by at most the fraction ``xi`` of its gap above ``d_s`` per
step and never below ``d_s`` (Faverjon and Tournassoud's velocity damper). The variable
is the step, as in the rest of the QP, and ``xi`` has no unit (mink's
``CollisionAvoidanceLimit`` writes ``gain (d - d_min) / dt`` against the step, which
mixes the two). A pair already inside ``d_s`` may not close further.

Distances are to each link mesh's convex hull (coal's GJK), which contains the mesh: a
hull distance is never more than the mesh's. Broadphase: each arm geometry's bounding sphere (coal's local AABB centre and radius,
carried by its joint). A pair is measured exactly (``coal.distance``) only when a lower
bound on its distance is below ``d_i``: the sphere's distance to an obstacle box, or
between the two spheres of a self pair. At most ``max_rows`` rows, the closest pairs.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from slipkit.core.rotations import skew

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def convex_hull(shape):
    """The convex hull of a mesh (coal, by qhull; built once per mesh and kept on it), or the
    shape itself (boxes, cylinders, ...).

    Not ``buildConvexRepresentation``: that takes the mesh's own triangles for the faces of a
    convex shape, and GJK's support search over a non-convex mesh's triangles stops at a
    local extreme, a distance up to 35 cm too large on the UR5's forearm
    (tests/execute/qp/test_collision_avoidance_limit.py compares the hulls with the meshes)."""
    if not hasattr(shape, "buildConvexHull"):
        return shape
    if shape.convex is None:
        shape.buildConvexHull(False, "Qt")
    return shape.convex


class CollisionAvoidanceLimit:
    """Rows ``G dq <= h`` for ``arm`` against ``contact``'s obstacles
    (an :class:`execute.environment_check.EnvironmentCheck`, or None) and its own
    self-collision pairs (``self_pairs``).

    ``influence_m`` is ``d_i``, ``safety_m`` ``d_s`` (above the environment's
    clearance, so that the check's margin holds), ``gain`` ``xi``. Not thread safe.
    """

    def __init__(self, arm, contact=None, self_pairs: bool = True, influence_m: float = 0.05,
                 safety_m: float = 0.012, gain: float = 0.5, max_rows: int = 8):
        import coal

        self.model, self.data = arm.model, arm.model.createData()
        self.influence, self.safety, self.gain, self.max_rows = influence_m, safety_m, gain, max_rows
        self.contact = contact
        geometry_model = contact.geometry_model if contact is not None else arm.collision_model
        self.geometry_model, self.geometry_data = geometry_model, geometry_model.createData()
        objects = geometry_model.geometryObjects
        obstacle_ids = list(contact.obstacle_ids) if contact is not None else []
        self.arm_ids = [i for i in range(geometry_model.ngeoms) if i not in obstacle_ids]
        self.names = [g.name for g in objects]
        # Distances to each mesh's convex hull (GJK, a few microseconds; the mesh's BVH costs
        # a hundred): never more than the mesh's own, so the rows stay on the safe side.
        self.shapes = [convex_hull(g.geometry) for g in objects]
        centres, radii = [], []
        for i in self.arm_ids:
            shape = objects[i].geometry
            shape.computeLocalAABB()
            centres.append(objects[i].placement.act(np.array(shape.aabb_center)))
            radii.append(shape.aabb_radius)
        self.joint_of = np.array([objects[i].parentJoint for i in self.arm_ids])
        self.centre_in_joint, self.radius = np.array(centres), np.array(radii)
        self.obstacles = [(i, np.array(objects[i].geometry.halfSide)) for i in obstacle_ids]
        self.moving = dict(contact.moving) if contact is not None else {}
        position = {g: k for k, g in enumerate(self.arm_ids)}
        pairs = [(position[p.first], position[p.second]) for p in arm.collision_model.collisionPairs
                 if p.first in position and p.second in position] if self_pairs else []
        self.self_pairs = np.array(pairs, dtype=int).reshape(-1, 2)
        self._request, self._coal = coal.DistanceRequest(), coal

    # -- placement --------------------------------------------------------

    def _place(self, q: np.ndarray, k: int) -> np.ndarray:
        """Place everything at ``q`` and sample ``k``; the arm spheres' centres (m, 3), base frame."""
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateGeometryPlacements(self.model, self.data, self.geometry_model, self.geometry_data)
        for index, base_T_box in self.moving.items():
            self.geometry_data.oMg[index] = pin.SE3(base_T_box[k])
        placements = [self.data.oMi[j] for j in range(self.model.njoints)]
        return np.array([placements[j].act(c) for j, c in zip(self.joint_of, self.centre_in_joint)])

    def _candidates(self, centres: np.ndarray) -> list[tuple[float, int, int]]:
        """(lower bound, arm geometry position, other geometry index) for pairs within d_i."""
        out = []
        for index, half in self.obstacles:
            box = self.geometry_data.oMg[index]
            local = (centres - box.translation) @ box.rotation
            bound = np.linalg.norm(local - np.clip(local, -half, half), axis=1) - self.radius
            out += [(float(bound[m]), int(m), index) for m in np.flatnonzero(bound < self.influence)]
        if len(self.self_pairs):
            i, j = self.self_pairs[:, 0], self.self_pairs[:, 1]
            bound = np.linalg.norm(centres[i] - centres[j], axis=1) - self.radius[i] - self.radius[j]
            out += [(float(bound[p]), int(i[p]), -1 - int(j[p])) for p in np.flatnonzero(bound < self.influence)]
        return out

    def _distance(self, first: int, second: int):
        """(d, a on ``first``, b on ``second``, unit n from b to a), geometry indices."""
        coal, shapes, oMg = self._coal, self.shapes, self.geometry_data.oMg
        result = coal.DistanceResult()
        d = coal.distance(shapes[first], coal.Transform3s(oMg[first].rotation, oMg[first].translation),
                          shapes[second],
                          coal.Transform3s(oMg[second].rotation, oMg[second].translation),
                          self._request, result)
        a, b = np.array(result.getNearestPoint1()), np.array(result.getNearestPoint2())
        gap = a - b
        norm = float(np.linalg.norm(gap))
        n = gap / norm if norm > 1e-9 else -np.array(result.normal)  # coal's normal: first to second
        return float(d), a, b, n * (1.0 if d >= 0 or norm <= 1e-9 else -1.0)

    def _point_jacobian(self, joint: int, point: np.ndarray) -> np.ndarray:
        """(3, n) linear Jacobian of ``point`` (base frame) fixed to ``joint``."""
        if joint == 0:
            return np.zeros((3, self.model.nv))
        J = pin.getJointJacobian(self.model, self.data, joint, _LWA)
        return J[:3] - skew(point - self.data.oMi[joint].translation) @ J[3:]

    # -- rows ---------------------------------------------------------------

    def pairs(self, q: np.ndarray, k: int, k_next: int | None = None) -> list[dict]:
        """The close pairs at ``q``, sample ``k`` (obstacles moving on to ``k_next``), closest first:
        ``{"names", "ids" (geometry indices), "distance", "G" (n,), "h"}``."""
        centres = self._place(q, k)
        rows = []
        for _, m, other in sorted(self._candidates(centres))[: 2 * self.max_rows]:
            first = self.arm_ids[m]
            second = self.arm_ids[-1 - other] if other < 0 else other
            d, a, b, n = self._distance(first, second)
            if d >= self.influence:
                continue
            J = self._point_jacobian(int(self.joint_of[m]), a)
            db = np.zeros(3)
            if other < 0:
                J = J - self._point_jacobian(int(self.joint_of[-1 - other]), b)
            elif other in self.moving and k_next is not None and k_next != k:
                base_T_box = self.moving[other]
                motion = base_T_box[k_next] @ np.linalg.inv(base_T_box[k])
                db = motion[:3, :3] @ b + motion[:3, 3] - b
            rows.append({"names": (self.names[first], self.names[second]), "ids": (first, second), "distance": d,
                         "G": -n @ J, "h": self.gain * max(d - self.safety, 0.0) - n @ db})
        rows.sort(key=lambda row: row["distance"])
        return rows[: self.max_rows]

    def rows(self, q: np.ndarray, k: int, k_next: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(G (m, n), h (m,)) with m <= ``max_rows``: ``G dq <= h`` for the step from ``q`` at sample
        ``k`` to sample ``k_next``."""
        pairs = self.pairs(q, k, k_next)
        if not pairs:
            return np.zeros((0, self.model.nv)), np.zeros(0)
        return np.array([p["G"] for p in pairs]), np.array([p["h"] for p in pairs])
