"""Exceptions of the viewer (rooted in :class:`slipkit.core.errors.SlipkitError`)."""

from slipkit.core.errors import SlipkitError


class ViewerError(SlipkitError):
    """A scene cannot be built, written or served (``file``, ``key`` say where)."""
