"""The lesson page: a demonstration explained step by step beside the robot.

    from slipkit.viewer.lesson import write_lesson
    write_lesson("lesson.html", result, [rigid, slip], recognition=recognition,
                 recording=recording, grip=dataclasses.asdict(GripSettings()))

One self-contained page (``slipkit lesson``, ``slipkit demo --lesson``):
the meshcat scene driven by one time slider; the evidence over time (the
paper's Fig. 4: residuals per model with their error levels, the
friction-to-grip ratio and its histogram with the three models' curves);
the decision in steps; and rigid against slip, with a mu slider and a
grip-force slider whose verdict is computed in the page by the formulas of
``execute/grip.py``. Modules: :mod:`~.build` (the data and the page),
:mod:`~.scene_tracks` (the scene and its motion on one clock),
:mod:`~.evidence`, :mod:`~.steps`, :mod:`~.plans`, :mod:`~.rollout`,
:mod:`~.page` (the HTML; its scripts ``plot.js``, ``grip.js``,
``lesson.js`` and ``lesson.css`` are this package's data files).
"""

from slipkit.viewer.lesson.build import lesson_data as lesson_data
from slipkit.viewer.lesson.build import write_lesson as write_lesson
from slipkit.viewer.lesson.rollout import read_rollout as read_rollout
