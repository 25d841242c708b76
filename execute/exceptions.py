"""Exceptions of the execute package (rooted in :class:`slipkit.core.errors.SlipkitError`)."""

from slipkit.core.errors import SlipkitError


class ExecuteError(SlipkitError):
    """A recognition result, trajectory or planning request is unusable.

    ``file`` and ``key`` (the result key or option) say where, ``joint`` which
    joint, when known.
    """
