"""Writing outputs: JSON without NaN, and every file whole or not at all.

All of slipkit's output files (results, trajectories, recordings, pictures,
pages) go through :func:`write_atomically`, so a reader sees the old file or
the whole new one, never a part, even when writing fails half-way.
"""

from __future__ import annotations

import json
import math
import os
import tempfile

from slipkit.core.errors import SlipkitError


def json_ready(value):
    """``value`` as plain JSON types: numpy arrays and scalars to lists and
    numbers, tuples to lists, every non-finite float to ``None`` (JSON null)."""
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()  # numpy array or scalar
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    return value


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_atomically(path, write, error=SlipkitError) -> None:
    """Write ``path`` whole or not at all.

    ``write(stream)`` fills a binary temporary file in the same folder, which
    then replaces ``path``; on any failure the temporary file is removed and
    ``path`` is untouched. OS errors become ``error`` (the caller's package
    exception, :class:`SlipkitError` by default) with a one-line message naming the file.
    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise error(f"{path}: cannot write: folder {folder} does not exist")
    try:
        descriptor, temporary = tempfile.mkstemp(dir=folder, prefix=".slipkit-", suffix=".part")
    except OSError as failure:
        raise error(f"{path}: cannot write: {failure.strerror or failure}") from None
    try:
        with os.fdopen(descriptor, "wb") as stream:
            write(stream)
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes it private
        os.replace(temporary, path)
    except BaseException as failure:
        os.unlink(temporary)
        if isinstance(failure, OSError):
            raise error(f"{path}: cannot write: {failure.strerror or failure}") from None
        raise


def write_text_atomically(path, text: str, error=SlipkitError) -> None:
    """:func:`write_atomically` for UTF-8 text (newlines as given)."""
    data = text.encode("utf-8")
    write_atomically(path, lambda stream: stream.write(data), error)


def write_json_atomically(path, value, error=SlipkitError, indent: int | None = 1) -> None:
    """``value`` as JSON (non-finite numbers as null), whole or not at all.

    The text is made before anything is written, so a value that cannot be
    serialised leaves no file behind.
    """
    text = json.dumps(json_ready(value), indent=indent, allow_nan=False) + "\n"
    write_text_atomically(path, text, error)
