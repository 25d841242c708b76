"""A real recording: a kitchen cabinet door opened by a person (axial, rigid).

``data/kitchen-M2U00389.csv`` is a camera-tracked marker stuck on the door
front (from the TUM articulation data set, BSD licence, see
``data/LICENSE-tum-articulation.txt``; converted by the project). The marker
is rigid on the door, so the "grasp" turns with it: recognition should find a
hinge with a rigid interaction, despite the tracker's single-frame glitches.
There are no pad forces, so no friction evidence. The robot then opens the
same door with a rigid and with a slipping grasp.
"""

import os

from _common import DATA, parse, show

import slipkit

args = parse(__doc__)
# The tong geometry comes from the sidecar kitchen-M2U00389.tongs.json (the marker is the grasp point).
recording = slipkit.read_recording(os.path.join(DATA, "kitchen-M2U00389.csv"))
result = slipkit.recognize(recording).result
print(f"recognized: {result.base}, interaction {result.interaction}, "
      f"door radius {result.constraint.radius * 100:.0f} cm; evidence missing: "
      f"{', '.join(result.evidence['missing'])}")
comparison = slipkit.compare(result, slipkit.load_arm("panda"), strategies=("rigid", "slip"))
show(args, result, comparison, recording, "real kitchen door (TUM): rigid vs slip")
