"""A crank turned a full circle (axial, slip): what slip between flat pads cannot do.

The person holds the crank's handle loosely: it turns in the hand while the
hand goes round once, keeping its orientation; holding it rigidly, they would
have to turn the hand a whole revolution, which no human wrist does. The robot
plans both. Letting the handle slip, its hand would keep still while the pull
on the handle turns a full circle about it; a handle turning between two flat
pads passes a pull only within atan(mu) of the finger travel (the pads'
friction goes into the turn), so the slip plan is refused, as physics refuses
it (the grasp is lost in `slipkit rollout`). What the robot can do is what a
wrist cannot: hold the handle rigidly and turn the hand the whole revolution
with the crank (the hand-turn row), the arm winding round for it (the
joint-path row), with a firmer grip; the table says whether this arm can.
"""

import numpy as np
from _common import parse, show
from scipy.spatial.transform import Rotation

import slipkit
from recognize.simulation.scenario import Scenario

# Crank axis horizontal (+y, pointing away from the person), handle along it.
AXIS = (0.0, 1.0, 0.0)
TONGS = Rotation.from_matrix(np.column_stack([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])).as_quat()
CRANK = Scenario("axial", "slip", duration_s=6.0, rate_hz=100.0, hinge_axis=AXIS, center_m=(0.0, 0.5, 1.0),
                 radius_m=0.12, swing_deg=360.0, zero_direction=(0.0, 0.0, 1.0), slip_deg=360.0,
                 tong_quaternion=tuple(TONGS), grip_force_N=(3.0, 6.0))

args = parse(__doc__)
recording = slipkit.simulate(CRANK, seed=0).to_recording()
recognition = slipkit.recognize(recording)  # the result, and the evidence behind it
result = recognition.result
print(f"recognized: {result.base}, interaction {result.interaction}, "
      f"crank radius {result.constraint.radius * 100:.1f} cm")
comparison = slipkit.compare(result, slipkit.load_arm("panda"), strategies=("rigid", "slip"))
show(args, result, comparison, recording, "crank, a full turn: rigid vs slip", recognition)
