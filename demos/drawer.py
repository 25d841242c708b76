"""A drawer pulled 30 cm with a firm grasp (prismatic, rigid).

The handle slides 30 cm along a straight rail and the hand holds it firmly:
nothing turns, so recognition finds a prismatic constraint with a rigid
grasp, and the two robot strategies barely differ: the hand keeps its
orientation either way, and slipping buys nothing here.
"""

import numpy as np
from _common import parse, show

import slipkit
from recognize.simulation.scenario import Scenario

DRAWER = Scenario("prismatic", "rigid", duration_s=4.0, rate_hz=100.0, direction=(0.0, -1.0, 0.0),
                  travel_m=0.3, origin_m=(0.0, 0.55, 0.75))

args = parse(__doc__)
recording = slipkit.simulate(DRAWER, seed=0).to_recording()
result = slipkit.recognize(recording).result
travel = np.ptp(result.demonstration.coordinate)
print(f"recognized: {result.base}, interaction {result.interaction}, travel {travel * 100:.1f} cm")
comparison = slipkit.compare(result, slipkit.load_arm("panda"), strategies=("rigid", "slip"))
show(args, result, comparison, recording, "drawer: rigid")
