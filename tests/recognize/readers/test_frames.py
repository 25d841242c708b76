"""The world's up from a ROS frame's name (REP-103, REP-105)."""

import numpy as np
import pytest

from recognize.readers.frames import frame_up


@pytest.mark.parametrize("frame", ["camera_color_optical_frame", "/head_camera_rgb_optical_frame",
                                   "robot1/camera_optical", " kinect_depth_optical_frame "])
def test_a_cameras_optical_frame_has_y_down(frame):
    # REP-103: x right, y down, z forward; a level camera's up is -y.
    up = np.array(frame_up(frame))
    assert up.tolist() == [0.0, -1.0, 0.0]
    x_right, z_forward = np.array([1.0, 0, 0]), np.array([0, 0, 1.0])
    assert up @ x_right == 0 and up @ z_forward == 0 and np.cross(z_forward, x_right) @ up == -1


@pytest.mark.parametrize("frame", ["map", "odom", "world", "earth", "base_link", "base_footprint", "/map",
                                   "robot1/odom"])
def test_world_like_frames_have_z_up(frame):
    assert frame_up(frame) == (0.0, 0.0, 1.0)


@pytest.mark.parametrize("frame", ["", None, "mocap", "camera", "optical_frame_mount", "map_old", "tongs"])
def test_other_names_say_nothing(frame):
    assert frame_up(frame) is None
