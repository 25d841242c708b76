"""The arms an unknown --robot is answered with: each is an arm slipkit plans for, and the
answer leaves the quadrupeds and humanoids out but says how to see them."""

import subprocess
import sys

import pytest
from example_robot_data.robots_loader import ROBOTS

from robots.arms import ARM_NAMES, load_arm
from robots.catalogue import ALL_MODELS_COMMAND, OTHER_ARMS, unknown_robot_message
from robots.exceptions import RobotsError


@pytest.mark.parametrize("name", OTHER_ARMS)
def test_every_listed_arm_loads_as_one_fixed_base_chain(name):
    assert not ROBOTS[name].free_flyer
    arm = load_arm(name)
    # One arm: six or seven joints from the base to the tool, every one of them moved by the tool.
    assert 6 <= arm.nq <= 7
    tool_joint = arm.model.frames[arm.tool_frame_id].parentJoint
    assert arm.model.supports[tool_joint].tolist()[1:] == list(range(1, arm.model.njoints))


def test_an_unknown_robot_lists_the_arms_and_how_to_see_the_rest():
    with pytest.raises(RobotsError) as raised:
        load_arm("pandaa")
    message = str(raised.value)
    assert "\n" not in message and "'pandaa'" in message
    for name in (*ARM_NAMES, *OTHER_ARMS):
        assert name in message
    for not_an_arm in ("anymal", "talos_full", "solo12", "go2", "allegro_left_hand"):
        assert not_an_arm not in message
    assert message == unknown_robot_message("pandaa", ARM_NAMES) and ALL_MODELS_COMMAND in message


def test_the_command_for_the_rest_lists_every_model():
    command = ALL_MODELS_COMMAND.split()
    completed = subprocess.run([sys.executable, *command[1:]], capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0
    assert all(name in completed.stdout for name in ROBOTS)
