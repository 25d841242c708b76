"""A drawer pulled open (prismatic, rigid).

The handle slides 30 cm along a straight rail and the hand holds it firmly:
nothing turns, so recognition finds a prismatic constraint with a rigid
grasp, and the two robot strategies barely differ: the hand keeps its
orientation either way, and slipping buys nothing here.
"""

from _run import main

from recognize.simulate import Scenario

DRAWER = Scenario("prismatic", "rigid", duration_s=4.0, rate_hz=100.0, direction=(0.0, -1.0, 0.0),
                  travel_m=0.3, origin_m=(0.0, 0.55, 0.75))

if __name__ == "__main__":
    main(__doc__, "drawer: rigid", scenario=DRAWER)
