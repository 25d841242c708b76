"""slipkit: from a tong demonstration to robot motion that does the same.

The library in one script (every name loads on first use)::

    import slipkit

    recording = slipkit.read_recording("door.csv")          # contract §1 CSV
    result = slipkit.recognize(recording).result             # a slipkit.core.result.Result
    arm = slipkit.load_arm("panda")
    slip = slipkit.plan(result, arm, "slip")                 # a slipkit.Trajectory
    slip.write("door.slip.json")                             # contract §4 JSON
    slipkit.export_html("door.html", result, [slip])

- :func:`read_recording` (a :class:`Recording`), :func:`recognize` (tuned by
  :class:`Settings`), :func:`simulate` (a :class:`Scenario`) come from the
  ``recognize`` package; :class:`Result` is the typed recognition result of
  :mod:`slipkit.core.result`; :func:`load_arm` and :func:`load_urdf_arm` from
  ``robots``; :func:`plan` (tuned by :class:`PlanSettings`, sped up by a
  :class:`PlannerCache`), :func:`compare` (a :class:`Comparison`) and
  :class:`Trajectory` (its :class:`Failure` list) from ``execute``; :func:`rollout`
  (a plan tried in MuJoCo, ``slipkit[physics]``) from ``execute.physics``; :func:`view`
  and :func:`export_html` from :mod:`slipkit.viewer`.
- :mod:`slipkit.core` is what every layer shares; :mod:`slipkit.cli` is the
  ``slipkit`` command.
- Every error slipkit raises on purpose is a :class:`SlipkitError`.
"""

from typing import TYPE_CHECKING

from slipkit.core.lazy import lazy_attributes

__version__ = "0.1.0"

# Each public name and the module that defines it. Nothing is imported until a name is used, so
# `import slipkit` and `slipkit --help` load neither numpy nor Pinocchio.
_EXPORTS = {
    "SlipkitError": "slipkit.core.errors",
    "Result": "slipkit.core.result",
    "Recording": "recognize.readers.recording",
    "read_recording": "recognize.readers.recording",
    "Settings": "recognize.settings",
    "recognize": "recognize.recognizer",
    "Scenario": "recognize.simulation.scenario",
    "simulate": "recognize.simulation.simulate",
    "load_arm": "robots.arms",
    "load_urdf_arm": "robots.arms",
    "PlanSettings": "execute.settings",
    "PlannerCache": "execute.planner_cache",
    "plan": "execute.planner",
    "Trajectory": "execute.trajectory",
    "Failure": "execute.trajectory",
    "Comparison": "execute.compare",
    "compare": "execute.compare",
    "view": "slipkit.viewer.show",
    "export_html": "slipkit.viewer.show",
    "rollout": "execute.physics.trial",
}

__all__ = [
    "__version__", "SlipkitError", "Result", "Recording", "read_recording", "Settings", "recognize", "Scenario",
    "simulate", "load_arm", "load_urdf_arm", "PlanSettings", "PlannerCache", "plan", "Trajectory", "Failure",
    "Comparison", "compare", "rollout", "view", "export_html",
]

if TYPE_CHECKING:  # what editors and type checkers follow; at run time __getattr__ loads them
    from execute.compare import Comparison, compare
    from execute.physics.trial import rollout
    from execute.planner import plan
    from execute.planner_cache import PlannerCache
    from execute.settings import PlanSettings
    from execute.trajectory import Failure, Trajectory
    from recognize.readers.recording import Recording, read_recording
    from recognize.recognizer import recognize
    from recognize.settings import Settings
    from recognize.simulation.scenario import Scenario
    from recognize.simulation.simulate import simulate
    from robots.arms import load_arm, load_urdf_arm
    from slipkit.core.errors import SlipkitError
    from slipkit.core.result import Result
    from slipkit.viewer.show import export_html, view

__getattr__, __dir__ = lazy_attributes(__name__, _EXPORTS)
