"""The static page: meshcat's self-contained HTML export, written whole or not at all."""

from __future__ import annotations

import html
import os
import tempfile

from execute.exceptions import ExecuteError


def static_page(vis, title: str) -> str:
    """The scene of ``vis`` as one HTML page that opens from disk with no server."""
    page = vis.static_html()
    # meshcat titles every page "MeshCat"; say what this one shows.
    return page.replace("<title>MeshCat</title>", f"<title>{html.escape(title)}</title>", 1)


def write_text_atomically(path: str, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder."""
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ExecuteError(f"{path}: folder {folder} does not exist")
    try:
        descriptor, temporary = tempfile.mkstemp(dir=folder, prefix=".slipkit-", suffix=".tmp")
    except OSError as error:
        raise ExecuteError(f"{path}: cannot write: {error.strerror}") from None
    try:
        with os.fdopen(descriptor, "w", encoding="utf-8") as stream:
            stream.write(text)
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes it private
        os.replace(temporary, path)
    except BaseException as error:
        os.unlink(temporary)
        if isinstance(error, OSError):
            raise ExecuteError(f"{path}: cannot write: {error.strerror}") from None
        raise


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
