"""Tool poses along a whole joint path at once: forward kinematics batched over samples.

Pinocchio computes one configuration per call; checking a 501-sample path that
way costs ~5 us a sample in Python calls alone. The arms slipkit plans for
have only revolute joints about a joint-frame axis (Pinocchio's ``RX``, ``RY``,
``RZ``), so the same recursion, ``oMi = oMparent * jointPlacement * Rot(axis,
q_i)``, runs here on arrays of all samples at once, with the model's own joint
placements. A model with other joint types falls back to Pinocchio, one
sample at a time. tests/execute/test_kinematics.py checks both against
``pin.framesForwardKinematics``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

_AXES = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2}


class PathKinematics:
    """Batched tool-frame forward kinematics for one model and frame (base frame = model root)."""

    def __init__(self, model, frame_id: int):
        self.model = model
        self.frame_id = frame_id
        frame = model.frames[frame_id]
        self.frame_R = np.array(frame.placement.rotation)
        self.frame_p = np.array(frame.placement.translation)
        # The chain from the root to the frame's joint, root first.
        chain, joint = [], frame.parentJoint
        while joint > 0:
            chain.append(joint)
            joint = model.parents[joint]
        chain.reverse()
        self.batched = all(model.joints[j].shortname() in _AXES for j in chain)
        self.chain = [(model.joints[j].idx_q, _AXES.get(model.joints[j].shortname()),
                       np.array(model.jointPlacements[j].rotation),
                       np.array(model.jointPlacements[j].translation)) for j in chain]
        self.data = model.createData()

    def tool_poses(self, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(base_p_tool (N, 3), base_R_tool (N, 3, 3)) for joint rows ``Q`` (N, nq)."""
        Q = np.atleast_2d(Q)
        if not self.batched:
            return self._one_by_one(Q)
        # Sample index last: rotations (3, 3, N), positions (3, N), so every
        # product below is a small matrix times contiguous rows.
        n = len(Q)
        cos, sin = np.cos(Q).T, np.sin(Q).T
        R = np.repeat(np.eye(3)[:, :, None], n, axis=2)
        p = np.zeros((3, n))
        for idx_q, axis, joint_R, joint_p in self.chain:
            p = p + joint_p @ R
            M = joint_R.T @ R          # M[a] = joint_R^T R[a]: (R joint_R) rows
            # (R joint_R) Rot(axis, q): the two columns across the axis turn.
            c, s = cos[idx_q], sin[idx_q]
            i, j = (axis + 1) % 3, (axis + 2) % 3
            R = M.copy()
            R[:, i] = c * M[:, i] + s * M[:, j]
            R[:, j] = c * M[:, j] - s * M[:, i]
        P = (p + self.frame_p @ R).T
        return P, (self.frame_R.T @ R).transpose(2, 0, 1)

    def _one_by_one(self, Q):
        P, R = np.empty((len(Q), 3)), np.empty((len(Q), 3, 3))
        for k, q in enumerate(Q):
            pin.forwardKinematics(self.model, self.data, q)
            X = pin.updateFramePlacement(self.model, self.data, self.frame_id).homogeneous
            P[k], R[k] = X[:3, 3], X[:3, :3]
        return P, R
