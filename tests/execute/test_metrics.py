"""The plan's metrics: the hand's turn summed sample to sample, and the metrics of a real plan
against independent computations."""

import math

import numpy as np
import pytest
from candidates import door_candidate
from scipy.spatial.transform import Rotation

from execute.metrics import hand_turn, plan_metrics


def test_hand_turn_counts_a_full_circle():
    """A hand that turns a crank once ends where it began but has turned 360 deg."""
    angles = np.linspace(0.0, 2.0 * np.pi, 721)
    R_tool = Rotation.from_rotvec(np.outer(angles, [0.0, 0.0, 1.0])).as_matrix()
    total, twist = hand_turn(R_tool, np.array([0.0, 0.0, 1.0]))
    assert np.degrees(total) == pytest.approx(360.0, abs=0.1)
    assert np.degrees(twist) == pytest.approx(360.0, abs=0.1)


def test_turn_about_an_axis_is_signed_and_the_total_ignores_the_sign():
    angles = np.linspace(0.0, -math.pi / 2, 91)
    R_tool = Rotation.from_rotvec(np.outer(angles, [1.0, 0.0, 0.0])).as_matrix()
    total, twist = hand_turn(R_tool, np.array([1.0, 0.0, 0.0]))
    assert total == pytest.approx(math.pi / 2) and twist == pytest.approx(-math.pi / 2)
    assert hand_turn(R_tool, None)[1] is None


def test_a_plans_metrics_match_independent_computations(panda):
    candidate = door_candidate(panda)
    fine, timing = candidate.fine, candidate.timing
    metrics = plan_metrics(candidate, fine.R, None, self_collision_checks=7)
    assert metrics["position_error_max_mm"] == pytest.approx(1e3 * fine.position_error.max())
    assert metrics["joint_path_length_rad"] == pytest.approx(np.abs(np.diff(fine.Q, axis=0)).sum())
    peak = np.max(np.abs(np.diff(fine.Q, axis=0)) / np.diff(timing.t)[:, None] / panda.velocity_limits)
    assert metrics["peak_speed_fraction"] == pytest.approx(peak, rel=0.05)   # the timing's qd vs differences
    margin = np.minimum(fine.Q - panda.lower_limits, panda.upper_limits - fine.Q).min()
    assert metrics["joint_limit_margin_min_rad"] == pytest.approx(margin)
    assert metrics["timing"]["duration_s"] == pytest.approx(timing.t[-1])
    assert metrics["self_collision_checks"] == 7 and metrics["knots"] == len(fine.knots)


@pytest.mark.parametrize("tilt_deg", [0.0, 30.0, -30.0, 60.0])
def test_grasp_tilt_is_the_turn_about_the_closing_axis(tilt_deg):
    """A grasp of the family, ``base_R_tool = R R_y(phi)``, holds the handle along ``R_y(-phi) x``
    in the tool frame: its tilt is |phi| (closed form)."""
    from execute.metrics import grasp_metrics

    axis = Rotation.from_euler("y", -tilt_deg, degrees=True).as_matrix() @ np.array([1.0, 0.0, 0.0])
    grasp = grasp_metrics(axis, np.array([1.0, 0.0, 0.0]))
    assert grasp["handle_tilt_deg"] == pytest.approx(abs(tilt_deg), abs=1e-9)
    np.testing.assert_allclose(grasp["tool_handle_axis"], axis)


def test_a_tilted_rigid_door_grasp_holds_the_handle_on_the_hinge(panda, independent_tool_poses):
    """The real kitchen door (demos/data), planned rigid: its grasp's tool x lies off the hinge by the
    tilt metrics.grasp says (30 deg: the tilted grasp keeps 0.87 rad of joint-limit margin, the best
    untilted 0.73), and the handle axis it reports, taken through forward kinematics from the JSON
    alone, lies along the hinge at every sample with the closing axis across it: the handle lies in
    the pads' plane, which flat pads hold at any tilt. A choice, not a miss."""
    import os

    import slipkit

    data = os.path.join(os.path.dirname(__file__), "..", "..", "demos", "data", "kitchen-M2U00389.csv")
    result = slipkit.recognize(slipkit.read_recording(data)).result
    trajectory = slipkit.plan(result, panda, "rigid").to_dict()
    assert trajectory["feasible"]
    hinge = np.asarray(result.constraint.axis, float) / np.linalg.norm(result.constraint.axis)
    _, R, _, _ = independent_tool_poses(trajectory)
    grasp = trajectory["metrics"]["grasp"]

    def degrees_off_hinge(tool_vectors):
        return np.degrees(np.arccos(np.clip(np.abs(tool_vectors @ hinge), 0.0, 1.0)))

    assert min(abs(grasp["handle_tilt_deg"] - family) for family in (0.0, 30.0, 60.0)) < 1e-6
    assert grasp["handle_tilt_deg"] > 1.0                                    # this door's grasp is tilted
    assert degrees_off_hinge(R @ np.asarray(grasp["tool_handle_axis"])).max() < 1.0   # the handle on the hinge
    assert np.abs(degrees_off_hinge(R[:, :, 0]) - grasp["handle_tilt_deg"]).max() < 1.0  # tool x off it
    assert degrees_off_hinge(R @ panda.tool_finger_axis).min() > 89.0       # closing across it
