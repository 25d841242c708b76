"""Arm mode: the whole arm from its URDF, its joints servoed along the planned ``q(t)``.

The arm is the trajectory's URDF as MuJoCo reads it (``MjSpec.from_string``):
visual meshes dropped (MuJoCo reads STL and OBJ, not the ``.dae`` visuals;
example-robot-data ships the collision meshes as STL), static links kept apart
(so that the tool frame exists), the model's own fingers removed and the
rollout's force-controlled gripper (:func:`execute.physics.scene.gripper_body`)
fixed to the tool frame at the trajectory's ``tool`` pose. The arm's geometry
touches the environment (and is reported when it does), not itself: the plan
was checked for self-collision.

Each planned joint gets a torque motor limited to the URDF's effort, driven by
computed-torque control: ``tau = M(q) (qdd* + kp e + kv de) + bias``, with
``q*``, ``qd*``, ``qdd*`` interpolated from the trajectory (its ``qd``/``qdd``
are not needed: finite differences of ``q``). The record keeps the joint error
and whether a torque reached its limit; :meth:`ArmDriver.summary` reports the
tracking error and the saturation.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET

import numpy as np

from execute.exceptions import ExecuteError
from execute.physics.scene import ENVIRONMENT, Handle, gripper_body, scene_xml
from execute.physics.simulate import HandDriver

#: How close (mm) the arm must keep the tool to the planned position.
TRACKING_TOLERANCE_MM = 5.0


def _urdf_for_mujoco(motion) -> tuple[str, dict]:
    """The URDF text with absolute mesh paths, no visuals, static links kept;
    and each joint's effort limit (N·m)."""
    text = open(motion.urdf_path, encoding="utf-8").read()
    marker = "/robots/"
    if marker not in motion.urdf_path:
        raise ExecuteError(f"arm mode: {motion.urdf_path}: only example-robot-data models are supported", key="urdf")
    robots = motion.urdf_path[:motion.urdf_path.rindex(marker) + len(marker)]
    text = text.replace("package://example-robot-data/robots/", robots)
    text = re.sub(r"<visual\b.*?</visual>", "", text, flags=re.S)
    text = re.sub(r"(<robot\b[^>]*>)", r'\1<mujoco><compiler fusestatic="false" discardvisual="true" '
                                       r'strippath="false"/></mujoco>', text, count=1)
    effort = {}
    for joint in ET.fromstring(text).iter("joint"):
        limit = joint.find("limit")
        if limit is not None and "effort" in limit.attrib:
            effort[joint.get("name")] = float(limit.get("effort"))
    return text, effort


def _arm_mjcf(motion, handle: Handle, settings) -> tuple[str, str, str]:
    """(assets, body, actuators) MJCF of the arm at its base, the gripper on its tool link."""
    import mujoco

    from execute.physics.scene import _quat, _v

    urdf, effort = _urdf_for_mujoco(motion)
    root = ET.fromstring(mujoco.MjSpec.from_string(urdf).to_xml())
    world = root.find("worldbody")
    for parent in world.iter("body"):
        for child in list(parent):
            if child.tag == "body" and "finger" in (child.get("name") or ""):
                parent.remove(child)
    for geom in world.iter("geom"):
        geom.set("contype", "0")
        geom.set("conaffinity", str(ENVIRONMENT))
    tool = next((b for b in world.iter("body") if b.get("name") == motion.tool_frame), None)
    if tool is None:
        raise ExecuteError(f"arm mode: no link {motion.tool_frame!r} in {motion.urdf_path}", key="tool.frame")
    tool.append(ET.fromstring(gripper_body(motion.frame_T_tool, handle, settings, free=False, gripper=motion.gripper)))
    T = motion.world_T_base
    body = (f'<body name="arm_base" pos="{_v(T[:3, 3])}" quat="{_quat(T[:3, :3])}">'
            + "".join(ET.tostring(child, encoding="unicode") for child in world) + "</body>")
    assets = "".join(ET.tostring(child, encoding="unicode") for child in (root.find("asset") or []))
    actuators = "".join(f'<motor name="arm_{name}" joint="{name}" ctrlrange="{-effort.get(name, 100.0):g} '
                        f'{effort.get(name, 100.0):g}" ctrllimited="true"/>' for name in motion.joint_names)
    return assets, body, actuators


