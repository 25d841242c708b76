"""The words every part of slipkit shares, defined once.

The constraint catalogue is ``BASES`` x ``INTERACTIONS`` (contract §3); a
plan's strategy is one of ``STRATEGIES`` (contract §4). Recording columns
are contract §1, the default tong geometry is contract §2's example.
"""

from __future__ import annotations

#: Base articulations: a hinge (the grasp point on a circle), a rail (a line), a plane.
BASES = ("axial", "prismatic", "planar")

#: Interactions between tongs and handle: no slip, slip about one world-fixed axis,
#: ball-joint (free) orientation.
INTERACTIONS = ("rigid", "slip", "free")

#: The nine constraint models, ``"base/interaction"``.
MODEL_KEYS = tuple(f"{base}/{interaction}" for base in BASES for interaction in INTERACTIONS)

#: How a robot holds the handle: turn the hand with it, keep the hand's
#: orientation about the slip axis and let it turn in the fingers, or either.
STRATEGIES = ("rigid", "slip", "free")

#: The paper's expected kinetic friction coefficient of the tong pads on a handle
#: (mu_k bar, §IV-B); also the grip-force default when a result measured none.
MU_K_MEAN = 0.58

# -- recording columns (contract §1) -----------------------------------------
TIME_COLUMN = "t"
POSITION_COLUMNS = ("x", "y", "z")
QUATERNION_COLUMNS = ("qx", "qy", "qz", "qw")
POSE_COLUMNS = POSITION_COLUMNS + QUATERNION_COLUMNS
PAD_COLUMNS = tuple(f"{side}_{name}" for side in ("left", "right")
                    for name in ("fx", "fy", "fz", "mx", "my", "mz"))
FORCE_COLUMNS = ("fx", "fy", "fz")
MOMENT_COLUMNS = ("mx", "my", "mz")
NET_WRENCH_COLUMNS = FORCE_COLUMNS + MOMENT_COLUMNS
KNOWN_COLUMNS = (TIME_COLUMN,) + POSE_COLUMNS + PAD_COLUMNS + NET_WRENCH_COLUMNS

#: The built-in tong geometry (contract §2's example, JSON form): grasp point
#: 0.20 m along the tong x axis, pads 0.025 m either side of it in y, the right
#: sensor turned 180 degrees about x so that both grip axes point along tong +y.
DEFAULT_TONGS_JSON = {
    "grasp_point": [0.20, 0.0, 0.0],
    "left": {"position": [0.20, 0.025, 0.0], "quaternion": [0.0, 0.0, 0.0, 1.0],
             "grip_axis": [0.0, 1.0, 0.0], "friction_axis": [1.0, 0.0, 0.0]},
    "right": {"position": [0.20, -0.025, 0.0], "quaternion": [1.0, 0.0, 0.0, 0.0],
              "grip_axis": [0.0, -1.0, 0.0], "friction_axis": [1.0, 0.0, 0.0]},
}
