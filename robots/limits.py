"""What the arms' makers allow beyond the URDF: joint acceleration and jerk, and grip force.

URDFs carry position, velocity and effort limits only. A trajectory sent to an
arm must also keep its joint accelerations (and, where the maker documents
one, its jerk) inside the controller's limits, and ask of the gripper no more
force than it can hold. Each figure below names its source.

- **panda** (Franka Emika Panda, datasheet / FCI "Robot and interface
  specifications"): joint acceleration 15, 7.5, 10, 12.5, 15, 20, 20 rad/s^2;
  jerk 7500, 3750, 5000, 6250, 7500, 10000, 10000 rad/s^3. Franka Hand: 70 N
  continuous, 140 N peak grip force.
- **ur5** (Universal Robots): UR documents no joint acceleration limit (the
  joints are torque-limited); 5 rad/s^2 per joint is the value Universal
  Robots' own ``ur_moveit_config`` (``config/joint_limits.yaml``, ROS 2
  driver) sets for time parametrization "chosen conservatively". No jerk
  limit documented. Gripper: the modelled 2F-85-like parallel gripper is given
  the Robotiq 2F-85's datasheet maximum, 235 N. Its 20 N minimum is not
  applied to the modelled gripper: with it, slip at the default handle torque
  (0.3 N m on a 15 mm handle, 10 N load) would have no grip window (it needs
  less than 19.3 N), so a real 2F-85 needs a stiffer handle or a lighter grip.
- **xarm7** (UFACTORY xArm 7): joint acceleration up to 20 rad/s^2 (the
  ceiling of the controller's ``set_joint_maxacc`` in UFACTORY's xArm SDK and
  xArm Studio, 1145 deg/s^2); no jerk limit used. xArm Gripper: 30 N
  (UFACTORY's specification).
- **any other arm** (a user's URDF, or another example-robot-data model):
  nothing documented here, so a conservative 3 rad/s^2 per joint (below every
  figure above) and a grip of at most 70 N (the smallest continuous rating
  above but one: the Panda hand's), both settable; the trajectory says the
  limits are defaults.

A commanded grip force is sustained for the whole motion, so plans are held to
the gripper's *continuous* rating; the peak is reported beside it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robots.exceptions import RobotsError

#: Joint acceleration for an arm with no documented limit, rad/s^2.
DEFAULT_ACCELERATION = 3.0
#: Grip force for a gripper with no documented range, N.
DEFAULT_GRIP_MAX_N = 70.0


@dataclass(frozen=True)
class ArmLimits:
    """Joint acceleration and jerk limits (per arm joint, q order) and grip-force range."""

    acceleration: tuple            # rad/s^2 (m/s^2 for a prismatic joint)
    jerk: tuple | None             # rad/s^3, None where undocumented
    grip_min_N: float              # the least force the gripper can command
    grip_continuous_N: float       # held for the whole motion
    grip_peak_N: float
    source: str                    # where the figures come from

    def acceleration_array(self, nv: int) -> np.ndarray:
        return _per_joint(self.acceleration, nv, "acceleration")

    def jerk_array(self, nv: int) -> np.ndarray | None:
        return None if self.jerk is None else _per_joint(self.jerk, nv, "jerk")

    def as_dict(self) -> dict:
        return {"acceleration": list(self.acceleration),
                "jerk": None if self.jerk is None else list(self.jerk),
                "grip_force_N": {"min": self.grip_min_N, "continuous": self.grip_continuous_N,
                                 "peak": self.grip_peak_N},
                "source": self.source}


def _per_joint(values, nv: int, what: str) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.size == 1:
        array = np.full(nv, float(array.reshape(-1)[0]))
    if array.shape != (nv,) or not np.all(array > 0):
        raise RobotsError(f"{what} limits: need {nv} positive values, got {list(values)}")
    return array


ARM_LIMITS: dict[str, ArmLimits] = {
    "panda": ArmLimits(
        acceleration=(15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0),
        jerk=(7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0),
        grip_min_N=0.0, grip_continuous_N=70.0, grip_peak_N=140.0,
        source="Franka Emika Panda datasheet (joint acceleration and jerk; Franka Hand 70 N "
               "continuous, 140 N peak)"),
    "ur5": ArmLimits(
        acceleration=(5.0,) * 6, jerk=None,
        grip_min_N=0.0, grip_continuous_N=235.0, grip_peak_N=235.0,
        source="Universal Robots ur_moveit_config joint_limits.yaml (5 rad/s^2, UR documents "
               "no joint acceleration limit); Robotiq 2F-85 datasheet grip force up to 235 N "
               "(its 20 N minimum not applied to the modelled gripper)"),
    "xarm7": ArmLimits(
        acceleration=(20.0,) * 7, jerk=None,
        grip_min_N=0.0, grip_continuous_N=30.0, grip_peak_N=30.0,
        source="UFACTORY xArm SDK set_joint_maxacc ceiling (20 rad/s^2); xArm Gripper 30 N"),
}


def default_limits(acceleration: float = DEFAULT_ACCELERATION,
                   grip_max_N: float = DEFAULT_GRIP_MAX_N) -> ArmLimits:
    """Limits for an arm this module has no data for (see the module docstring)."""
    return ArmLimits(acceleration=(acceleration,), jerk=None, grip_min_N=0.0,
                     grip_continuous_N=grip_max_N, grip_peak_N=grip_max_N,
                     source=f"defaults: no documented limits for this arm ({acceleration:g} rad/s^2, "
                            f"grip at most {grip_max_N:g} N)")


def limits_for(name: str) -> ArmLimits:
    """The documented limits of arm ``name``, else :func:`default_limits`."""
    return ARM_LIMITS.get(name) or default_limits()
