"""Toaster-oven door, opened with orientation slip (axial, slip).

The door is hinged at the bottom; the person pulls its handle down 80 deg
while the hand turns only about 15 deg: the handle rolls 65 deg between the
tong pads. Recognition finds the hinge (axial) and the slip about the handle;
the robot then opens the door twice: with a rigid grasp its hand must turn
the full 80 deg with the door, with a slipping grasp it hardly turns at all.
"""

from _common import parse, show

import slipkit
from recognize.simulation.scenario import toaster_door_slip

args = parse(__doc__)
recording = slipkit.simulate(toaster_door_slip(), seed=0).to_recording()
result = slipkit.recognize(recording).result
print(f"recognized: {result.base}, interaction {result.interaction}")

# Both grasps from the same base placement: the rigid hand turns with the door,
# the slipping hand keeps its orientation about the slip axis.
arm = slipkit.load_arm("panda")
comparison = slipkit.compare(result, arm, strategies=("rigid", "slip"))
for strategy, trajectory in comparison.trajectories.items():
    print(f"{strategy}: hand turns {trajectory.metrics['hand_turn_deg']:.0f} deg, "
          f"grip up to {trajectory.grip_force_N.max():.1f} N")
show(args, result, comparison, recording, "toaster-oven door: rigid vs slip")
