"""The scene's geometry, framing and inputs (slipkit.viewer), checked against closed forms."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
import view_cases

from robots.grippers import stand_in_names
from slipkit.cli import main
from slipkit.core.validation import check_result
from slipkit.viewer import arm_view, camera, compose, export, scene, shapes
from slipkit.viewer.exceptions import ViewerError
from slipkit.viewer.server import LoopbackServer
from slipkit.viewer.sources import Sources


def constraint(result):
    return scene.SceneConstraint.from_result(check_result(result, "r.json"), "r.json")


def test_axial_grasp_points_follow_the_architecture_formula_and_project_back():
    c = constraint(view_cases.toaster_result())
    theta = np.array([0.0, -0.5, -1.2])
    e0, axis = np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0])
    expected = c.point + 0.2 * (np.outer(np.cos(theta), e0) + np.outer(np.sin(theta), np.cross(axis, e0)))
    np.testing.assert_allclose(c.grasp_points(theta), expected, atol=1e-12)
    np.testing.assert_allclose(c.coordinates(expected), theta, atol=1e-12)
    # A point off the arc projects to the angle of its direction from the axis.
    off = expected + 0.05 * axis + 0.03 * (expected - c.point)
    np.testing.assert_allclose(c.coordinates(off), theta, atol=1e-12)


@pytest.mark.parametrize("result", [view_cases.toaster_result(), view_cases.toaster_result("rigid"),
                                    view_cases.drawer_result(), view_cases.planar_result()])
def test_handle_motion_carries_the_start_grasp_point_along_the_constraint(result):
    c = constraint(result)
    coordinate = np.asarray(result["demonstration"]["coordinate"], float)
    moves = c.motion(coordinate)
    start = c.grasp_points(coordinate)[0]
    moved = (moves[:, :3, :3] @ start) + moves[:, :3, 3]
    np.testing.assert_allclose(moved, c.grasp_points(coordinate), atol=1e-12)
    # Axial: the handle turns about the hinge by the door angle; otherwise it does not turn.
    turn = np.degrees(np.arccos(np.clip((np.trace(moves[-1, :3, :3]) - 1) / 2, -1, 1)))
    expected = abs(np.degrees(coordinate[-1] - coordinate[0])) if result["base"] == "axial" else 0.0
    assert turn == pytest.approx(expected, abs=1e-6)


def test_rigid_axial_demonstration_turns_the_tongs_with_the_door_and_slip_does_not():
    from scipy.spatial.transform import Rotation

    for interaction, expected_deg in (("rigid", 80.0), ("slip", 0.0)):
        result = view_cases.toaster_result(interaction)
        demo = scene.tong_path_from_result(result, constraint(result))
        turn = Rotation.from_quat(demo.quaternions[-1]) * Rotation.from_quat(demo.quaternions[0]).inv()
        assert np.degrees(turn.magnitude()) == pytest.approx(expected_deg, abs=1e-6)


def test_fitting_distance_puts_every_point_inside_the_view_and_no_closer_works():
    rng = np.random.default_rng(3)
    points = rng.normal(size=(200, 3)) * [1.0, 0.4, 0.6]
    view = camera.three_quarter_view([0, 0, 1], [1, 0, 0])
    distance = camera.fitting_distance(points, view)

    def worst(d):
        # Independent projection: a pinhole at -d forward, looking along forward.
        relative = points + d * view.forward
        depth = relative @ view.forward
        tan_v = np.tan(np.radians(camera.FOV_DEG) / 2) * camera.FILL
        return max(np.max(np.abs(relative @ view.right) / depth) / (camera.ASPECT * tan_v),
                   np.max(np.abs(relative @ view.up) / depth) / tan_v)

    assert worst(distance) == pytest.approx(1.0, abs=1e-9)   # one point just touches the edge
    assert worst(0.97 * distance) > 1.0
    # The view axes are orthonormal and the camera looks down at the scene.
    basis = np.array([view.right, view.up, view.forward])
    np.testing.assert_allclose(basis @ basis.T, np.eye(3), atol=1e-12)
    assert view.forward[2] < 0


def test_panda_tool_point_is_the_tcp_frame_of_the_model():
    model, _ = arm_view.load_model(view_cases.PANDA_URDF)
    trajectory = view_cases.cached_trajectory("toaster", "slip")
    path = arm_view.arm_path(trajectory, "t.json", fps=1000.0)
    data = model.createData()
    import pinocchio as pin
    for k in (0, len(path.q) // 2, len(path.q) - 1):
        pin.framesForwardKinematics(model, data, path.q[k])
        # The URDF's panda_hand_tcp sits 0.1034 m along panda_hand's z: the trajectory's tool.
        np.testing.assert_allclose(path.tool_position_world[k], data.oMf[model.getFrameId("panda_hand_tcp")].translation,
                                   atol=1e-9)
    # Resampling at 1 kHz keeps the given samples' times and positions.
    assert path.t[0] == 0.0 and path.t[-1] == pytest.approx(trajectory["t"][-1])
    np.testing.assert_allclose(path.q[-1, :7], trajectory["q"][-1], atol=1e-12)


def test_scene_copies_sit_side_by_side_on_screen_and_the_handle_follows_each_arm():
    result = view_cases.toaster_result()
    trajectories = [view_cases.cached_trajectory("toaster", s) for s in ("rigid", "slip")]
    with LoopbackServer() as server:
        layout = compose.build_scene(server.visualizer, result, trajectories, Sources("r", ["a", "b"]))
    offset = layout.offsets[1] - layout.offsets[0]
    # Copies are shifted along the screen's right only, far enough not to overlap.
    assert abs(offset @ layout.view.forward) < 1e-9 and abs(offset @ layout.view.up) < 1e-9
    assert offset @ layout.view.right > 0.5
    # The camera frames everything with its distance from the closed form.
    assert np.linalg.norm(layout.camera_position) == pytest.approx(
        camera.fitting_distance(layout.points - layout.centre, layout.view))


def write(tmp_path, name, document):
    path = tmp_path / name
    path.write_text(json.dumps(document))
    return str(path)


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.pop("q"), "key 'q' is missing"),
    (lambda t: t.update(joint_names=["panda_joint1", "nope"] + t["joint_names"][2:]), "'nope' is not a 1-DoF joint"),
    (lambda t: t.update(t=[0.0] * len(t["t"])), "key 't'"),
    (lambda t: t["base_placement"].update(quaternion=[0, 0, 0]), "base_placement.quaternion"),
    (lambda t: t["tool"].update(frame="no_such_frame"), "tool.frame"),
    (lambda t: t.update(urdf="nothing/here.urdf"), "key 'urdf'"),
    (lambda t: t.update(urdf=5), "key 'urdf': expected a name, got 5"),
    (lambda t: t.update(t=t["t"][:1], q=t["q"][:1], grip_force_N=None), "key 't': expected 2 to"),
])
def test_bad_trajectory_is_one_line_naming_file_and_key(tmp_path, capsys, edit, message):
    trajectory = json.loads(json.dumps(view_cases.cached_trajectory("toaster", "slip")))
    edit(trajectory)
    result_path = write(tmp_path, "result.json", view_cases.toaster_result())
    trajectory_path = write(tmp_path, "traj.json", trajectory)
    assert main(["view", result_path, trajectory_path, "--html", str(tmp_path / "out.html")]) == 2
    error = capsys.readouterr().err.strip()
    assert "\n" not in error and "traj.json" in error and message in error, error
    assert not os.path.exists(tmp_path / "out.html")


def test_bad_result_is_one_line_naming_the_key(tmp_path, capsys):
    result = view_cases.toaster_result()
    del result["parameters"]["slip_axis"]
    result_path = write(tmp_path, "result.json", result)
    trajectory_path = write(tmp_path, "traj.json", view_cases.cached_trajectory("toaster", "slip"))
    assert main(["view", result_path, trajectory_path, "--html", str(tmp_path / "out.html")]) == 2
    error = capsys.readouterr().err.strip()
    assert error.endswith("result.json: key 'parameters.slip_axis' is missing"), error


def test_html_export_is_whole_or_not_at_all(tmp_path, monkeypatch):
    target = tmp_path / "page.html"
    target.write_text("old page")

    def fail(*_):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(ViewerError, match="page.html: cannot write: No space left on device"):
        export.write_page(str(target), "new page")
    assert target.read_text() == "old page"
    assert os.listdir(tmp_path) == ["page.html"]   # no temporary left behind


def test_view_html_is_one_self_contained_page(tmp_path):
    result_path = write(tmp_path, "result.json", view_cases.drawer_result())
    trajectory_path = write(tmp_path, "traj.json", view_cases.cached_trajectory("drawer", "rigid"))
    page = tmp_path / "drawer.html"
    assert main(["view", result_path, trajectory_path, "--html", str(page)]) == 0
    text = page.read_text()
    assert text.lstrip().startswith("<!DOCTYPE html>") and "<title>slipkit view:" in text
    # No server needed: no websocket connection, no external scripts.
    assert "viewer.connect()" not in text and "src=\"http" not in text
    assert "set_animation" in text or "animations" in text


class _Recorded:
    """A stand-in for a meshcat node that records what is set on each path."""

    def __init__(self, store, path=()):
        self.store, self.path = store, path

    def __getitem__(self, name):
        return _Recorded(self.store, self.path + (name,))

    def set_object(self, geometry, material=None):
        self.store["/".join(self.path)] = (geometry, material)

    def set_transform(self, matrix):
        pass


def test_approach_and_release_are_grey_and_the_engaged_part_blue():
    t = np.linspace(0.0, 6.0, 61)
    positions = np.column_stack([t, np.zeros_like(t), np.zeros_like(t)])
    demonstration = scene.TongPath(positions, t=t)
    engaged = {"t_start": 1.0, "t_end": 5.0, "method": "motion"}
    assert scene.engaged_rows(demonstration, engaged).sum() == 41
    assert scene.engaged_rows(demonstration, None).all()
    assert scene.engaged_rows(demonstration, {"t_start": "soon"}).all()  # a hand-edited result: nothing grey
    store = {}
    scene.draw_demonstration(_Recorded(store), demonstration, engaged=engaged)
    assert set(store) == {"path", "approach", "release"}
    colours = {name: material.color for name, (_, material) in store.items()}
    assert colours["approach"] == colours["release"] == shapes.color_int(scene.APPROACH_RGB)
    assert colours["path"] == shapes.color_int(scene.DEMO_RGB)
    # The blue path spans only the engaged part: 1 to 5 m along x here.
    vertices = np.asarray(store["path"][0].vertices).reshape(-1, 3)
    assert vertices[:, 0].min() > 0.95 and vertices[:, 0].max() < 5.05


def test_each_gauge_is_labelled_with_its_own_plans_peak_grip(monkeypatch):
    labels = []
    original = shapes.set_label

    def recording(node, text, *args, **kwargs):
        labels.append(text)
        return original(node, text, *args, **kwargs)

    monkeypatch.setattr(shapes, "set_label", recording)
    result = view_cases.toaster_result()
    trajectories = [view_cases.cached_trajectory("toaster", s) for s in ("rigid", "slip")]
    peaks = [max(trajectory["grip_force_N"]) for trajectory in trajectories]
    assert round(peaks[0]) != round(peaks[1])
    with LoopbackServer() as server:
        compose.build_scene(server.visualizer, result, trajectories, Sources("r", ["a", "b"]))
    gauges = [text for text in labels if text.startswith("grip")]
    top = max(peaks)
    assert gauges == [f"grip, peak {peak:.0f} N" + ("" if peak == top else f" (bar top {top:.0f} N)")
                      for peak in peaks]
    assert compose.gauge_text(12.2, 11.8) == "grip, peak 12 N"   # one plan, or the largest


def test_a_stand_in_gripper_is_drawn_where_the_trajectory_says_the_urdf_has_none():
    import pinocchio as pin

    trajectory = dict(view_cases.cached_trajectory("toaster", "slip"))
    names = stand_in_names(arm_view.STAND_IN_NAME)
    assert not any(g.name in names
                   for g in arm_view.arm_path(trajectory, "t.json").visual_model.geometryObjects)
    gripper = {"stand_in": True, "length_m": 0.1034, "radius_m": 0.04, "tip_clearance_m": 0.03}
    path = arm_view.arm_path({**trajectory, "gripper": gripper}, "t.json")
    placements = arm_view.geometry_placements(path)
    assert set(names) <= set(placements)
    # Independently: the URDF's model, the tool frame's pose, the cylinder's centre on the approach axis.
    from example_robot_data.robots_loader import getModelPath

    model = pin.buildModelFromUrdf(os.path.join(getModelPath(trajectory["urdf"]), trajectory["urdf"]))
    data = model.createData()
    frame = model.getFrameId(trajectory["tool"]["frame"])
    frame_T_tool = arm_view.pose_matrix(trajectory["tool"])
    for k in (0, len(path.q) // 2, len(path.q) - 1):
        pin.framesForwardKinematics(model, data, path.q[k])
        base_T_tool = data.oMf[frame].homogeneous @ frame_T_tool
        body = placements[names[0]][k]
        np.testing.assert_allclose(body[:3, 3], base_T_tool[:3, :3] @ [0.0, 0.0, -(0.1034 + 0.03) / 2]
                                   + base_T_tool[:3, 3], atol=1e-9)
        pad_a, finger_a, pad_b, finger_b = (placements[name][k][:3, 3] - base_T_tool[:3, 3]
                                            for name in names[1:])
        y, z = base_T_tool[:3, 1], base_T_tool[:3, 2]
        # The pads close on the handle (1.5 cm radius) across the finger travel: their centres
        # a handle's diameter plus one pad (8 mm) apart along tool y, on the held point's level.
        assert (pad_a - pad_b) @ y == pytest.approx(2 * 0.015 + 0.008, abs=1e-9)
        np.testing.assert_allclose([(pad_a + pad_b) @ y, pad_a @ z, pad_b @ z], 0.0, atol=1e-9)
        # Each finger outside its pad along the travel, and behind it along the approach.
        assert finger_a @ y > pad_a @ y > 0 > pad_b @ y > finger_b @ y
        assert finger_a @ z < 0 and finger_b @ z < 0
