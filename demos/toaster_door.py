"""Toaster-oven door, opened with orientation slip (axial, slip).

The door is hinged at the bottom; the person pulls its handle down 80 deg
while the hand turns only about 15 deg: the handle rolls 65 deg between the
tong pads. Recognition finds the hinge (axial) and the slip about the handle;
the robot then opens the door twice: with a rigid grasp its hand must turn
the full 80 deg with the door, with a slipping grasp it hardly turns at all.
"""

from _run import main

from recognize.simulate import toaster_door_slip

if __name__ == "__main__":
    main(__doc__, "toaster-oven door: rigid vs slip", scenario=toaster_door_slip())
