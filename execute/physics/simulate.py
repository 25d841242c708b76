"""Step a rollout scene through a planned motion and record what happened.

Hand mode: the mocap body takes the planned tool pose at every step (positions
interpolated linearly, rotations by slerp between the trajectory's samples),
and the hand follows it through the weld. The grip motor's ``ctrl`` is the
trajectory's ``grip_force_N`` at that time (times ``grip_scale``, 1 unless a
sweep or a sabotage asks otherwise). Before the plan starts, the fingers close
on the handle for ``settle_s`` at the first commanded force.

The record (:class:`Record`) holds, at ``record_hz``: the mechanism's
coordinate, the hand's and the handle's poses, the pads' contact totals
(:mod:`execute.physics.probes`) and the hand's target.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from execute.physics.probes import Ids, read_contacts


@dataclass
class Record:
    """Series at the recorded steps (world frame)."""
    t: list = field(default_factory=list)                  # s, plan time
    qpos: list = field(default_factory=list)               # the mechanism's joint position(s)
    grasp_T: list = field(default_factory=list)            # (4, 4) the hand's grasp point
    handle_T: list = field(default_factory=list)           # (4, 4) the handle's centre, x along it
    target_T: list = field(default_factory=list)           # (4, 4) where the hand was sent
    pad_normal_N: list = field(default_factory=list)       # (2,)
    pad_contacts: list = field(default_factory=list)       # (2,)
    couple_Nm: list = field(default_factory=list)          # about the handle's axis
    environment_N: list = field(default_factory=list)
    commanded_N: list = field(default_factory=list)
    arm: list = field(default_factory=list)                # arm mode: (q, q_planned, torque, limit)
    wall_s: float = 0.0
    cpu_s: float = 0.0                                     # this process's CPU time: speed on a loaded machine

    def arrays(self) -> dict:
        return {key: np.asarray(value) for key, value in self.__dict__.items() if isinstance(value, list)}


def _pose(xpos, xmat) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = np.asarray(xmat).reshape(3, 3), xpos
    return T


class HandDriver:
    """Sends the mocap body along the planned tool poses (hand mode).

    The weld to the mocap body is a spring and damper against a body MuJoCo
    takes to be still, so the hand would trail a moving target by the damping's
    share, ``2 d tau v`` (``tau`` the weld's time constant, ``d`` ~0.95 its
    impedance, ``v`` the speed; 15 mm at 0.4 m/s with tau 0.02 s). The mocap body is sent that
    far ahead along the planned velocity (and turn rate), so that the hand
    itself follows the plan."""

    def __init__(self, model, motion, step_times: np.ndarray, lead_s: float = 0.0):
        from scipy.spatial.transform import Rotation, Slerp

        poses = motion.world_T_tool
        self.positions = np.column_stack([np.interp(step_times, motion.t, poses[:, i, 3]) for i in range(3)])
        rotations = Slerp(motion.t, Rotation.from_matrix(poses[:, :3, :3]))(step_times)
        self.matrices = rotations.as_matrix()
        lead = lead_s if lead_s else 2 * 0.95 * float(model.eq_solref[0, 0]) if model.neq else 0.0
        velocity = np.gradient(self.positions, step_times, axis=0) if len(step_times) > 1 else 0 * self.positions
        self.lead_positions = self.positions + lead * velocity
        turn = (rotations[1:] * rotations[:-1].inv()).as_rotvec() / np.diff(step_times)[:, None]
        turn = np.vstack([turn, turn[-1:]]) if len(turn) else np.zeros((1, 3))
        self.quats = (Rotation.from_rotvec(turn * lead) * rotations).as_quat()[:, [3, 0, 1, 2]]   # w, x, y, z

    def start(self, model, data) -> None:
        """Put the hand at the first pose (the weld starts there already)."""

    def apply(self, model, data, k: int) -> None:
        data.mocap_pos[0], data.mocap_quat[0] = self.lead_positions[k], self.quats[k]

    def target(self, k: int) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = self.matrices[k], self.positions[k]
        return T

    def arm_state(self, model, data, k: int):
        return None


def step_times(motion, timestep_s: float) -> np.ndarray:
    """The plan's time at every step, from 0 to its end (the last step at the end exactly)."""
    times = np.arange(0.0, motion.duration_s, timestep_s)
    return np.append(times, motion.duration_s) if motion.duration_s - times[-1] > 1e-9 else times


def settle(model, data, driver, force_N: float, seconds: float) -> None:
    """Close the fingers on the handle at ``force_N`` with the hand at the first pose."""
    import mujoco

    driver.start(model, data)
    driver.apply(model, data, 0)
    data.ctrl[0] = force_N
    for _ in range(int(round(seconds / model.opt.timestep))):
        driver.apply(model, data, 0)
        mujoco.mj_step(model, data)


def run(model, data, driver, times: np.ndarray, grip_N: np.ndarray, record_hz: float) -> Record:
    """Step through ``times`` (the step times) sending the driver's targets and the
    grip ``grip_N`` (one per step); record every ``1 / record_hz`` s."""
    import mujoco

    ids = Ids.of(model)
    every = max(1, int(round(1.0 / (record_hz * model.opt.timestep))))
    record = Record()
    started, cpu_started = time.perf_counter(), time.process_time()
    for k in range(len(times)):
        driver.apply(model, data, k)
        data.ctrl[0] = grip_N[k]
        mujoco.mj_step(model, data)
        if k % every == 0 or k == len(times) - 1:
            _record(record, model, data, ids, driver, k, times[k], grip_N[k])
    record.wall_s = time.perf_counter() - started
    record.cpu_s = time.process_time() - cpu_started
    return record


def _record(record: Record, model, data, ids: Ids, driver, k: int, t: float, grip: float) -> None:
    handle_T = _pose(data.site_xpos[ids.handle_site], data.site_xmat[ids.handle_site])
    contacts = read_contacts(model, data, ids, handle_T[:3, 0])
    record.t.append(t)
    record.qpos.append(data.qpos[ids.mechanism_qpos:ids.mechanism_qpos + (7 if model.jnt_type[
        model.joint("mechanism").id] == 0 else 1)].copy())
    record.grasp_T.append(_pose(data.site_xpos[ids.grasp_site], data.site_xmat[ids.grasp_site]))
    record.handle_T.append(handle_T)
    record.target_T.append(driver.target(k))
    record.pad_normal_N.append(contacts.pad_normal_N)
    record.pad_contacts.append(contacts.pad_contacts)
    record.couple_Nm.append(contacts.handle_couple_Nm)
    record.environment_N.append(contacts.environment_N)
    record.commanded_N.append(grip)
    arm = driver.arm_state(model, data, k)
    if arm is not None:
        record.arm.append(arm)
