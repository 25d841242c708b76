"""A crank turned a full circle (axial, slip): slip bounded by the friction cone.

The person holds the crank's handle loosely: it turns in the hand while the
hand goes round once, keeping its orientation; holding it rigidly, they would
have to turn the hand a whole revolution, which no human wrist does. The robot
plans both. A handle turning between two flat pads passes a pull only within
atan(mu) of the finger travel (the pads' friction goes into the turn), and the
pull on a crank's handle turns a full circle about it: a hand kept still loses
the grasp (`slipkit rollout`). So the slip plan's hand turns about the handle
only as far as keeps the pull inside the cone, 360 deg less 2 alpha (alpha =
0.8 atan(mu)), and the handle turns the 2 alpha in the fingers (the line
printed before the table; physics keeps the grasp). Rigid turns the hand the
whole revolution with the crank, the arm winding round for it (the joint-path
row), with a firmer grip. Both are planned from one base placement, and the
table says what each costs there; the recommendation below it is the
comparison's own (the pace first: the time-scale row). The last line plans
slip alone, from the placement best for it, to show what the shared one cost it.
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
slip = comparison.trajectories["slip"]
if slip.metrics.get("slip"):
    bounded = slip.metrics["slip"]
    print(f"slip: {'feasible' if slip.feasible else 'refused'}; the hand turns {bounded['hand_turn_deg']:.0f} deg "
          f"about the handle, the handle {bounded['slip_in_fingers_deg']:.0f} deg in the fingers "
          f"(alpha {bounded['cone_half_width_deg'] or 0:.1f} deg)")
show(args, result, comparison, recording, "crank, a full turn: rigid vs slip", recognition)
alone = slipkit.plan(result, slipkit.load_arm("panda"), "slip")
print(f"slip planned alone (its own placement): {'feasible' if alone.feasible else 'refused'}, "
      f"{alone.time_scale:.2f} times the demonstrated time, hand turns {alone.metrics.get('hand_turn_deg') or 0:.0f} deg")
