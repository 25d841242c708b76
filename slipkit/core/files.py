"""Writing outputs: JSON without NaN, and every file whole or not at all.

All of slipkit's output files (results, trajectories, recordings, pictures,
pages) go through :func:`write_atomically`, so a reader sees the old file or
the whole new one, never a part, even when writing fails half-way.

The temporary file is ``.slipkit-PID-XXXX.part`` beside the target. It is
removed when the write fails, on Ctrl-C, and on SIGTERM or SIGHUP during the
write; one left by a writer that was killed outright (SIGKILL, power loss) is
removed by the next write into that folder, once no process of that PID runs.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import signal
import stat
import threading
from collections.abc import Callable, Iterable, Iterator
from types import FrameType
from typing import Any, BinaryIO, Union

from slipkit.core.errors import SlipkitError

#: A file path as the writers take it.
StrPath = Union[str, "os.PathLike[str]"]
#: The exception a writer raises (the caller's package's, rooted in SlipkitError).
ErrorType = Callable[[str], Exception]

#: The temporary files of :func:`write_atomically`: ``.slipkit-PID-XXXX.part``.
PART_PREFIX = ".slipkit-"
PART_SUFFIX = ".part"
_PART_NAME = re.compile(re.escape(PART_PREFIX) + r"(\d+)-[A-Za-z0-9_]+" + re.escape(PART_SUFFIX))

#: Signals that end a writer and after which its temporary file is removed.
_ENDING_SIGNALS = tuple(getattr(signal, name) for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name))


def json_ready(value: Any) -> Any:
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


def _process_runs(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True  # someone else's, or not a PID we can ask about: leave its file alone
    return True


def remove_stale_parts(folder: str) -> list[str]:
    """Remove the temporary files in ``folder`` that a killed writer left:
    named as :func:`write_atomically` names them, owned by this user, and whose
    writer PID no longer runs. Returns the paths removed."""
    removed: list[str] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        if not entry.name.startswith(PART_PREFIX):  # cheap: most folders hold none
            continue
        match = _PART_NAME.fullmatch(entry.name)
        if match is None or _process_runs(int(match.group(1))):
            continue
        try:
            if not entry.is_file(follow_symlinks=False) or entry.stat(follow_symlinks=False).st_uid != os.geteuid():
                continue
            os.unlink(entry.path)
        except OSError:
            continue  # gone already, or not ours to remove
        removed.append(entry.path)
    return removed


def _target(path: str, error: ErrorType) -> str:
    """The file to replace: ``path``, or the file a symbolic link at ``path``
    points to; an error for anything that exists and is not a regular file."""
    if not path or not path.strip():
        raise error("cannot write: empty path")
    target = os.path.realpath(path) if os.path.islink(path) else path
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        return target
    except OSError as failure:
        raise error(f"{path}: cannot write: {failure.strerror or failure}") from None
    if stat.S_ISDIR(mode):
        raise error(f"{path}: cannot write: is a folder")
    if not stat.S_ISREG(mode):
        kind = "device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else \
            "FIFO" if stat.S_ISFIFO(mode) else "socket" if stat.S_ISSOCK(mode) else "special file"
        raise error(f"{path}: cannot write: is a {kind}, not a regular file (refusing to replace it)")
    return target


def check_output_path(path: str, error: ErrorType = SlipkitError) -> None:
    """Raise ``error`` unless ``path`` can be written: its folder exists and it is
    new, a regular file, or a link to one (for checks before long work)."""
    target = _target(path, error)
    folder = os.path.dirname(os.path.abspath(target))
    if not os.path.isdir(folder):
        raise error(f"{path}: cannot write: no folder {folder}")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise error(f"{path}: cannot write: the folder {folder} is not writable")


class _Ended(BaseException):
    """A signal ended the write (raised from the handler, so that cleanup runs)."""


@contextlib.contextmanager
def _signals_end_the_write() -> Iterator[None]:
    """While writing, SIGTERM and SIGHUP raise (so the temporary file is removed)
    and then end the process as they would have; handlers a program set itself
    are left in place. Only the main thread can set handlers."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous: dict[int, Any] = {}

    def end(signum: int, frame: FrameType | None) -> None:
        raise _Ended(signum)

    for signum in _ENDING_SIGNALS:
        if signal.getsignal(signum) is signal.SIG_DFL:
            previous[signum] = signal.signal(signum, end)
    try:
        yield
    except _Ended as ended:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        previous.clear()
        os.kill(os.getpid(), ended.args[0])  # the default action, now that the part is gone
        raise SystemExit(128 + ended.args[0]) from None
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def _checked_path(path: StrPath, error: ErrorType) -> tuple[str, str]:
    """``(path, target)``: ``path`` as text and the file it replaces (see :func:`_target`),
    whose folder exists."""
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise error(f"cannot write: expected a file path, got {type(path).__name__}")
    path = os.fsdecode(os.fspath(path))
    target = _target(path, error)
    folder = os.path.dirname(os.path.abspath(target))
    if not os.path.isdir(folder):
        raise error(f"{path}: cannot write: folder {folder} does not exist")
    return path, target


