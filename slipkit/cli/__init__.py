"""The ``slipkit`` command line: one dispatcher, one module per subcommand.

Each subcommand module exposes ``register(subparsers)``, which adds its parser
and sets ``func`` to a function ``run(args) -> int``. Modules import their
heavy dependencies (Pinocchio, meshcat, matplotlib) inside ``run`` so that
``slipkit --help`` and ``slipkit recognize`` start quickly.

Any :class:`slipkit.core.errors.SlipkitError` that reaches this level is a
user error: it is printed as one line and the exit status is 2.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from slipkit import __version__
from slipkit.cli.command_help import TeachingFormatter, commands_text
from slipkit.core.errors import SlipkitError

# Order is the order of the data flow, and of ``slipkit --help``.
SUBCOMMAND_MODULES = (
    "slipkit.cli.recognize",
    "slipkit.cli.convert",
    "slipkit.cli.evaluate",
    "slipkit.cli.simulate",
    "slipkit.cli.plan",
    "slipkit.cli.rollout",
    "slipkit.cli.view",
    "slipkit.cli.demo",
)


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line (and exit status 2),
    like every other slipkit error: the usage is for ``--help``."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="slipkit",
        usage="slipkit [-h] [--version] COMMAND ...",
        description="Recognize constraints and orientation slip in tong "
        "demonstrations, and plan robot motion that does the same.",
        formatter_class=TeachingFormatter,
    )
    parser.add_argument("--version", action="version", version=f"slipkit {__version__}")
    # The commands are listed by commands_text, one line each, rather than by argparse,
    # which wraps a long one over several lines.
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", help=argparse.SUPPRESS, prog="slipkit")
    subparsers.required = True
    for module_name in SUBCOMMAND_MODULES:
        importlib.import_module(module_name).register(subparsers)
    parser.epilog = commands_text(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    if "_ARGCOMPLETE" in os.environ:  # the shell asks for completions (register-python-argcomplete slipkit)
        import argcomplete

        argcomplete.autocomplete(parser)
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except SlipkitError as error:
        print(f"slipkit {args.command}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # output piped into `head` and closed: not an error
        sys.stdout = open(os.devnull, "w")
        return 0


if __name__ == "__main__":
    sys.exit(main())
