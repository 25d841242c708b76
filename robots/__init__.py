"""Robot arms for slipkit: reduced Pinocchio models with a tool frame and slip axis.

    from robots import load_arm
    arm = load_arm("panda")

:func:`~robots.arms.load_arm` imports Pinocchio and example-robot-data on
first use; ``import robots`` alone loads neither.
"""

from slipkit.core.lazy import lazy_attributes

_EXPORTS = {"RobotsError": "robots.exceptions", "Arm": "robots.arms", "ARM_NAMES": "robots.arms",
            "load_arm": "robots.arms"}


__getattr__, __dir__ = lazy_attributes(__name__, _EXPORTS)
