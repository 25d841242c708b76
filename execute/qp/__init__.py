"""The differential-IK QP's parts, one per file: cost terms and limits.

Cost terms (each adds to ``H`` and ``f`` of ``1/2 dq^T H dq + f^T dq``):

- :class:`~execute.qp.tool_position.ToolPosition` the tool point onto its target;
- :class:`~execute.qp.rigid_rotation.RigidRotation` the tool rotation onto its target (rigid);
- :class:`~execute.qp.slip_axis_alignment.SlipAxisAlignment` the tool's slip axis onto the
  world slip axis, rotation about it kept light (slip);
- :class:`~execute.qp.wrist_still.WristStill` the wrist kept still, lightly (free);
- :class:`~execute.qp.posture.Posture` the joints towards a posture, lightly;
- :class:`~execute.qp.damping.Damping` the step kept small (Levenberg-Marquardt);
- :class:`~execute.qp.limit_barrier.LimitBarrier` joints pushed away from nearby limits.

Limits (each gives bounds ``low <= dq <= high``):

- :class:`~execute.qp.configuration_limit.ConfigurationLimit` the joint position limits;
- :class:`~execute.qp.step_limit.StepLimit` the joint velocity limits at the slowest timing allowed.

:class:`execute.ik_qp.DiffIK` assembles them into one daqp model. The task
terms share the tool Jacobian ``J`` (6, n, LOCAL_WORLD_ALIGNED: linear rows
first) and weigh each row by 1 / tolerance^2, so that 2 mm and 1 deg cost alike.
"""
