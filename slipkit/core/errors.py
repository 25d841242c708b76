"""The root of every error slipkit raises on purpose.

Each package has one exception type of its own, derived from
:class:`SlipkitError` (``recognize.RecognizeError``, ``robots.RobotsError``,
``execute.ExecuteError``, ``slipkit.viewer.ViewerError``). An error carries
what it is about (``file``, ``row``, ``key``, ``joint``) as attributes, and its
message is one line that names them and reads well on its own: the command
line prints it as ``slipkit COMMAND: error: MESSAGE`` and exits with status 2.
"""

from __future__ import annotations


class SlipkitError(Exception):
    """Base class of every error raised by slipkit on purpose.

    Attributes (``None`` where they do not apply):
        file: the file at fault (path as given).
        row: the 1-based data row of a CSV (the header is row 0).
        key: the JSON key, column, setting or command-line option at fault.
        joint: the robot joint at fault.
    """

    def __init__(self, message: str, *, file: str | None = None, row: int | None = None,
                 key: str | None = None, joint: str | None = None):
        super().__init__(message)
        self.file, self.row, self.key, self.joint = file, row, key, joint


class ValidationError(SlipkitError):
    """A result or trajectory dictionary breaks the contract (``key`` names where)."""
