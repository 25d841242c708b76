"""The static page: meshcat's self-contained HTML export, written whole or not at all."""

from __future__ import annotations

import html

from slipkit.core.files import write_text_atomically
from slipkit.viewer.exceptions import ViewerError


def static_page(vis, title: str) -> str:
    """The scene of ``vis`` as one HTML page that opens from disk with no server."""
    page = vis.static_html()
    # meshcat titles every page "MeshCat"; say what this one shows.
    return page.replace("<title>MeshCat</title>", f"<title>{html.escape(title)}</title>", 1)


def write_page(path: str, text: str) -> None:
    """Write the page ``text`` to ``path`` whole or not at all."""
    write_text_atomically(path, text, ViewerError)
