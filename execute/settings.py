"""What a plan may do: tolerances, sampling, timing, search effort, grip, environment."""

from __future__ import annotations

from dataclasses import dataclass, field

from execute.environment import EnvironmentSettings
from execute.grip import GripSettings


@dataclass(frozen=True)
class PlanSettings:
    """Settings of one plan (units in the names; defaults as the planning benchmark uses them).

    ``coordinate_range`` (start, end) replaces the demonstrated motion with a
    minimum-jerk one of ``duration`` s: rad for axial, m for prismatic, two
    (u, v) pairs in m for planar. ``world_T_base`` (a ``pin.SE3``: the arm's
    root frame in the world) places the arm by hand; None searches
    (:mod:`execute.placement`). ``environment``: check the obstacles the
    constraint implies (:mod:`execute.environment`, sized by
    ``environment_settings``).
    """

    rate_hz: float = 100.0
    coordinate_range: tuple | None = None    # replaces the demonstrated range
    duration: float | None = None            # s, with coordinate_range
    world_T_base: object | None = None       # pin.SE3; None: placement search
    position_tol: float = 2e-3               # m: the most a feasible plan may miss the constraint by
    orientation_tol_deg: float = 1.0
    # What the fine pass tracks to where the arm can (it refines knots where samples miss
    # these), a quarter of the tolerances: the rest of the budget is recognition's,
    # whose constraint lies 1-3 mm and up to 1 deg from the true one on realistic
    # demonstrations. A plan that meets the tolerances but not these is still feasible.
    tracking_position_m: float = 0.5e-3
    tracking_orientation_deg: float = 0.25
    max_time_scale: float = 10.0             # slowest allowed vs the demonstration
    start_candidates: int = 4                # grasp orientations tracked over the whole path
    knot_length_m: float = 0.015             # QP knots: one per this much tool travel,
    knot_angle_deg: float = 3.0              #   this much handle turn (rigid),
    knot_period_s: float = 0.5               #   this much time (execute.knots)
    coarse_spacing: float = 3.0              # start search: knots this many times sparser
    refinements: int = 2                     # local knot refinements before a full-rate pass
    fine_attempts: int = 3                   # starts planned in turn until one is feasible,
    start_rounds: int = 2                    #   in rounds of start_candidates grasps
    collision_resolution_rad: float = 0.05   # self-collision checked at this joint motion
    collision_avoidance: bool = True         # a path that touches is tracked again, steering round
    bounded_slip: bool = True                # slip: the hand turns as the friction cone asks where a
                                             #   still hand cannot hold (execute.slip_schedule); False:
                                             #   it keeps still everywhere (the plan before issue 16)
    grip: GripSettings = field(default_factory=GripSettings)
    environment: bool = True                 # check the environment the constraint implies
    environment_settings: EnvironmentSettings = field(default_factory=EnvironmentSettings)
    timing_margin: float = 0.03              # limits applied this far below (execute.timing)
    placement_attempts: int = 3              # searched placements: plan tries them in turn until feasible,
                                             #   compare plans every strategy from each (the best shared)
