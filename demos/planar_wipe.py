"""Wiping a table (planar, rigid).

The sponge stays on the table top while the hand moves it back and forth
over a patch of the plane; the grasp does not turn. Recognition finds a
planar constraint (the plane's normal and a patch of it are drawn), and the
robot follows the same path over the plane.
"""

from _common import parse, show

import slipkit
from recognize.simulation.scenario import Scenario

WIPE = Scenario("planar", "rigid", duration_s=5.0, rate_hz=100.0, normal=(0.0, 0.0, 1.0),
                origin_m=(0.0, 0.5, 0.75), patch_m=0.25, planar_path="wipe")

args = parse(__doc__)
recording = slipkit.simulate(WIPE, seed=0).to_recording()
result = slipkit.recognize(recording).result
normal = result.constraint.normal
print(f"recognized: {result.base}, interaction {result.interaction}, "
      f"normal ({normal[0]:+.2f}, {normal[1]:+.2f}, {normal[2]:+.2f})")
comparison = slipkit.compare(result, slipkit.load_arm("panda"), strategies=("rigid", "slip"))
show(args, result, comparison, recording, "table wipe: planar")
