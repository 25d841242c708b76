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

from robots.catalogue import unknown_robot_message
from robots.collision_pairs import remove_touching_pairs
from robots.exceptions import RobotsError
from robots.limits import ArmLimits, default_limits, limits_for
from robots.packages import find_packages, pinocchio_package_dirs, resolve_urdf
from robots.specs import ARM_NAMES, ARM_SPECS, DEFAULT_ARM, ArmSpec, generic_spec
from robots.urdf_checks import check_file, check_joint_limits, parser_output, what_the_parser_said

#: Name of the frame added to every reduced model at the tool point.
TOOL_FRAME_NAME = "slipkit_tool"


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
    limits: ArmLimits = field(default_factory=default_limits)  # robots.limits

    @property
    def acceleration_limits(self) -> np.ndarray:
        """(nv,) rad/s^2, from :mod:`robots.limits`."""
        return self.limits.acceleration_array(self.model.nv)

    @property
    def jerk_limits(self) -> np.ndarray | None:
        """(nv,) rad/s^3 where documented, else None."""
        return self.limits.jerk_array(self.model.nv)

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


@dataclass
class _Loaded:
    """A full model as loaded (from example-robot-data or a user's URDF)."""
    model: object
    visual_model: object
    collision_model: object
    q0: np.ndarray
    urdf_path: str
    urdf: str               # as a trajectory names it
    package_dirs: list


def _example_robot(name: str) -> _Loaded:
    robot = _load_full(name)
    urdf_path = os.path.realpath(robot.urdf)
    return _Loaded(robot.model, robot.visual_model, robot.collision_model,
                   np.array(robot.q0, dtype=float), urdf_path, _robots_folder(urdf_path),
                   [os.path.realpath(os.path.join(os.path.dirname(urdf_path), "..", "..", "..", ".."))])


@functools.lru_cache(maxsize=None)
def load_arm(name: str = DEFAULT_ARM, tool_frame: str | None = None) -> Arm:
    """The arm ``name``, reduced and with its tool.

    ``name``: one of :data:`ARM_NAMES` (tuned: tool, gripper, posture), or any
    other robot that ``example_robot_data.load`` knows (see
    :func:`_generic_spec`; ``tool_frame`` then picks the tool frame).

    Cached: every call with the same arguments returns the same object, which
    must therefore be treated as read-only.
    """
    if name in ARM_SPECS and tool_frame is None:
        return _build(name, _example_robot(name), ARM_SPECS[name])
    from example_robot_data.robots_loader import ROBOTS

    if name not in ROBOTS:
        raise RobotsError(unknown_robot_message(name, ARM_NAMES), key=name)
    loaded = _example_robot(name)
    if not len(loaded.collision_model.collisionPairs):  # a model without an SRDF
        loaded.collision_model.addAllCollisionPairs()
        remove_touching_pairs(loaded.model, loaded.collision_model, loaded.q0)
    return _build(name, loaded, generic_spec(name, loaded.model, tool_frame))


