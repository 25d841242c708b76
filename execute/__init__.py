"""Execution: from a recognition result to a robot joint trajectory.

    from execute import PlannerCache, plan
    trajectory = plan(result, arm, "slip")          # arm: robots.load_arm("panda")
    trajectory.write("door.slip.json")

Modules, in the order of the data flow:

- :mod:`execute.task` the tool path and handle turn a result asks for;
- :mod:`execute.placement` where the arm stands;
- :mod:`execute.strategies` rigid, slip, free: what the hand's orientation does;
- :mod:`execute.start_search` the start configuration, chosen for the whole path;
- :mod:`execute.ik_qp` one differential-IK QP per knot, its terms and limits in
  :mod:`execute.qp`; :mod:`execute.knots` where;
- :mod:`execute.fine_pass` the joint path at every sample from one start;
- :mod:`execute.planner` the plan (``plan``); its checks in :mod:`execute.checks`,
  its metrics in :mod:`execute.metrics`;
- :mod:`execute.self_collision`, :mod:`execute.diagnose` collisions and why a plan fails;
- :mod:`execute.grip` grip-force profiles; :mod:`execute.trajectory` the output;
- :mod:`execute.compare` strategies side by side from one placement;
- :mod:`execute.planner_cache` what planning for one arm reuses (one per thread).

Names load on first use: importing the package alone loads neither numpy nor Pinocchio.
"""

from slipkit.core.lazy import lazy_attributes

_EXPORTS = {
    "ExecuteError": "execute.exceptions",
    "PlanSettings": "execute.settings",
    "GripSettings": "execute.grip",
    "PlannerCache": "execute.planner_cache",
    "plan": "execute.planner",
    "Comparison": "execute.compare",
    "Trajectory": "execute.trajectory",
    "Failure": "execute.trajectory",
}


__getattr__, __dir__ = lazy_attributes(__name__, _EXPORTS)