def _write_part(path: str, target: str, write: Callable[[BinaryIO], object], error: ErrorType) -> str:
    """A temporary file beside ``target`` filled by ``write(stream)``; removed on failure."""
    import tempfile  # (here: a batch that prints its answers never writes, nor pays for the import)

    folder = os.path.dirname(os.path.abspath(target))
    remove_stale_parts(folder)
    try:
        descriptor, temporary = tempfile.mkstemp(dir=folder, prefix=f"{PART_PREFIX}{os.getpid()}-",
                                                 suffix=PART_SUFFIX)
    except OSError as failure:
        raise error(f"{path}: cannot write: {failure.strerror or failure}") from None
    try:
        with os.fdopen(descriptor, "wb") as stream:
            write(stream)
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes it private
    except BaseException as failure:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        if isinstance(failure, OSError):
            raise error(f"{path}: cannot write: {failure.strerror or failure}") from None
        raise
    return temporary


def write_atomically(path: StrPath, write: Callable[[BinaryIO], object], error: ErrorType = SlipkitError) -> None:
    """Write ``path`` whole or not at all.

    ``write(stream)`` fills a binary temporary file in the same folder, which
    then replaces ``path``; on any failure the temporary file is removed and
    ``path`` is untouched. A symbolic link is written through (its target is
    replaced, the link stays); a device, FIFO, socket or folder at ``path`` is
    refused. OS errors become ``error`` (the caller's package exception,
    :class:`SlipkitError` by default) with a one-line message naming the file.
    """
    write_together([(path, write)], error)


def write_together(files: Iterable[tuple[StrPath, Callable[[BinaryIO], object] | bytes | None]],
                   error: ErrorType = SlipkitError) -> None:
    """Write several files that belong together, all or none, as far as a file system allows.

    ``files`` is pairs ``(path, write)``: ``write(stream)`` as for :func:`write_atomically`,
    the file's bytes, or None: that file is removed (it must not outlive the others). Every path is checked
    and every temporary file written before the first one replaces its target, so a
    failure in any of them leaves every target as it was; what remains is the instant
    between the replacements.
    """
    checked = [(*_checked_path(path, error), _bytes_writer(write) if isinstance(write, bytes) else write)
               for path, write in files]
    with _signals_end_the_write():
        parts = []
        try:
            for path, target, write in checked:
                parts.append(None if write is None else _write_part(path, target, write, error))
            for (path, target, _), temporary in zip(checked, parts):
                try:
                    if temporary is None:  # the path itself: a link goes, not what it points to
                        with contextlib.suppress(FileNotFoundError):
                            os.unlink(path)
                    else:
                        os.replace(temporary, target)
                except OSError as failure:
                    raise error(f"{path}: cannot write: {failure.strerror or failure}") from None
        finally:
            for temporary in parts:
                if temporary is not None:
                    with contextlib.suppress(FileNotFoundError):
                        os.unlink(temporary)


def _bytes_writer(data: bytes) -> Callable[[BinaryIO], object]:
    return lambda stream: stream.write(data)


def write_text_atomically(path: StrPath, text: str, error: ErrorType = SlipkitError) -> None:
    """:func:`write_atomically` for UTF-8 text (newlines as given)."""
    write_atomically(path, _bytes_writer(text.encode("utf-8")), error)


def check_output_option(flag: str, path: str | None, error: ErrorType = SlipkitError) -> None:
    """:func:`check_output_path` for the command-line option ``flag`` (None: not given),
    before any work: ``-o ''`` is an error, not "no output"."""
    if path is None:
        return
    if not path.strip():
        raise error(f"{flag}: empty path")
    check_output_path(path, error)


def check_output_folder(flag: str, path: str, error: ErrorType = SlipkitError) -> None:
    """Before any work: ``path`` can hold new files (a folder, made now if missing)."""
    if not path.strip():
        raise error(f"{flag}: empty path")
    if os.path.lexists(path) and not os.path.isdir(path):
        raise error(f"{flag} {path}: is not a folder")
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as failure:
        raise error(f"{flag} {path}: cannot create folder: {failure.strerror or failure}") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise error(f"{flag} {path}: cannot write: the folder is not writable")


def check_new_folder(flag: str, path: str | None, error: ErrorType = SlipkitError) -> None:
    """Before any work: ``path`` (None: not given) is free for a new folder (a ROS 2 bag)
    in a writable folder; anything there, a dangling link included, is refused."""
    if path is None:
        return
    if not path.strip():
        raise error(f"{flag}: empty path")
    if os.path.lexists(path):
        raise error(f"{flag} {path}: exists already (it names a new folder)")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise error(f"{flag} {path}: no folder {parent}")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise error(f"{flag} {path}: cannot write: the folder {parent} is not writable")


def write_json_atomically(path: StrPath, value: Any, error: ErrorType = SlipkitError, indent: int | None = 1) -> None:
    """``value`` as JSON (non-finite numbers as null), whole or not at all.

    The text is made before anything is written, so a value that cannot be
    serialised leaves no file behind.
    """
    text = json.dumps(json_ready(value), indent=indent, allow_nan=False) + "\n"
    write_text_atomically(path, text, error)
