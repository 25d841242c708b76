"""The figures of a rollout, from its record against the plan.

- **coordinate**: the mechanism's coordinate (door or crank angle, drawer
  travel, the block's displacement in its plane) achieved, against the
  coordinate of the planned grasp point (forward kinematics of ``q``);
- **turn in hand**: the handle's turn relative to the hand about the handle's
  axis, against the plan's: the mechanism's planned turn about that axis minus
  the planned hand's (slip: about the door's turn; rigid: near zero);
- **drift**: the handle's slide along its own axis in the hand; **offset**: the
  grasp point's distance from the handle's axis (rolling along a pad, or
  leaving the fingers);
- **pad force**: the measured normal force of each pad against the command;
- **couple**: the moment of the pads' forces about the handle's axis: what it
  takes to turn the handle in the fingers (slip) or to turn it with the hand;
- **grasp lost**: the first time a pad has been off the handle for
  ``lost_contact_s``, or the grasp point is ``lost_distance_m`` off the handle's axis;
- **environment**: the peak normal force between the gripper and the door,
  frame, drawer, cabinet or surface;
- **hand tracking**: the hand against the pose it was sent to.
"""

from __future__ import annotations

import math

import numpy as np

from execute.pull_cone import turn_about


def _rotation_about(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(np.outer(angles, axis)).as_matrix()


def achieved_coordinate(mechanism, record: dict) -> np.ndarray:
    """(M, 1) or (M, 2): the mechanism's coordinate at the recorded steps."""
    if mechanism.kind == "block":
        offset = record["handle_T"][:, :3, 3] - record["handle_T"][0, :3, 3]
        return offset @ mechanism.plane_axes().T
    return record["qpos"][:, :1] - record["qpos"][0, :1]


def _planned_at(motion, mechanism, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The planned coordinate (M, k) and the planned handle-in-hand turn (M,) at times ``t``."""
    coordinate = mechanism.coordinate(motion.world_T_tool[:, :3, 3])
    axis = mechanism.handle_axis
    if mechanism.kind == "hinge":
        handle_turn = turn_about(_rotation_about(mechanism.axis, coordinate[:, 0]), axis)
    else:
        handle_turn = np.zeros(len(motion.t))
    planned_turn = handle_turn - motion.hand_turn_rad(axis)
    columns = [np.interp(t, motion.t, coordinate[:, i]) for i in range(coordinate.shape[1])]
    return np.column_stack(columns), np.interp(t, motion.t, planned_turn)


def _lost_at(record: dict, offset: np.ndarray, settings) -> tuple[float | None, str | None]:
    """When the grasp was first lost, and how: a pad off the handle for ``lost_contact_s``
    (the pinch opened), or the grasp point ``lost_distance_m`` off the handle's axis."""
    t = record["t"]
    apart = np.flatnonzero(offset > settings.lost_distance_m)
    first, why = (float(t[apart[0]]), "the handle left the fingers") if len(apart) else (None, None)
    for pad, name in ((0, "left"), (1, "right")):
        run_start = None
        for k, is_off in enumerate(record["pad_contacts"][:, pad] == 0):
            run_start = (k if run_start is None else run_start) if is_off else None
            if run_start is not None and t[k] - t[run_start] >= settings.lost_contact_s:
                if first is None or t[run_start] < first:
                    first, why = float(t[run_start]), f"the {name} pad came off the handle"
                break
    return first, why


def _couple(couple: np.ndarray, allowed: float) -> dict:
    """The couple while held: its peak, and its 95th percentile (what the verdict
    uses: single-step spikes at contact changes are not what turning takes)."""
    magnitude = np.abs(couple) if len(couple) else np.zeros(1)
    return {"max": float(magnitude.max()), "p95": float(np.percentile(magnitude, 95)), "allowed": float(allowed)}


def _angle_between(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    cos = (np.trace(np.transpose(A, (0, 2, 1)) @ B, axis1=1, axis2=2) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def figures(motion, mechanism, record: dict, settings) -> dict:
    """The figures above as a JSON-ready dict (angles in degrees, lengths in m, forces in N)."""
    t = record["t"]
    achieved = achieved_coordinate(mechanism, record)
    planned, planned_turn = _planned_at(motion, mechanism, t)
    angular = mechanism.kind == "hinge"
    scale = math.degrees(1.0) if angular else 1.0
    error = np.linalg.norm(achieved - planned, axis=1) * scale
    grasp_T, handle_T = record["grasp_T"], record["handle_T"]
    axis0 = mechanism.handle_axis
    turn = turn_about(handle_T[:, :3, :3], axis0) - turn_about(grasp_T[:, :3, :3], axis0)
    offset_vec = grasp_T[:, :3, 3] - handle_T[:, :3, 3]
    along = np.einsum("ij,ij->i", offset_vec, handle_T[:, :3, 0])
    across = np.linalg.norm(offset_vec - along[:, None] * handle_T[:, :3, 0], axis=1)
    lost_t, lost_why = _lost_at(record, across, settings)
    held = t < lost_t if lost_t is not None else np.ones(len(t), bool)
    pads = record["pad_normal_N"]
    commanded = record["commanded_N"]
    track_mm = np.linalg.norm(record["target_T"][:, :3, 3] - grasp_T[:, :3, 3], axis=1) * 1e3
    turn_error = np.degrees(np.abs(turn - planned_turn))
    return {
        "coordinate": {
            "unit": "deg" if angular else "m",
            "kind": {"hinge": "angle", "slide": "travel", "block": "position in the plane"}[mechanism.kind],
            "planned_end": [float(v * scale) for v in planned[-1]],
            "achieved_end": [float(v * scale) for v in achieved[-1]],
            "error_end": float(error[-1]), "error_max": float(error.max())},
        "turn_in_hand_deg": {
            "planned_end": float(math.degrees(planned_turn[-1])), "achieved_end": float(math.degrees(turn[-1])),
            "error_end": float(turn_error[-1]), "error_max": float(turn_error.max())},
        "hand_turn_planned_deg": float(math.degrees(np.max(np.abs(motion.hand_turn_rad(axis0))))),
        "drift_along_axis_m": float(np.max(np.abs(along - along[0]))),
        "offset_in_grasp_max_m": float(across.max()),
        "pad_force_N": {
            "commanded_mean": float(commanded[held].mean()) if held.any() else 0.0,
            "left_mean": float(pads[held, 0].mean()) if held.any() else 0.0,
            "right_mean": float(pads[held, 1].mean()) if held.any() else 0.0,
            "ratio": float(pads[held].mean() / max(commanded[held].mean(), 1e-9)) if held.any() else 0.0},
        "couple_Nm": _couple(record["couple_Nm"][held], settings.handle_torque_Nm),
        "grasp_lost": lost_t is not None, "grasp_lost_t": lost_t, "grasp_lost_how": lost_why,
        "environment_force_max_N": float(record["environment_N"].max()),
        "hand_tracking": {"position_max_mm": float(track_mm.max()),
                          "orientation_max_deg": float(_angle_between(record["target_T"][:, :3, :3],
                                                                      grasp_T[:, :3, :3]).max())},
    }, {"t": t, "coordinate": achieved * scale, "planned_coordinate": planned * scale,
        "turn_in_hand_deg": np.degrees(turn), "planned_turn_in_hand_deg": np.degrees(planned_turn),
        "pad_normal_N": pads, "commanded_N": commanded, "couple_Nm": record["couple_Nm"],
        "grasp_T": grasp_T, "handle_T": handle_T}
