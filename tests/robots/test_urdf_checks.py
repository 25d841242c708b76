"""A user's URDF and SRDF: impossible joint limits and malformed files are one line naming the
file (and joint), with the parsers' own output summarised in it, never printed around it."""

import os
import re

import pytest

from robots.arms import load_arm, load_urdf_arm
from robots.exceptions import RobotsError


@pytest.fixture(scope="module")
def ur5_urdf():
    """The UR5's URDF text, and the package folder its meshes resolve from."""
    path = load_arm("ur5").urdf_path
    with open(path, encoding="utf-8") as stream:
        return stream.read(), path.rsplit("/example-robot-data/", 1)[0]


def _with_first_limits(text: str, lower: str, upper: str) -> str:
    return re.sub(r'lower="[^"]*" upper="[^"]*"', f'lower="{lower}" upper="{upper}"', text, count=1)


@pytest.mark.parametrize("lower, upper, message", [
    ("1", "-1", "joint 'shoulder_pan_joint': lower limit 1 is not below upper limit -1"),
    ("-1e300", "1e300", "joint 'shoulder_pan_joint': position limits [-1e+300, 1e+300] beyond ±1000 (rad or m): "
     "give the joint's real limits"),
    ("0", "0", "joint 'shoulder_pan_joint': lower limit 0 is not below upper limit 0"),
])
def test_impossible_joint_limits_are_one_line_naming_the_joint(ur5_urdf, tmp_path, lower, upper, message):
    """Issue 19 (8): these were tracebacks (random sampling between the limits)."""
    text, packages = ur5_urdf
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(_with_first_limits(text, lower, upper))
    with pytest.raises(RobotsError) as caught:
        load_urdf_arm(str(urdf), "tool0", package_dirs=(packages,))
    assert str(caught.value) == f"{urdf}: {message}"
    assert caught.value.joint == "shoulder_pan_joint"


def test_a_velocity_limit_of_zero_is_refused(ur5_urdf, tmp_path):
    text, packages = ur5_urdf
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(text.replace('velocity="3.15"', 'velocity="0"', 1))
    with pytest.raises(RobotsError, match=r"joint 'shoulder_pan_joint': velocity limit 0: expected more than 0"):
        load_urdf_arm(str(urdf), "tool0", package_dirs=(packages,))


def test_parser_noise_joins_the_one_line(ur5_urdf, tmp_path, capfd):
    """A cut URDF: urdfdom printed its complaint on the process's stderr before slipkit's line."""
    text, packages = ur5_urdf
    urdf = tmp_path / "cut.urdf"
    urdf.write_text(text[: len(text) // 2])
    with pytest.raises(RobotsError) as caught:
        load_urdf_arm(str(urdf), "tool0", package_dirs=(packages,))
    captured = capfd.readouterr()
    assert captured.err == "" and captured.out == ""
    message = str(caught.value)
    assert message.startswith(f"{urdf}: cannot build a model: ") and "\n" not in message
    assert "(the parser said: Error:" in message and "Line number=" in message


@pytest.mark.parametrize("content, message", [
    ("<robot name='ur5'><disable_collisions link1=", "not a usable SRDF: "),
    ("FIFO", "is a FIFO, not a SRDF file"),
])
def test_a_malformed_srdf_is_one_line(ur5_urdf, tmp_path, capfd, content, message):
    text, packages = ur5_urdf
    urdf, srdf = tmp_path / "arm.urdf", tmp_path / "arm.srdf"
    urdf.write_text(text)
    if content == "FIFO":
        os.mkfifo(srdf)
    else:
        srdf.write_text(content)
    with pytest.raises(RobotsError) as caught:
        load_urdf_arm(str(urdf), "tool0", str(srdf), package_dirs=(packages,))
    assert str(caught.value).startswith(f"{srdf}: {message}") and "\n" not in str(caught.value)
    assert capfd.readouterr().err == ""
