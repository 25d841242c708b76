"""The arms slipkit plans for: reduced models with a tool frame and a slip axis.

Every arm comes from ``example_robot_data``. What the planner drives is the
*reduced* model: gripper fingers (where the model has them) are locked at a
fixed opening, so the variables are the arm joints only.

Each arm carries a parallel gripper, modelled or real. Its **tool frame** sits
at the point held between the fingers, with axes

- ``z``: the approach axis (out of the flange, towards the fingertips),
- ``y``: the finger travel (the direction in which the fingers close),
- ``x``: the **slip axis**: a cylindrical handle held across the fingers lies
  along it and can roll about it (perpendicular to the finger travel and to the
  approach axis).

The tool frame is given as ``frame_T_tool``, a fixed placement in a frame that
the URDF names (``tool_frame``), so that a trajectory file (contract section 4)
can name it. For speed the reduced model also gets one added frame,
:data:`TOOL_FRAME_NAME`, at the tool frame itself.
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass, field

import numpy as np

from robots.exceptions import RobotsError

#: Name of the frame added to every reduced model at the tool point.
TOOL_FRAME_NAME = "slipkit_tool"


@dataclass(frozen=True)
class ArmSpec:
    """What slipkit knows about an arm beyond its URDF.

    ``frame_R_tool`` maps tool axes (approach z, finger travel y, slip axis x)
    to the URDF frame ``tool_frame``; ``tool_offset_m`` is the distance from
    that frame to the held point along the tool's approach axis.
    """

    name: str                      # the example_robot_data name
    tool_frame: str                # frame of the URDF the tool is given in
    tool_offset_m: float           # held point along the approach axis, m
    frame_R_tool: tuple            # 3x3 rows: tool axes in tool_frame
    locked_joints: tuple = ()      # joint names locked in the reduced model
    locked_values: tuple = ()      # their positions (m or rad)
    reference_posture: tuple | None = None  # rad; None: the SRDF's reference
    gripper: str = ""              # what the gripper is, for the docs
    gripper_in_urdf: bool = True   # False: execute.environment models it as a cylinder
    self_collision_pairs_note: str = "SRDF"


_IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

ARM_SPECS: dict[str, ArmSpec] = {
    # Franka Hand: fingers travel along panda_hand's y; panda_hand_tcp lies
    # 0.1034 m along its z, between the fingertips.
    "panda": ArmSpec(
        name="panda",
        tool_frame="panda_hand",
        tool_offset_m=0.1034,
        frame_R_tool=_IDENTITY,
        locked_joints=("panda_finger_joint1", "panda_finger_joint2"),
        locked_values=(0.02, 0.02),
        gripper="Franka Hand (from the URDF), fingers locked 0.02 m open",
    ),
    # UR5 flange tool0: z out of the flange. A modelled 2F-85-like parallel
    # gripper, held point 0.15 m out, fingers travelling along tool0's y.
    "ur5": ArmSpec(
        name="ur5",
        tool_frame="tool0",
        tool_offset_m=0.15,
        frame_R_tool=_IDENTITY,
        reference_posture=(0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0),
        gripper="modelled parallel gripper, TCP 0.15 m from tool0 (no mesh)",
        gripper_in_urdf=False,
    ),
    # xArm7 flange link_eef: z out of the flange. The xArm Gripper's TCP is
    # 0.172 m out; fingers travelling along link_eef's y.
    "xarm7": ArmSpec(
        name="xarm7",
        tool_frame="link_eef",
        tool_offset_m=0.172,
        frame_R_tool=_IDENTITY,
        gripper="modelled xArm Gripper, TCP 0.172 m from link_eef (no mesh)",
        gripper_in_urdf=False,
    ),
}

#: Names :func:`load_arm` accepts, the default first.
ARM_NAMES: tuple[str, ...] = tuple(ARM_SPECS)
DEFAULT_ARM = "panda"


@dataclass
class Arm:
    """A reduced arm model ready for planning and viewing.

    Frames: ``model``'s root frame is the arm's base; ``tool_frame_id`` is the
    added frame at the tool point (see module docstring for its axes).
    """

    name: str
    urdf: str                     # relative to example-robot-data's robots/
    urdf_path: str                # absolute
    package_dirs: list[str]       # for loading meshes (package://example-robot-data/...)
    model: object                 # pin.Model, reduced (arm joints only)
    visual_model: object          # pin.GeometryModel for ``model``
    collision_model: object       # pin.GeometryModel with self-collision pairs
    tool_frame: str               # URDF frame name the tool is given in
    frame_T_tool: object          # pin.SE3: tool in ``tool_frame``
    tool_frame_id: int            # id of TOOL_FRAME_NAME in ``model``
    tool_slip_axis: np.ndarray    # (3,) slip axis in the tool frame
    tool_approach_axis: np.ndarray  # (3,) approach axis in the tool frame
    tool_finger_axis: np.ndarray  # (3,) finger travel in the tool frame
    joint_names: list[str]        # the 1-DoF joints of ``model``, q order
    lower_limits: np.ndarray      # (nq,) rad
    upper_limits: np.ndarray      # (nq,) rad
    velocity_limits: np.ndarray   # (nv,) rad/s
    q_reference: np.ndarray       # (nq,) a comfortable posture, rad
    shoulder_position: np.ndarray  # (3,) base frame, m: centre of the reach sphere
    reach_m: float                # largest shoulder-to-tool distance, m
    gripper: str
    spec: ArmSpec = field(repr=False)

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def self_collision_pairs(self) -> list[tuple[str, str]]:
        """Geometry-name pairs checked for self-collision (SRDF-filtered)."""
        geoms = self.collision_model.geometryObjects
        return [(geoms[p.first].name, geoms[p.second].name)
                for p in self.collision_model.collisionPairs]


def _robots_folder(urdf_path: str) -> str:
    marker = os.sep + "robots" + os.sep
    return urdf_path[urdf_path.rindex(marker) + len(marker):]


def _load_full(name: str):
    import example_robot_data

    try:
        return example_robot_data.load(name)
    except Exception as error:  # the loaders raise several types
        raise RobotsError(f"robot '{name}': cannot load its model: {error}", key=name) from error


def _reach(model, tool_frame_id: int, shoulder: np.ndarray, rng) -> float:
    """Largest shoulder-to-tool distance over random configurations, m."""
    import pinocchio as pin

    data = model.createData()
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    best = 0.0
    for q in rng.uniform(lower, upper, size=(2000, model.nq)):
        pin.framesForwardKinematics(model, data, q)
        best = max(best, float(np.linalg.norm(data.oMf[tool_frame_id].translation - shoulder)))
    return best


@functools.lru_cache(maxsize=None)
def load_arm(name: str = DEFAULT_ARM) -> Arm:
    """The arm ``name`` (one of :data:`ARM_NAMES`), reduced and with its tool.

    Cached: every call with the same name returns the same object, which must
    therefore be treated as read-only.
    """
    import pinocchio as pin

    if name not in ARM_SPECS:
        raise RobotsError(f"unknown robot '{name}' (known: {', '.join(ARM_NAMES)})", key=name)
    spec = ARM_SPECS[name]
    robot = _load_full(name)
    full = robot.model

    q_lock = np.array(robot.q0, dtype=float)
    lock_ids = []
    for joint, value in zip(spec.locked_joints, spec.locked_values):
        joint_id = full.getJointId(joint)
        lock_ids.append(joint_id)
        q_lock[full.joints[joint_id].idx_q] = value
    model, (visual_model, collision_model) = pin.buildReducedModel(
        full, [robot.visual_model, robot.collision_model], lock_ids, q_lock)

    if not model.existFrame(spec.tool_frame):
        raise RobotsError(f"robot '{name}': no frame '{spec.tool_frame}' in its model", key=name)
    parent_frame_id = model.getFrameId(spec.tool_frame)
    parent = model.frames[parent_frame_id]
    frame_R_tool = np.array(spec.frame_R_tool, dtype=float)
    frame_T_tool = pin.SE3(frame_R_tool, frame_R_tool @ np.array([0.0, 0.0, spec.tool_offset_m]))
    tool_frame_id = model.addFrame(pin.Frame(
        TOOL_FRAME_NAME, parent.parentJoint, parent_frame_id,
        parent.placement * frame_T_tool, pin.FrameType.OP_FRAME))

    q_reference = (np.array(spec.reference_posture) if spec.reference_posture is not None
                   else np.array([q_lock[full.joints[full.getJointId(n)].idx_q]
                                  for n in model.names[1:]]))
    data = model.createData()
    pin.forwardKinematics(model, data, q_reference)
    # Shoulder: the origin of the second joint, the one that lifts the upper arm
    # (panda_joint2, shoulder_lift_joint, joint2): the centre of the reach sphere.
    shoulder = np.array(data.oMi[2].translation)
    reach = _reach(model, tool_frame_id, shoulder, np.random.default_rng(0))

    urdf_path = os.path.realpath(robot.urdf)
    return Arm(
        name=name,
        urdf=_robots_folder(urdf_path),
        urdf_path=urdf_path,
        package_dirs=[os.path.realpath(os.path.join(os.path.dirname(urdf_path), "..", "..", "..", ".."))],
        model=model,
        visual_model=visual_model,
        collision_model=collision_model,
        tool_frame=spec.tool_frame,
        frame_T_tool=frame_T_tool,
        tool_frame_id=tool_frame_id,
        tool_slip_axis=np.array([1.0, 0.0, 0.0]),
        tool_approach_axis=np.array([0.0, 0.0, 1.0]),
        tool_finger_axis=np.array([0.0, 1.0, 0.0]),
        joint_names=list(model.names[1:]),
        lower_limits=np.array(model.lowerPositionLimit),
        upper_limits=np.array(model.upperPositionLimit),
        velocity_limits=np.array(model.velocityLimit),
        q_reference=q_reference,
        shoulder_position=shoulder,
        reach_m=reach,
        gripper=spec.gripper,
        spec=spec,
    )