def load_urdf_arm(urdf_path: str, tool_frame: str, srdf_path: str | None = None,
                  package_dirs: tuple = (), slip_axis=None) -> Arm:
    """A user's arm from its URDF (and optional SRDF), the held point at ``tool_frame``.

    Its limits are :func:`robots.limits.default_limits` (nothing documented),
    whatever the file is called. Self-collision pairs: every pair, less the
    SRDF's disabled ones; without
    an SRDF, less the pairs on the same or adjacent joints and those already
    in contact at the reference posture (the SRDF's, else the middle of the
    joint ranges).
    """
    import pinocchio as pin

    check_file(urdf_path, "URDF")
    path = os.path.realpath(urdf_path)
    # package:// resolved as ROS does (robots.packages), then given to Pinocchio as
    # absolute paths: its own search wants the folder above each package.
    try:
        with open(path, encoding="utf-8") as file:
            text = file.read()
    except (OSError, UnicodeDecodeError) as error:
        raise RobotsError(f"{urdf_path}: cannot read: {error}", file=urdf_path) from error
    folders = find_packages(urdf_path, text, package_dirs)
    resolved = resolve_urdf(urdf_path, text, folders)
    dirs = pinocchio_package_dirs(folders) or [os.path.dirname(path)]
    said: list[str] = []
    try:
        with parser_output(said):
            model = pin.buildModelFromXML(resolved)
            collision_model = pin.buildGeomFromUrdfString(model, resolved, pin.GeometryType.COLLISION,
                                                         package_dirs=dirs)
            visual_model = pin.buildGeomFromUrdfString(model, resolved, pin.GeometryType.VISUAL,
                                                      package_dirs=dirs)
    except Exception as error:  # Pinocchio raises ValueError/RuntimeError for bad files
        raise RobotsError(f"{urdf_path}: cannot build a model: {_first_line(error)}{what_the_parser_said(said)}",
                          file=urdf_path) from None
    check_joint_limits(model, urdf_path)
    q0 = np.clip((model.lowerPositionLimit + model.upperPositionLimit) / 2, -np.pi, np.pi)
    collision_model.addAllCollisionPairs()
    if srdf_path is not None:
        check_file(srdf_path, "SRDF")
        try:
            with parser_output(said):
                pin.removeCollisionPairs(model, collision_model, srdf_path, False)
        except Exception as error:  # noqa: BLE001  (the SRDF reader's errors are the file's)
            raise RobotsError(f"{srdf_path}: not a usable SRDF: {_first_line(error)}{what_the_parser_said(said)}",
                              file=srdf_path) from None
        try:
            q0 = pin.loadReferenceConfigurations(model, srdf_path, False) or q0
            q0 = np.array(model.referenceConfigurations[next(iter(model.referenceConfigurations)).key()])
        except (StopIteration, RuntimeError, ValueError):
            pass
    else:
        remove_touching_pairs(model, collision_model, q0)
    name = os.path.splitext(os.path.basename(path))[0]
    loaded = _Loaded(model, visual_model, collision_model, np.array(q0, dtype=float), path, path, dirs)
    return _build(name, loaded, generic_spec(name, model, tool_frame, slip_axis), default_limits())


def _first_line(error: Exception) -> str:
    return str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__


def _build(name: str, loaded: _Loaded, spec: ArmSpec, limits: ArmLimits | None = None) -> Arm:
    """The reduced arm: locked joints fixed, the tool frame added, reach measured."""
    import pinocchio as pin

    full = loaded.model
    if any(full.joints[j].nq != full.joints[j].nv for j in range(1, full.njoints)
           if full.names[j] not in spec.locked_joints):
        raise RobotsError(f"robot '{name}': has joints that are not 1-DoF revolute or prismatic "
                          "(continuous, spherical or free): not supported", key=name)
    q_lock = loaded.q0.copy()
    lock_ids = []
    for joint, value in zip(spec.locked_joints, spec.locked_values):
        joint_id = full.getJointId(joint)
        lock_ids.append(joint_id)
        if value is not None:
            q_lock[full.joints[joint_id].idx_q] = value
    model, (visual_model, collision_model) = pin.buildReducedModel(
        full, [loaded.visual_model, loaded.collision_model], lock_ids, q_lock)
    if model.nq == 0:
        raise RobotsError(f"robot '{name}': no joints left to plan with", key=name)
    if np.any(model.velocityLimit <= 0):
        slow = model.names[1 + int(np.argmin(model.velocityLimit))]
        raise RobotsError(f"robot '{name}': joint '{slow}' has no velocity limit in its URDF",
                          key=name, joint=slow)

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
    shoulder = np.array(data.oMi[min(2, model.njoints - 1)].translation)
    reach = _reach(model, tool_frame_id, shoulder, np.random.default_rng(0))

    return Arm(
        name=name,
        urdf=loaded.urdf,
        urdf_path=loaded.urdf_path,
        package_dirs=loaded.package_dirs,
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
        limits=limits or limits_for(name),
    )
