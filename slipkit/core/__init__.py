"""The shared core of slipkit: what every layer stands on.

It imports nothing else of the project (import-linter checks this in CI):

- :mod:`slipkit.core.errors` the root exception :class:`SlipkitError`;
- :mod:`slipkit.core.vocabulary` bases, interactions, strategies, recording
  columns, the default tong geometry, the paper's kinetic friction;
- :mod:`slipkit.core.rotations` vectorised rotation helpers;
- :mod:`slipkit.core.files` JSON conversion and atomic file writing;
- :mod:`slipkit.core.validation` the one validation of result and trajectory
  dictionaries;
- :mod:`slipkit.core.profiles` the minimum-jerk profile.
"""
