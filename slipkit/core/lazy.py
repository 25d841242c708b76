"""Lazy package attributes (PEP 562): names that load their module on first use.

Keeps ``import slipkit`` and ``slipkit --help`` quick: numpy, scipy and
Pinocchio load only when a name that needs them is first used. A package
using it also lists its names in ``__all__`` and imports them under
``typing.TYPE_CHECKING``, so that editors and type checkers follow the public
API while nothing is imported at run time; tools that walk a package (pdoc)
still find every submodule.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable
from typing import Any


def lazy_attributes(package: str, exports: dict[str, str]) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A module's ``__getattr__`` and ``__dir__`` for the public names in ``exports``.

    ``exports`` maps each public name to the module that defines it under that
    name (``"plan": "execute.planner"``).
    """

    def __getattr__(name: str) -> Any:
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(exports[name]), name)
        # Kept in the package, so that the next use, and tools that read the package's
        # namespace (pdoc, docs/make_api.py), find it without this hook.
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(exports)

    return __getattr__, __dir__
