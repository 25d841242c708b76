"""Lazy package attributes (PEP 562): names that load their module on first use.

Keeps ``import slipkit`` and ``slipkit --help`` quick: numpy, scipy and
Pinocchio load only when a name that needs them is first used. The packages
define no ``__all__``: the public names are ``dir(package)``, and tools that
walk a package (pdoc) still find every submodule.
"""

from __future__ import annotations

import importlib


def lazy_attributes(package: str, exports: dict[str, str]):
    """A module's ``__getattr__`` and ``__dir__`` for the public names in ``exports``.

    ``exports`` maps each public name to the module that defines it
    (``"execute.planner"``), or to ``"module:attribute"`` where the attribute
    has another name there.
    """

    def __getattr__(name: str):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module, _, attribute = exports[name].partition(":")
        return getattr(importlib.import_module(module), attribute or name)

    def __dir__() -> list[str]:
        return sorted(exports)

    return __getattr__, __dir__