def arm_scene(mechanism, motion, settings):
    """The arm-mode MjModel and its driver class."""
    import mujoco

    handle = Handle(settings.handle_radius_m, settings.mu)
    xml = scene_xml(mechanism, handle, motion.world_T_tool[0], settings, arm=_arm_mjcf(motion, handle, settings))
    try:
        model = mujoco.MjModel.from_xml_string(xml)
    except ValueError as error:
        raise ExecuteError(f"arm mode: MuJoCo cannot build {motion.urdf_path}: {error}", key="urdf") from None

    def driver(model, motion, times):
        return ArmDriver(model, motion, times, settings)

    return model, driver


class ArmDriver(HandDriver):
    """Computed-torque servos along the planned joints (targets kept for the record)."""

    def __init__(self, model, motion, times: np.ndarray, settings):
        super().__init__(model, motion, times)
        self.q = np.column_stack([np.interp(times, motion.t, motion.q[:, i]) for i in range(motion.q.shape[1])])
        self.qd = np.gradient(self.q, times, axis=0)
        self.qdd = np.gradient(self.qd, times, axis=0)
        joints = [model.joint(name) for name in motion.joint_names]
        self.qpos = np.array([int(j.qposadr[0]) for j in joints])
        self.dofs = np.array([int(j.dofadr[0]) for j in joints])
        self.actuators = np.array([model.actuator(f"arm_{name}").id for name in motion.joint_names])
        self.limit = model.actuator_ctrlrange[self.actuators, 1].copy()
        self.kp, self.kv = settings.arm_kp, settings.arm_kv
        self.torque = np.zeros(len(joints))
        self.names = list(motion.joint_names)

    def start(self, model, data) -> None:
        import mujoco

        data.qpos[self.qpos] = self.q[0]
        mujoco.mj_forward(model, data)

    def apply(self, model, data, k: int) -> None:
        import mujoco

        error = self.q[k] - data.qpos[self.qpos]
        rate = self.qd[k] - data.qvel[self.dofs]
        acceleration = np.zeros(model.nv)
        acceleration[self.dofs] = self.qdd[k] + self.kp * error + self.kv * rate
        inertial = np.zeros(model.nv)
        mujoco.mj_mulM(model, data, inertial, acceleration)
        self.torque = inertial[self.dofs] + data.qfrc_bias[self.dofs]
        data.ctrl[self.actuators] = self.torque          # MuJoCo clamps to the effort limit

    def arm_state(self, model, data, k: int):
        return np.concatenate([data.qpos[self.qpos], self.q[k], self.torque, self.limit])

    def summary(self, record: dict) -> dict:
        n = len(self.names)
        rows = record["arm"]
        q, target, torque, limit = rows[:, :n], rows[:, n:2 * n], rows[:, 2 * n:3 * n], rows[:, 3 * n:]
        saturated = np.abs(torque) >= limit
        track = np.linalg.norm(record["target_T"][:, :3, 3] - record["grasp_T"][:, :3, 3], axis=1) * 1e3
        worst = int(np.argmax(saturated.sum(axis=0) + np.max(np.abs(torque) / limit, axis=0)))
        return {"tracking_error_max_mm": float(track.max()), "tolerance_mm": TRACKING_TOLERANCE_MM,
                "joint_error_max_deg": float(math.degrees(np.max(np.abs(q - target)))),
                "saturated_fraction": float(np.mean(saturated.any(axis=1))),
                "torque_peak_fraction": float(np.max(np.abs(torque) / limit)),
                "worst_joint": self.names[worst], "servo": {"kp": self.kp, "kv": self.kv}}
