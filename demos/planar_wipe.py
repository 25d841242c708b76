"""Wiping a table (planar, rigid).

The sponge stays on the table top while the hand moves it back and forth
over a patch of the plane; the grasp does not turn. Recognition finds a
planar constraint (the plane's normal and a patch of it are drawn), and the
robot follows the same path over the plane.
"""

from _run import main

from recognize.simulate import Scenario

WIPE = Scenario("planar", "rigid", duration_s=5.0, rate_hz=100.0, normal=(0.0, 0.0, 1.0),
                origin_m=(0.0, 0.5, 0.75), patch_m=0.25, planar_path="wipe")

if __name__ == "__main__":
    main(__doc__, "table wipe: planar", scenario=WIPE)
