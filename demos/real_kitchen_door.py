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

from _run import DATA, main

if __name__ == "__main__":
    main(__doc__, "real kitchen door (TUM): rigid vs slip",
         recording_path=os.path.join(DATA, "kitchen-M2U00389.csv"))
