"""A crank turned a full circle (axial, slip): what a rigid grasp cannot do.

The crank's handle is held loosely and turns in the hand while the hand goes
round once, keeping its orientation. A person holding it rigidly would have
to turn the hand a whole revolution about the crank axis, which no human
wrist does. The robot plans both. Held rigidly, its hand turns the whole
revolution as well (the hand-turn row), the arm winding round for it (the
joint-path row); letting the handle slip, the hand turns only as far as it
needs to steer clear of the crank arm, on a shorter joint path and with a
lighter grip. The recommendation below says which the robot should use.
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
