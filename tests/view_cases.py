"""Hand-made inputs for the viewer tests: results (contract section 3) and
Panda trajectories (section 4), independent of the recognizer and planner.

The trajectories come from a small damped-least-squares IK on the Panda that
puts its grasp point on the task path: ``rigid`` also turns the hand with the
door, ``slip`` keeps the hand's start orientation.
"""

from __future__ import annotations

import numpy as np

PANDA_URDF = "panda_description/urdf/panda.urdf"
PANDA_JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
TOOL = {"frame": "panda_hand", "position": [0.0, 0.0, 0.1034], "quaternion": [0.0, 0.0, 0.0, 1.0]}
Q_START = np.array([0.66, -0.4, -0.64, -1.96, -2.5, 3.05, 1.48])  # hand level, pointing +x


def toaster_result(interaction: str = "slip") -> dict:
    """A toaster-oven door: hinge along y at the front-bottom, opened 80 deg towards the robot."""
    angles = np.linspace(0.0, np.radians(80.0), 40)
    result = {
        "base": "axial", "interaction": interaction,
        "parameters": {"axis": [0.0, 1.0, 0.0], "center": [0.58, 0.0, 0.45], "radius": 0.2,
                       "zero_direction": [0.0, 0.0, 1.0]},
        "probabilities": {"rigid": 0.1, "slip": 0.85, "free": 0.05},
        "demonstration": {"t": list(np.linspace(0, 4, 40)), "coordinate_kind": "angle_rad",
                          "coordinate": list(-angles), "start_quaternion": [0.0, 0.7071068, 0.0, 0.7071068]},
    }
    if interaction == "slip":
        result["parameters"]["slip_axis"] = [0.0, 1.0, 0.0]
    return result


def drawer_result() -> dict:
    return {"base": "prismatic", "interaction": "rigid",
            "parameters": {"direction": [-1.0, 0.0, 0.0], "origin": [0.65, 0.1, 0.35]},
            "probabilities": {"rigid": 0.9, "slip": 0.05, "free": 0.05},
            "demonstration": {"t": [0.0, 1.0, 2.0], "coordinate_kind": "travel_m", "coordinate": [0.0, 0.1, 0.25]}}


def planar_result() -> dict:
    return {"base": "planar", "interaction": "rigid",
            "parameters": {"normal": [0.0, 0.0, 1.0], "origin": [0.55, 0.0, 0.1],
                           "plane_axes": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]},
            "probabilities": {"rigid": 0.9, "slip": 0.05, "free": 0.05},
            "demonstration": {"t": [0.0, 1.0, 2.0, 3.0], "coordinate_kind": "plane_m",
                              "coordinate": [[0.0, 0.0], [0.1, 0.1], [0.0, 0.2], [-0.1, 0.1]]}}


def _ik(model, data, frame_id, frame_T_tool, targets, rotations, q0, iterations=40):
    """Joint rows putting the tool at ``targets`` (and, where given, near
    ``rotations``): damped least squares from the previous row, within the limits."""
    import pinocchio as pin

    q = q0.copy()
    rows = []
    for target, rotation in zip(targets, rotations):
        for _ in range(iterations):
            pin.framesForwardKinematics(model, data, q)
            oMtool = data.oMf[frame_id] * frame_T_tool
            J6 = pin.computeFrameJacobian(model, data, q, frame_id, pin.LOCAL_WORLD_ALIGNED)
            # Velocity of the tool point, not of the frame origin.
            J = J6[:3] - pin.skew(oMtool.translation - data.oMf[frame_id].translation) @ J6[3:]
            error = target - oMtool.translation
            if rotation is not None:
                J = np.vstack([J, 0.3 * J6[3:]])
                error = np.concatenate([error, 0.3 * pin.log3(rotation @ oMtool.rotation.T)])
            step = J.T @ np.linalg.solve(J @ J.T + 1e-3 * np.eye(len(error)), error)
            q = np.clip(q + step, model.lowerPositionLimit, model.upperPositionLimit)
            if np.linalg.norm(step) < 1e-6:
                break
        rows.append(q.copy())
    return np.asarray(rows)


def panda_trajectory(result: dict, strategy: str, samples: int = 40, duration_s: float = 4.0) -> dict:
    """A Panda trajectory whose grasp point follows ``result``'s demonstration."""
    import pinocchio as pin

    from slipkit.viewer import arm_view, scene

    model, _ = arm_view.load_model(PANDA_URDF)
    model = pin.buildReducedModel(model, [model.getJointId("panda_finger_joint1"),
                                          model.getJointId("panda_finger_joint2")], pin.neutral(model))
    data = model.createData()
    frame_id = model.getFrameId("panda_hand")
    frame_T_tool = pin.SE3(np.eye(3), np.array(TOOL["position"]))
    constraint = scene.SceneConstraint.from_result(result, "<test>")
    coordinate = np.asarray(result["demonstration"]["coordinate"], float)
    index = np.linspace(0, len(coordinate) - 1, samples)
    if coordinate.ndim == 1:
        coordinate = np.interp(index, np.arange(len(coordinate)), coordinate)
    else:
        coordinate = np.column_stack([np.interp(index, np.arange(len(coordinate)), c) for c in coordinate.T])
    targets = constraint.grasp_points(coordinate)
    # Approach (tool z) along +x, towards the task; fingers (tool y) closing
    # vertically; the handle across them along tool x = world y.
    world_R_tool0 = np.column_stack([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    if strategy == "rigid":
        rotations = list(constraint.motion(coordinate)[:, :3, :3] @ world_R_tool0)
    else:
        rotations = [world_R_tool0] * samples
    q = _ik(model, data, frame_id, frame_T_tool, targets, rotations, Q_START)
    grip = np.full(samples, 8.0) if strategy == "rigid" else 4.0 + 6.0 * np.sin(np.linspace(0, np.pi, samples))
    return {
        "robot": "panda", "urdf": PANDA_URDF, "strategy": strategy, "joint_names": PANDA_JOINTS,
        "t": list(np.linspace(0.0, duration_s, samples)), "q": q.tolist(),
        "base_placement": {"position": [0.0, 0.0, 0.0], "quaternion": [0.0, 0.0, 0.0, 1.0]},
        "tool": TOOL, "tool_slip_axis": [1.0, 0.0, 0.0] if strategy == "slip" else None,
        "feasible": True, "grip_force_N": grip.tolist(),
        "task": {"tool_position_world": targets.tolist()},
    }


_CACHE: dict = {}


def cached_trajectory(case: str, strategy: str) -> dict:
    """``panda_trajectory`` of a named case, computed once per test session."""
    key = (case, strategy)
    if key not in _CACHE:
        result = {"toaster": toaster_result, "drawer": drawer_result, "planar": planar_result}[case]()
        _CACHE[key] = panda_trajectory(result, strategy, samples=25)
    return _CACHE[key]
