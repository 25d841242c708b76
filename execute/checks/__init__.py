"""The checks a plan must pass, one class per cause of failure.

Each check's ``failures(candidate)`` judges a :class:`~execute.problem.Candidate`
(the plan from one start) and returns the :class:`~execute.trajectory.Failure`
s it finds, first sample first; empty when it passes:

- :class:`~execute.checks.constraint.ConstraintCheck` the tool on the path and the strategy's
  orientation, within the tolerances (the cause said by :mod:`execute.diagnose`);
- :class:`~execute.checks.timing.TimingCheck` the path within the slowest timing allowed;
- :class:`~execute.checks.joint_limits.JointLimitCheck` the timed trajectory within the joint
  position, velocity, acceleration (and jerk) limits;
- :class:`~execute.checks.self_collision.SelfCollisionCheck` the arm clear of itself;
- :class:`~execute.checks.environment.EnvironmentClearanceCheck` the arm clear of the obstacles;
- :class:`~execute.checks.grip.GripCheck` a grip force that holds the handle, within the rating;
- :class:`~execute.checks.pull_cone.PullConeCheck` (slip) the pull within ``atan(mu)`` of the finger
  travel wherever the handle turns in the hand (:mod:`execute.pull_cone`);
- :class:`~execute.checks.slip_hand.SlipHandCheck` (slip) the hand follows its slip schedule about the slip axis
  (still, or bounded by the cone), and the handle does turn in the fingers.

The last check, against the result's own constraint, is
:mod:`execute.constraint_check`.
"""
