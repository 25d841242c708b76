"""Exceptions of the robots package."""

from recognize.exceptions import SlipkitError


class RobotsError(SlipkitError):
    """An arm is unknown or its model cannot be loaded."""
