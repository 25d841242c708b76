"""Exceptions of the robots package (rooted in :class:`slipkit.core.errors.SlipkitError`)."""

from slipkit.core.errors import SlipkitError


class RobotsError(SlipkitError):
    """An arm is unknown or its model cannot be loaded (``key``: the arm's name)."""
