"""Which example-robot-data models are arms: the names an unknown ``--robot`` is answered with.

example-robot-data holds quadrupeds, humanoids, hands and pendulums beside its arms;
a student who mistypes an arm's name wants the arms. :data:`OTHER_ARMS` are the
single fixed-base arms beyond the tuned ones (:data:`robots.arms.ARM_NAMES`) whose
joints are all 1-DoF, so that slipkit plans for them with a generic tool frame
(``tests/robots/test_catalogue.py`` loads each). Not listed: ``ur3``, which the
loaders map to the UR5's model, and the arms with continuous joints (kinova,
bravo7, tiago, so100), which slipkit does not plan for.
"""

from __future__ import annotations

#: example-robot-data arms slipkit plans for with a generic tool frame (no tuned data).
OTHER_ARMS = ("ur3_limited", "ur3_gripper", "ur5_gripper", "ur5_limited", "ur10", "ur10_limited", "z1", "talos_arm",
              "panda_collision")

#: The command that lists every example-robot-data model.
ALL_MODELS_COMMAND = "python -m example_robot_data --help"


def unknown_robot_message(name: str, tuned) -> str:
    """One line for a robot name example-robot-data does not know: the arms, and how to see the rest."""
    return (f"unknown robot '{name}': the arms are {', '.join(tuned)} (tuned) and {', '.join(OTHER_ARMS)}; "
            f"every example-robot-data model: {ALL_MODELS_COMMAND}")
