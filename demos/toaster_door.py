"""Toaster-oven door, opened with orientation slip (axial, slip).

The door is hinged at the bottom; the person pulls its handle down 80 deg
while the hand turns only about 15 deg: the handle rolls 65 deg between the
tong pads. Recognition finds the hinge (axial) and the slip about the handle;
the robot then plans the door twice. With a rigid grasp its hand turns the
full 80 deg with the door. With a slipping grasp the hand would hardly turn,
but a handle turning between the robot's flat pads passes a pull only within
atan(mu) of the finger travel (the pads' friction goes into the turn), and the
door turns the pull 80 deg past a still hand, more than 2 atan(mu) (64 deg at
the recognized mu): the slip plan is refused, as physics refuses it (the grasp
is lost in `slipkit rollout`), and the rigid plan is the one to use.
"""

from _common import parse, show

import slipkit
from recognize.simulation.scenario import toaster_door_slip

args = parse(__doc__)
recording = slipkit.simulate(toaster_door_slip(), seed=0).to_recording()
recognition = slipkit.recognize(recording)  # the result, and the evidence behind it
result = recognition.result
print(f"recognized: {result.base}, interaction {result.interaction}")

# Both grasps from the same base placement: the rigid hand turns with the door,
# the slipping hand keeps its orientation about the slip axis.
arm = slipkit.load_arm("panda")
comparison = slipkit.compare(result, arm, strategies=("rigid", "slip"))
for strategy, trajectory in comparison.trajectories.items():
    print(f"{strategy}: {'feasible' if trajectory.feasible else 'refused'}, hand turns "
          f"{trajectory.metrics['hand_turn_deg']:.0f} deg, grip up to {trajectory.grip_force_N.max():.1f} N")
show(args, result, comparison, recording, "toaster-oven door: rigid vs slip", recognition)
