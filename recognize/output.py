"""Writing results: JSON without NaN, and files written whole or not at all."""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

from recognize.exceptions import RecognizeError


def json_ready(value):
    """``value`` with every non-finite float replaced by ``None`` (JSON null)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    return value


def write_atomically(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder,
    so a reader sees the old file or the whole new one, never a part."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".part")
        try:
            with os.fdopen(handle, "wb") as stream:
                stream.write(data)
            os.replace(temporary, path)
        except BaseException:
            os.unlink(temporary)
            raise
    except OSError as error:
        raise RecognizeError(f"{path}: cannot write: {error.strerror or error}") from None


def write_json_atomically(path: Path, value) -> None:
    write_atomically(path, (json.dumps(json_ready(value), indent=1, allow_nan=False) + "\n").encode())
