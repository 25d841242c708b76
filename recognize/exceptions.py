"""Exceptions of slipkit.

Every error slipkit raises on purpose derives from :class:`SlipkitError`; each
package has one exception type of its own. The command line turns any of them
into one line on stderr and exit status 2, so messages must name the file, row
or key at fault and read well on their own.
"""


class SlipkitError(Exception):
    """Base class of every error raised by slipkit on purpose."""


class RecognizeError(SlipkitError):
    """A recording, tong geometry or recognition setting is unusable."""
