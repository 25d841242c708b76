"""``rollout(result, trajectory)``: try a planned trajectory in MuJoCo against its mechanism.

The result (contract §3) gives the mechanism, the trajectory (contract §4 with
``grip_force_N``) the motion, the grip and (``metrics.environment``) the
environment it was checked against. Hand mode (default) sends the hand along
the planned tool pose; arm mode (:mod:`execute.physics.arm`) drives the arm's
joints. The answer (:class:`Rollout`) has the figures of
:mod:`execute.physics.figures`, the verdict of :mod:`execute.physics.verdict`,
the creep of the contact settings (:mod:`execute.physics.creep`) and the
speed of the simulation. Same inputs, same rollout: MuJoCo is deterministic
on one thread and nothing here is random.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from execute.exceptions import ExecuteError
from execute.physics.settings import MODES, RolloutSettings, resolved
from slipkit.core.files import json_ready, write_json_atomically
from slipkit.core.validation import check_result


def _mujoco():
    try:
        import mujoco
    except ImportError:
        raise ExecuteError("a rollout needs MuJoCo: pip install 'slipkit[physics]'") from None
    return mujoco


@dataclass
class Rollout:
    """A rollout's answer: ``success``, ``reasons`` (empty on success), ``figures``,
    ``creep``, ``speed``, ``series`` (the recorded time series) and what it tried."""

    success: bool
    reasons: list
    strategy: str
    mode: str
    mechanism: dict
    figures: dict
    creep: dict
    speed: dict
    contact_settings: dict
    grip_scale: float
    arm: dict | None = None
    series: dict = field(default_factory=dict, repr=False)

    def to_dict(self, series: bool = True) -> dict:
        out = {"success": self.success, "reasons": list(self.reasons), "strategy": self.strategy,
               "mode": self.mode, "grip_scale": self.grip_scale, "mechanism": self.mechanism,
               **self.figures, "creep": self.creep, "speed": self.speed,
               "contact_settings": self.contact_settings}
        if self.arm is not None:
            out["arm"] = self.arm
        if series:
            out["series"] = self.series
        return json_ready(out)

    def write(self, path) -> None:
        write_json_atomically(path, self.to_dict(), ExecuteError, indent=None)

    def summary(self) -> str:
        from execute.physics.summary import summary

        return summary(self)


def _contact_settings(settings: RolloutSettings) -> dict:
    return {"cone": "elliptic", "impratio": settings.impratio, "noslip_iterations": settings.noslip_iterations,
            "condim": 3, "rolling_friction": 0.0, "torsional_friction": 0.0, "timestep_s": settings.timestep_s,
            "pad_solref_s": settings.contact_timeconst_s, "hand_weld_solref_s": settings.hand_timeconst_s,
            "pad_mu": settings.mu, "gravity": "off (the plan's load model has none)"}


def rollout(result: dict, trajectory: dict, mode: str = "hand", settings: RolloutSettings | None = None,
            grip_scale: float = 1.0, measure_creep: bool = True, source: str = "result",
            trajectory_source: str = "trajectory") -> Rollout:
    """Try ``trajectory`` (a dict, contract §4) in physics against ``result``'s mechanism
    (a dict, contract §3, or a :class:`slipkit.core.result.Result`).

    ``grip_scale`` multiplies the trajectory's ``grip_force_N`` (1: as written);
    ``measure_creep`` False skips the static hold (a sweep measures it once).
    """
    from execute.physics.creep import measure_creep as creep_of
    from execute.physics.creep import press_block
    from execute.physics.figures import figures as figures_of
    from execute.physics.mechanism import mechanism_for
    from execute.physics.planned import planned_motion
    from execute.physics.probes import Ids
    from execute.physics.simulate import HandDriver, run, settle, step_times
    from execute.physics.verdict import reasons as reasons_of

    mujoco = _mujoco()
    if mode not in MODES:
        raise ExecuteError(f"mode {mode!r}: expected one of {', '.join(MODES)}", key="mode")
    if not (math.isfinite(grip_scale) and grip_scale >= 0):
        raise ExecuteError(f"grip scale {grip_scale!r}: expected a finite number >= 0", key="grip_scale")
    result = result if isinstance(result, dict) else result.to_dict()    # a typed Result too
    check_result(result, source)
    motion = planned_motion(trajectory, trajectory_source)
    settings = resolved(settings or RolloutSettings(), motion.mu)
    mechanism = mechanism_for(result, trajectory, motion, settings)
    started = time.perf_counter()
    if mode == "arm":
        from execute.physics.arm import arm_scene

        model, driver_of = arm_scene(mechanism, motion, settings)
    else:
        from execute.physics.scene import Handle, scene_xml

        model = mujoco.MjModel.from_xml_string(
            scene_xml(mechanism, Handle(settings.handle_radius_m, settings.mu), motion.world_T_tool[0], settings,
                      gripper=motion.gripper))
        driver_of = HandDriver
    build_s = time.perf_counter() - started
    times = step_times(motion, settings.timestep_s)
    driver = driver_of(model, motion, times)
    ids = Ids.of(model)
    creep = creep_of(model, ids, driver, motion, mechanism, settings) if measure_creep else {}
    grip = np.interp(times, motion.t, motion.grip_force_N) * grip_scale
    data = mujoco.MjData(model)
    press_block(model, data, mechanism)
    settle(model, data, driver, float(grip[0]), settings.settle_s)
    ran = run(model, data, driver, times, grip, settings.record_hz)
    record = ran.arrays()
    figures, series = figures_of(motion, mechanism, record, settings)
    arm = driver.summary(record) if mode == "arm" else None
    reasons = reasons_of(motion.strategy, mechanism.kind, figures, settings, arm, motion.slip_bounded)
    run_s = ran.wall_s
    speed = {"simulated_s": float(times[-1]), "wall_s": run_s, "cpu_s": ran.cpu_s, "build_s": build_s,
             "real_time_factor": float(times[-1]) / max(run_s, 1e-9),
             "real_time_factor_cpu": float(times[-1]) / max(ran.cpu_s, 1e-9), "threads": 1}
    return Rollout(success=not reasons, reasons=reasons, strategy=motion.strategy, mode=mode,
                   mechanism=_describe(mechanism), figures=figures, creep=creep, speed=speed,
                   contact_settings=_contact_settings(settings), grip_scale=grip_scale, arm=arm,
                   series=series)


def _describe(mechanism) -> dict:
    return {"kind": mechanism.kind, "name": mechanism.name, "axis": mechanism.axis.tolist(),
            "anchor": mechanism.anchor.tolist(), "handle_point": mechanism.handle_point.tolist(),
            "handle_axis": mechanism.handle_axis.tolist(),
            "joint_range": list(mechanism.joint_range) if mechanism.joint_range else None,
            "friction_loss": mechanism.friction_loss, "lever_m": mechanism.lever_m,
            "mass_kg": mechanism.mass_kg, "press_force_N": mechanism.press_force_N,
            "environment": [box.name for box in mechanism.boxes]}
