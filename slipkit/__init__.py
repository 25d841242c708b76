"""slipkit: from a tong demonstration to robot motion that does the same.

The library in one script (every name loads on first use)::

    import slipkit

    recording = slipkit.read_recording("door.csv")          # contract §1 CSV
    result = slipkit.recognize(recording).result             # contract §3 dict
    arm = slipkit.load_arm("panda")
    slip = slipkit.plan(result, arm, "slip")                 # a slipkit.Trajectory
    slip.write("door.slip.json")                             # contract §4 JSON
    slipkit.export_html("door.html", result, [slip.to_dict()])

- :func:`read_recording`, :func:`recognize`, :func:`simulate` come from the
  ``recognize`` package; :func:`load_arm` and :func:`load_urdf_arm` from ``robots``; :func:`plan`,
  :func:`compare` and :class:`Trajectory` from ``execute``; :func:`view` and
  :func:`export_html` from :mod:`slipkit.viewer`.
- :mod:`slipkit.core` is what every layer shares; :mod:`slipkit.cli` is the
  ``slipkit`` command.
- Every error slipkit raises on purpose is a :class:`SlipkitError`.
"""

from slipkit.core.lazy import lazy_attributes

__version__ = "0.1.0"

_EXPORTS = {
    "SlipkitError": "slipkit.core.errors",
    "read_recording": "recognize.readers.recording",
    "recognize": "recognize.recognizer",
    "simulate": "recognize.simulation.simulate",
    "load_arm": "robots.arms",
    "load_urdf_arm": "robots.arms",
    "plan": "execute.planner",
    "PlanOptions": "execute.options",
    "Workspace": "execute.workspace",
    "Trajectory": "execute.trajectory",
    "view": "slipkit.viewer.show",
    "export_html": "slipkit.viewer.show",
    "compare": "execute.compare:compare_strategies",
}


__getattr__, __dir__ = lazy_attributes(__name__, _EXPORTS)
