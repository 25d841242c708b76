"""Make the API reference from the docstrings: ``docs/api/`` (open ``docs/api/index.html``).

    .venv/bin/python docs/make_api.py [-o docs/api]

pdoc documents what a package's namespace holds; slipkit's front doors load their names
on first use, so every name of their ``__all__`` is loaded first. pdoc walks only the
submodules that ``__all__`` lists, so slipkit's are named one by one.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
from pathlib import Path

#: The packages of the reference.
PACKAGES = ("slipkit", "recognize", "execute", "robots")


def reference_modules() -> list[str]:
    """The packages and every module of slipkit (whose ``__all__`` hides them from pdoc),
    with every lazy name of a front door loaded into its namespace."""
    import slipkit

    names = [*PACKAGES, *(info.name for info in pkgutil.walk_packages(slipkit.__path__, "slipkit.")
                          if not info.name.endswith(".__main__"))]  # importing that one runs the command
    for name in names:
        module = importlib.import_module(name)
        for attribute in getattr(module, "__all__", ()):
            getattr(module, attribute)
    return names


def main() -> None:
    import pdoc

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", type=Path, default=Path(__file__).resolve().parent / "api",
                        help="folder to write (default docs/api)")
    args = parser.parse_args()
    pdoc.pdoc(*reference_modules(), output_directory=args.output)
    print(f"wrote {args.output / 'index.html'}")


if __name__ == "__main__":
    main()
