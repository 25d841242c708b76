"""Reading inputs: only regular files, and no more bytes than a stated bound.

A FIFO given as a recording would block the reader for ever, and a link to
``/dev/zero`` or ``/dev/urandom`` would fill memory; both are refused in one
line before anything is read. The file is opened without blocking (a FIFO's
open waits for a writer otherwise) and its type is asked of the open file, so
that what is checked is what is read.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Callable

from slipkit.core.errors import SlipkitError

ErrorType = Callable[..., Exception]

#: Largest data file read whole (recordings, results, trajectories): an hour at 1 kHz
#: of a recording's 26 columns is about 0.6 GB.
MAX_DATA_BYTES = 1 << 30

#: Largest small settings file (tong geometry, labels of a corpus).
MAX_SMALL_BYTES = 64 << 20


def _size(count: int) -> str:
    return f"{count / (1 << 30):g} GiB" if count >= 1 << 30 else f"{count / (1 << 20):g} MiB"


def kind_of(mode: int) -> str:
    """What a file of ``st_mode`` ``mode`` is, in words."""
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "a regular file" if stat.S_ISREG(mode) else "a special file"


def check_regular_file(path: str, what: str, error: ErrorType = SlipkitError) -> None:
    """A one-line ``error`` unless ``path`` is (a link to) a regular file; reads nothing."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise error(f"{path}: no such {what} file", file=path) from None
    except OSError as failure:
        raise error(f"{path}: cannot read {what} file: {failure.strerror or failure}", file=path) from None
    if not stat.S_ISREG(mode):
        raise error(f"{path}: is {kind_of(mode)}, not a {what} file", file=path)


def read_bytes(path: str, what: str, error: ErrorType = SlipkitError, max_bytes: int = MAX_DATA_BYTES,
               name: str | None = None) -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes``; a one-line ``error``
    naming the file (as ``name``, default ``path``) for anything else: missing, unreadable,
    not a regular file, too big."""
    if not path.strip():  # Path("") is the current folder
        raise error(f"empty path: name a {what} file", file=path)
    shown = path if name is None else name
    try:
        return _read_regular(path, what, error, max_bytes)
    except SlipkitError as failure:
        if shown == path:
            raise
        raise error(str(failure).replace(path, shown, 1), file=shown) from None


def _read_regular(path: str, what: str, error: ErrorType, max_bytes: int) -> bytes:
    try:
        descriptor = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise error(f"{path}: no such {what} file", file=path) from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a {what} file", file=path) from None
    except (OSError, ValueError) as failure:
        reason = getattr(failure, "strerror", None) or str(failure)
        raise error(f"{path}: cannot read {what} file: {reason}", file=path) from None
    status = os.fstat(descriptor)
    if not stat.S_ISREG(status.st_mode):
        os.close(descriptor)
        raise error(f"{path}: is {kind_of(status.st_mode)}, not a {what} file", file=path)
    with os.fdopen(descriptor, "rb") as stream:
        if status.st_size > max_bytes:
            raise error(f"{path}: {status.st_size} bytes, more than a {what} file may hold ({_size(max_bytes)})",
                        file=path)
        try:
            data = stream.read(max_bytes + 1)
        except OSError as failure:
            raise error(f"{path}: cannot read {what} file: {failure.strerror or failure}", file=path) from None
    if len(data) > max_bytes:  # it grew while being read
        raise error(f"{path}: more than a {what} file may hold ({_size(max_bytes)})", file=path)
    return data


def read_text(path: str, what: str, error: ErrorType = SlipkitError, max_bytes: int = MAX_DATA_BYTES,
              name: str | None = None) -> str:
    """:func:`read_bytes` decoded as UTF-8 (a leading byte-order mark dropped)."""
    raw = read_bytes(path, what, error, max_bytes, name)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as failure:
        shown = path if name is None else name
        raise error(f"{shown}: not UTF-8 text (bad byte at offset {failure.start})", file=shown) from None
    return text[1:] if text.startswith("\ufeff") else text
