"""The arm of a joint trajectory: its meshes in meshcat, and their motion.

The model is the one the trajectory names (contract section 4: ``urdf``
relative to example-robot-data's ``robots/`` folder), loaded with its visual
meshes. Joints the trajectory does not name stay at the model's neutral value.
Frames: ``world_T_base`` is the trajectory's ``base_placement``; meshes are
placed by ``base_T_geometry`` (Pinocchio's ``oMg``, the model's root frame
being the arm's base) under a meshcat node placed at ``world_T_base``.
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass

import numpy as np

from slipkit.viewer.exceptions import ViewerError

#: Where an arm's meshes sit under its node (Pinocchio's MeshcatVisualizer
#: puts them at ``ROOT/visuals/GEOMETRY`` for ``rootNodeName=ROOT``).
ARM_NODE = "arm"
VISUALS = f"{ARM_NODE}/visuals"


@dataclass
class ArmPath:
    """A trajectory's arm and its configurations, resampled for display.

    ``q``: (n, nq) full-model configurations at times ``t`` (s);
    ``world_T_base``: 4x4; ``tool_position_world``: (n, 3) the grasp point
    (the trajectory's ``tool``), m; ``grip_force_N``: (n,) or None.
    """

    strategy: str
    model: object
    visual_model: object
    t: np.ndarray
    q: np.ndarray
    world_T_base: np.ndarray
    tool_position_world: np.ndarray
    grip_force_N: np.ndarray | None
    feasible: bool | None


@functools.lru_cache(maxsize=4)
def load_model(urdf: str):
    """(model, visual_model) for a URDF given relative to example-robot-data's ``robots/``."""
    import pinocchio as pin
    from example_robot_data.robots_loader import getModelPath

    robots_folder = getModelPath(urdf)
    urdf_path = os.path.join(robots_folder, urdf)
    # Mesh URIs are package://example-robot-data/robots/...: the package
    # folder is two levels above robots/.
    package_dir = os.path.dirname(os.path.dirname(robots_folder))
    model = pin.buildModelFromUrdf(urdf_path)
    visual_model = pin.buildGeomFromUrdf(model, urdf_path, pin.GeometryType.VISUAL, package_dirs=[package_dir])
    return model, visual_model


def pose_matrix(placement: dict) -> np.ndarray:
    """4x4 transform from ``{"position": [3], "quaternion": [qx, qy, qz, qw]}``."""
    from scipy.spatial.transform import Rotation

    matrix = np.eye(4)
    matrix[:3, :3] = Rotation.from_quat(np.asarray(placement["quaternion"], float)).as_matrix()
    matrix[:3, 3] = placement["position"]
    return matrix


def arm_path(trajectory: dict, source: str, fps: float = 30.0) -> ArmPath:
    """The arm of a checked trajectory, with its configurations resampled at ``fps``."""
    import pinocchio as pin

    try:
        model, visual_model = load_model(trajectory["urdf"])
    except (ValueError, RuntimeError, OSError) as error:
        raise ViewerError(f"{source}: key 'urdf': cannot load {trajectory['urdf']!r}: {error}") from None
    t_given = np.asarray(trajectory["t"], float)
    q_given = np.asarray(trajectory["q"], float)
    t = _display_times(t_given, fps)
    q = np.tile(pin.neutral(model), (len(t), 1))
    for column, name in enumerate(trajectory["joint_names"]):
        if not model.existJointName(name) or model.joints[model.getJointId(name)].nq != 1:
            raise ViewerError(f"{source}: key 'joint_names': {name!r} is not a 1-DoF joint of {trajectory['urdf']}")
        q[:, model.joints[model.getJointId(name)].idx_q] = np.interp(t, t_given, q_given[:, column])
    tool = trajectory["tool"]
    if not model.existFrame(tool["frame"]):
        raise ViewerError(f"{source}: key 'tool.frame': no frame {tool['frame']!r} in {trajectory['urdf']}")
    world_T_base = pose_matrix(trajectory["base_placement"])
    if isinstance(trajectory.get("gripper"), dict) and trajectory["gripper"].get("stand_in"):
        visual_model = with_stand_in_gripper(model, visual_model, model.getFrameId(tool["frame"]),
                                             pose_matrix(tool), trajectory["gripper"])
    base_p_tool = tool_positions(model, q, model.getFrameId(tool["frame"]), pose_matrix(tool))
    grip = trajectory.get("grip_force_N")
    return ArmPath(
        strategy=str(trajectory["strategy"]),
        model=model, visual_model=visual_model, t=t, q=q, world_T_base=world_T_base,
        tool_position_world=base_p_tool @ world_T_base[:3, :3].T + world_T_base[:3, 3],
        grip_force_N=None if grip is None else np.interp(t, t_given, np.asarray(grip, float)),
        feasible=trajectory.get("feasible"),
    )


#: Name of the stand-in gripper's cylinder; its pads and fingers are named after it
#: (``robots.grippers.stand_in_names``).
STAND_IN_NAME = "slipkit_stand_in"


def with_stand_in_gripper(model, visual_model, frame_id: int, frame_T_tool: np.ndarray, gripper: dict):
    """A copy of ``visual_model`` with a stand-in for a gripper the URDF lacks (trajectory key
    ``gripper``), as the planner checks it and the rollout builds it
    (``robots.grippers.stand_in_geometry_objects``): the cylinder along the tool's approach
    axis (z) from ``length_m`` behind the held point to ``tip_clearance_m`` short of it, and
    the pads and fingers either side of the held point along the finger travel (y), closed on
    a handle of the default radius. Grey: a stand-in, not the real gripper."""
    import pinocchio as pin

    from robots.grippers import stand_in_geometry_objects

    frame = model.frames[frame_id]
    out = visual_model.copy()
    for geometry in stand_in_geometry_objects(gripper, frame.parentJoint, frame.placement * pin.SE3(frame_T_tool),
                                              STAND_IN_NAME):
        geometry.meshColor = np.array([0.55, 0.55, 0.6, 1.0])
        out.addGeometryObject(geometry)
    return out


def _display_times(t: np.ndarray, fps: float) -> np.ndarray:
    """Uniform times at ``fps`` spanning ``t`` (the trajectory's own when it has one sample)."""
    if len(t) == 1:
        return t.copy()
    count = max(2, int(np.ceil((t[-1] - t[0]) * fps)) + 1)
    return np.linspace(t[0], t[-1], count)


def tool_positions(model, q: np.ndarray, frame_id: int, frame_T_tool: np.ndarray) -> np.ndarray:
    """(n, 3) tool point in the base frame for each row of ``q``, m."""
    import pinocchio as pin

    data = model.createData()
    positions = []
    for q_row in q:
        pin.framesForwardKinematics(model, data, q_row)
        base_T_frame = data.oMf[frame_id].homogeneous
        positions.append(base_T_frame[:3, :3] @ frame_T_tool[:3, 3] + base_T_frame[:3, 3])
    return np.asarray(positions)


def geometry_placements(path: ArmPath) -> dict[str, np.ndarray]:
    """``{geometry name: (n, 4, 4) base_T_geometry}`` along the path, mesh scale applied."""
    import pinocchio as pin
    from pinocchio.visualize.meshcat_visualizer import applyScalingOnHomegeneousTransform

    data = path.model.createData()
    visual_data = pin.GeometryData(path.visual_model)
    placements = {g.name: np.empty((len(path.q), 4, 4)) for g in path.visual_model.geometryObjects}
    for k, q_row in enumerate(path.q):
        pin.forwardKinematics(path.model, data, q_row)
        pin.updateGeometryPlacements(path.model, data, path.visual_model, visual_data)
        for index, geometry in enumerate(path.visual_model.geometryObjects):
            placements[geometry.name][k] = applyScalingOnHomegeneousTransform(
                visual_data.oMg[index].homogeneous, geometry.meshScale)
    return placements


def link_positions_world(path: ArmPath, placements: dict[str, np.ndarray]) -> np.ndarray:
    """(m, 3) origins of every mesh at every sample, in the world frame (for framing)."""
    base_points = np.concatenate([stack[:, :3, 3] for stack in placements.values()])
    return base_points @ path.world_T_base[:3, :3].T + path.world_T_base[:3, 3]


def load_meshes(node, path: ArmPath) -> None:
    """Draw the arm's meshes under meshcat ``node`` (at ``node[VISUALS][geometry name]``)."""
    from pinocchio.visualize import MeshcatVisualizer

    viewer = MeshcatVisualizer(path.model, None, path.visual_model)
    viewer.initViewer(viewer=node)
    viewer.loadViewerModel(rootNodeName=ARM_NODE)
    assert viewer.viewerVisualGroupName == VISUALS  # Pinocchio's naming, relied on to place and copy meshes
