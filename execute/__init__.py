"""Execution: from a recognition result to a robot joint trajectory, and its views.

- :mod:`execute.task` the tool path and handle turn a result asks for;
- :mod:`execute.placement` where the arm stands;
- :mod:`execute.ik_qp`, :mod:`execute.planner` the QP planner (``plan``);
- :mod:`execute.grip` grip-force profiles; :mod:`execute.trajectory` the output;
- :mod:`execute.compare` strategies side by side; :mod:`execute.cli_plan` the commands.

Heavy dependencies (Pinocchio) load only when these modules are imported.
"""
