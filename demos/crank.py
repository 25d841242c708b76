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
row), with a firmer grip. One base serves both plans: each is planned from the
placement search's first three base placements, and the comparison shares the
one whose slower plan keeps the demonstrated pace best (within 5 %, then the
larger joint-limit margin; the line under the table says what the others came
to). The recommendation is the comparison's own rule: the pace first (the
time-scale row); within 5 % of it, the demonstrated interaction (slip). With
flat pads slip spares the hand only 2 alpha of its 360 deg turn, so the turn
does not decide the pace; the arm's winding does: the line after the table
says which decided, with the numbers. The last line plans slip alone, from
the placement best for it, to show what sharing one cost it.
"""

import numpy as np
from _common import parse, show
from scipy.spatial.transform import Rotation

import slipkit
from execute.compare import PACE_TOLERANCE
from recognize.simulation.scenario import Scenario

# Crank axis horizontal (+y, pointing away from the person), handle along it.
AXIS = (0.0, 1.0, 0.0)
TONGS = Rotation.from_matrix(np.column_stack([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])).as_quat()
CRANK = Scenario("axial", "slip", duration_s=6.0, rate_hz=100.0, hinge_axis=AXIS, center_m=(0.0, 0.5, 1.0),
                 radius_m=0.12, swing_deg=360.0, zero_direction=(0.0, 0.0, 1.0), slip_deg=360.0,
                 tong_quaternion=tuple(TONGS), grip_force_N=(3.0, 6.0))



def pace_verdict(comparison) -> str:
    """Which of the compare rule's steps decided between rigid and slip, in its numbers."""
    rigid, slip = (comparison.trajectories[s] for s in ("rigid", "slip"))
    if not (rigid.feasible and slip.feasible):
        return f"one plan is infeasible, so feasibility decided: {comparison.recommended or 'none'}"
    scales = f"from the shared placement slip takes {slip.time_scale:.2f} times the demonstrated time, rigid {rigid.time_scale:.2f}"
    slower = max(rigid.time_scale, slip.time_scale) / min(rigid.time_scale, slip.time_scale)
    if slower <= PACE_TOLERANCE:
        return f"{scales}: within 5 % of each other, so the demonstrated interaction decides: {comparison.recommended}"
    longer = "slip" if rigid.time_scale < slip.time_scale else "rigid"
    return (f"{scales}: {longer} takes {100 * (slower - 1):.0f} % longer, beyond the 5 % within which the demonstrated "
            f"interaction (slip) would decide, so the pace decides: {comparison.recommended}")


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
print(pace_verdict(comparison))
alone = slipkit.plan(result, slipkit.load_arm("panda"), "slip")
print(f"slip planned alone (its own placement): {'feasible' if alone.feasible else 'refused'}, "
      f"{alone.time_scale:.2f} times the demonstrated time, hand turns {alone.metrics.get('hand_turn_deg') or 0:.0f} deg")
