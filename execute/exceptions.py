"""Exceptions of the execute package."""

from recognize.exceptions import SlipkitError


class ExecuteError(SlipkitError):
    """A recognition result, trajectory or planning request is unusable."""
