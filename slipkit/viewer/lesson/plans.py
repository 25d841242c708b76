"""Each plan as the lesson's "rigid against slip" panels read it.

Per trajectory (a dict, contract §4 plus ``grip_force_N``, ``limits``,
``metrics``, ``task.tool_position_world``): its times on the page's clock
(``plan_start`` + the plan's own ``t``), the hand's turn over time (the
angle of the tool frame's rotation from its first sample, deg, by forward
kinematics of the arm the trajectory names), the planned grip force (the
planner's numbers, which the page shows as the plan's; it recomputes only the
window and checks the planner's force against its formulas and the arm's
squeeze, ``metrics.grip_force_N.departure_max_mm``), its time scale, and
what the page needs to compute the grip window itself with the formulas of
``execute/grip.py`` (the grasp point's path and times, mu and the grip
settings). The viewer does not import the planner; the caller passes the
grip settings (``slipkit lesson`` passes ``execute.grip.GripSettings``).
"""

from __future__ import annotations

import numpy as np

from slipkit.viewer import arm_view
from slipkit.viewer.lesson.evidence import finite_list, thinned

#: The grip settings the page needs, and the keys ``execute.grip.GripSettings`` names them by.
GRIP_KEYS = ("load_force_N", "handle_mass_kg", "handle_torque_Nm", "handle_radius_m", "safety_factor", "default_mu",
             "arm_stiffness_N_m")


def hand_turn_deg(trajectory: dict, source: str) -> tuple[np.ndarray, np.ndarray]:
    """(t, angle): how far the tool frame has turned since the first sample, at display times (s, deg).

    Signed and unwrapped about the turn's main axis (the sum of the sample-to-sample
    rotation vectors, world frame), so a crank turned once reads 360 deg and a door
    opened and closed again comes back to 0; turning about other axes is not counted.
    """
    import pinocchio as pin

    path = arm_view.arm_path(trajectory, source)
    data = path.model.createData()
    frame_id = path.model.getFrameId(trajectory["tool"]["frame"])
    rotations = []
    for row in path.q:
        pin.framesForwardKinematics(path.model, data, row)
        rotations.append(data.oMf[frame_id].rotation.copy())
    rotations = np.asarray(rotations)
    steps = np.array([pin.log3(after @ before.T) for before, after in zip(rotations[:-1], rotations[1:])])
    if len(steps) == 0:
        return path.t, np.zeros(len(path.t))
    total = steps.sum(axis=0)
    axis = total / np.linalg.norm(total) if np.linalg.norm(total) > 1e-9 else np.array([0.0, 0.0, 1.0])
    return path.t, np.degrees(np.concatenate([[0.0], np.cumsum(steps @ axis)]))


def tool_path_world(trajectory: dict, source: str) -> np.ndarray:
    """(n, 3) the grasp point at the trajectory's own samples, world frame, m: forward
    kinematics of its ``q`` (the planner computes the grip from this path, not from the targets)."""
    path = arm_view.arm_path(trajectory, source, fps=1.0)  # checks joints and tool frame
    q = np.tile(path.q[0], (len(trajectory["t"]), 1))
    for column, name in enumerate(trajectory["joint_names"]):
        q[:, path.model.joints[path.model.getJointId(name)].idx_q] = np.asarray(trajectory["q"], float)[:, column]
    tool = trajectory["tool"]
    base_p_tool = arm_view.tool_positions(path.model, q, path.model.getFrameId(tool["frame"]),
                                          arm_view.pose_matrix(tool))
    return base_p_tool @ path.world_T_base[:3, :3].T + path.world_T_base[:3, 3]


def plan_data(trajectory: dict, source: str, plan_start: float, grip: dict | None) -> dict:
    """One plan for the page (see the module docstring)."""
    t, turn = hand_turn_deg(trajectory, source)
    t_given = np.asarray(trajectory["t"], float)
    metrics = trajectory.get("metrics") or {}
    grip_metrics = metrics.get("grip_force_N") if isinstance(metrics.get("grip_force_N"), dict) else {}
    limits = ((trajectory.get("limits") or {}).get("grip_force_N") or {})
    force = trajectory.get("grip_force_N")
    rows = thinned(len(t))
    given_rows = thinned(len(t_given))
    data = {
        "strategy": str(trajectory["strategy"]), "source": source, "feasible": trajectory.get("feasible"),
        "infeasible": _reason(trajectory), "start": float(plan_start),
        "t": finite_list(t[rows], 7), "hand_turn_deg": finite_list(turn[rows], 4),
        "grip_t": finite_list(t_given[given_rows], 7),
        "grip_force_N": None if force is None else finite_list(np.asarray(force, float)[given_rows], 6),
        "hand_turn_total_deg": metrics.get("hand_turn_deg"),
        "joint_path_rad": metrics.get("joint_path_length_rad"),
        "duration_s": float(t[-1] - t[0]),
        "mu": grip_metrics.get("mu"), "mu_source": grip_metrics.get("mu_source"),
        "gripper_max_N": grip_metrics.get("gripper_max_N", limits.get("continuous")),
        "min_force_N": float(limits.get("min", 0.0) or 0.0),
        # the arm's squeeze across the finger travel raises the planner's grip above the
        # window's formula where the plan runs off the mechanism's path (execute.grip)
        "departure_max_mm": grip_metrics.get("departure_max_mm"),
        "time_scale": trajectory.get("time_scale"),
        # The window's formulas need the path at full resolution: accelerations
        # by finite differences over the planner's own samples, at full precision
        # (second differences of rounded positions would not be the planner's).
        # The planner's own grip force at the same samples, which the page shows as the plan's.
        "window_t": None, "window_positions": None, "window_force_N": None,
    }
    if grip is not None:
        data["window_t"] = [float(v) for v in t_given]
        data["window_positions"] = tool_path_world(trajectory, source).tolist()
        data["window_force_N"] = None if force is None else [float(v) for v in force]
    return data


def _reason(trajectory: dict) -> str | None:
    """Where and why the plan fails, in words (``infeasible``: text, a failure or a list of failures)."""
    infeasible = trajectory.get("infeasible")
    failures = infeasible if isinstance(infeasible, list) else [infeasible]
    words = []
    for failure in failures:
        if isinstance(failure, dict):
            words.append("; ".join(str(failure[k]) for k in ("where", "why", "reason") if failure.get(k)) or str(failure))
        elif failure is not None:
            words.append(str(failure))
    return " / ".join(words) or None


def grip_settings(settings: dict | None) -> dict | None:
    """The grip settings the page computes with (only :data:`GRIP_KEYS`), or None."""
    if settings is None:
        return None
    return {key: float(settings[key]) for key in GRIP_KEYS}


def plan_start_time(result: dict) -> float:
    """The recording time the plans' first sample replays: the demonstration's first, else the engaged start."""
    times = (result.get("demonstration") or {}).get("t")
    if times:
        return float(times[0])
    engaged = result.get("engaged") or {}
    return float(engaged.get("t_start", 0.0) or 0.0)
