"""Robot arms for slipkit: reduced Pinocchio models with a tool frame and slip axis.

Import :mod:`robots.arms` for :func:`~robots.arms.load_arm` (it imports
Pinocchio and example-robot-data on first use).
"""
