"""execute.physics.arm: the whole Panda from its URDF (collision STL meshes), servoed along q(t)."""

from __future__ import annotations

from execute.physics import rollout
from execute.physics.arm import _urdf_for_mujoco
from execute.physics.planned import planned_motion


def test_the_urdf_reaches_mujoco_without_visuals_and_with_its_effort_limits(toaster):
    text, effort = _urdf_for_mujoco(planned_motion(toaster["rigid"]))
    assert "<visual" not in text and ".dae" not in text and "package://" not in text
    assert effort["panda_joint1"] == 87.0 and effort["panda_joint7"] == 12.0   # the URDF's efforts, N·m


def test_the_rigid_toaster_plan_succeeds_with_the_whole_arm(toaster):
    answer = rollout(toaster["result"], toaster["rigid"], mode="arm", measure_creep=False)
    assert answer.success, answer.reasons
    arm = answer.arm
    assert arm["saturated_fraction"] == 0.0 and 0.0 < arm["torque_peak_fraction"] < 1.0
    assert arm["tracking_error_max_mm"] < 5.0 and arm["joint_error_max_deg"] < 1.0
    # the door followed the arm as it followed the plan
    assert answer.figures["coordinate"]["error_max"] < 3.0
