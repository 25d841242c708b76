"""Exceptions of the recognize package (rooted in :class:`slipkit.core.errors.SlipkitError`)."""

from slipkit.core.errors import SlipkitError


class RecognizeError(SlipkitError):
    """A recording, tong geometry or recognition setting is unusable.

    ``file``, ``row`` (1-based data row; the header is row 0) and ``key`` (the
    column, JSON key or setting) say where, when known.
    """
