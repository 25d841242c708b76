"""The browser view: a recognized task and its trajectories in meshcat.

    from slipkit.viewer import export_html, view
    export_html("door.html", result, [rigid, slip])      # one page, opens from disk
    view(result, [rigid, slip], seconds=60)              # live on 127.0.0.1

``result`` is a :class:`slipkit.core.result.Result` or its dictionary
(contract §3), each trajectory an ``execute.Trajectory`` or its dictionary
(contract §4); dictionaries are checked by :mod:`slipkit.core.validation`. Modules: :mod:`~slipkit.viewer.scene` (the task:
constraint, handle, demonstration), :mod:`~slipkit.viewer.arm_view` (an arm
along its trajectory), :mod:`~slipkit.viewer.compose` (the whole scene and
its animation), :mod:`~slipkit.viewer.server` (the loopback meshcat server),
:mod:`~slipkit.viewer.export` (the static page), :mod:`~slipkit.viewer.show`
(the entry points). The viewer belongs neither to recognition nor to
planning: it reads their outputs only. Like :mod:`slipkit`, the names load on
first use: ``import slipkit.viewer`` loads neither numpy nor meshcat.
"""

from typing import TYPE_CHECKING

from slipkit.core.lazy import lazy_attributes

_EXPORTS = {
    "ViewerError": "slipkit.viewer.exceptions",
    "export_html": "slipkit.viewer.show",
    "view": "slipkit.viewer.show",
}

__all__ = ["ViewerError", "export_html", "view"]

if TYPE_CHECKING:  # what editors and type checkers follow; at run time __getattr__ loads them
    from slipkit.viewer.exceptions import ViewerError
    from slipkit.viewer.show import export_html, view

__getattr__, __dir__ = lazy_attributes(__name__, _EXPORTS)
