"""Toaster-oven door, opened with orientation slip (axial, slip).

The door is hinged at the bottom; the person pulls its handle down 80 deg
while the hand turns only about 15 deg: the handle rolls 65 deg between the
tong pads. Recognition finds the hinge (axial) and the slip about the handle;
the robot then plans the door twice. With a rigid grasp its hand turns the
full 80 deg with the door. A handle turning between the robot's flat pads
passes a pull only within atan(mu) of the finger travel (the pads' friction
goes into the turn), and the door turns the pull 80 deg, more than 2 atan(mu)
(64 deg at the recognized mu): a still hand loses the grasp (`slipkit
rollout`). So the slip plan's hand turns about the handle only as far as
keeps the pull inside the cone, and the handle turns 2 alpha in the fingers
(alpha = 0.8 atan(mu)). With the handle 5 cm off the door, the leaf swings
into the Panda's hand as the handle turns in it, from every grasp the cone
allows: the slip plan is refused for that, and the rigid plan is the one to
use. On a pull bar 15 cm off the door (`--handle-standoff 0.15`), the same
slip plan is feasible (its line is printed last), and it holds in physics.
"""

from _common import parse, show

import slipkit
from execute.environment import EnvironmentSettings
from recognize.simulation.scenario import toaster_door_slip

args = parse(__doc__)
recording = slipkit.simulate(toaster_door_slip(), seed=0).to_recording()
recognition = slipkit.recognize(recording)  # the result, and the evidence behind it
result = recognition.result
print(f"recognized: {result.base}, interaction {result.interaction}")

# Both grasps from the same base placement: the rigid hand turns with the door,
# the slipping hand turns only as far as the friction cone asks.
arm = slipkit.load_arm("panda")
comparison = slipkit.compare(result, arm, strategies=("rigid", "slip"))
for strategy, trajectory in comparison.trajectories.items():
    turn = trajectory.metrics.get("hand_turn_deg")
    print(f"{strategy}: {'feasible' if trajectory.feasible else 'refused'}"
          + ("" if turn is None else f", hand turns {turn:.0f} deg, grip up to {trajectory.grip_force_N.max():.1f} N"))
bar = slipkit.plan(result, arm, "slip", slipkit.PlanSettings(environment_settings=EnvironmentSettings(
    handle_standoff_m=0.15)))
slip = bar.metrics.get("slip") or {}
print(f"on a 15 cm pull bar: slip {'feasible' if bar.feasible else 'refused: ' + bar.infeasible_reason}"
      + (f", hand turns {slip['hand_turn_deg']:.0f} deg, the handle {slip['slip_in_fingers_deg']:.0f} deg "
         f"in the fingers" if slip else ""))
show(args, result, comparison, recording, "toaster-oven door: rigid vs slip", recognition)
