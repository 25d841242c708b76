"""What every command's ``--help`` shows beyond argparse's list: examples at the end,
the commands of ``slipkit --help`` one line each.

A command module makes its parser with :func:`add_command` (its examples as
``(command line, what it does)`` pairs) and may put its options into argument
groups named for what they are for (:data:`GROUP_TITLES`). ``slipkit --help``
lists the registered commands from the subparsers themselves
(:func:`commands_text`), so a new command appears there by itself.
"""

from __future__ import annotations

import argparse

#: Option groups, in the order ``--help`` shows them: what each group's options are about.
GROUP_TITLES = {
    "task": "task (what to do: strategy, range, timing)",
    "arm": "arm (which robot, its tool, where it stands)",
    "limits": "limits (instead of the arm's documented ones)",
    "environment": "environment (the door, drawer, cabinet or surface around the handle)",
    "grip": "grip (the force the gripper needs)",
    "output": "output (what is written where)",
}


class TeachingFormatter(argparse.HelpFormatter):
    """argparse's formatter, except that a text whose first line ends with ``:`` and
    whose other lines are indented (the examples, the command list) keeps its lines:
    argparse would run them together into one paragraph."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        first, *rest = text.splitlines()
        if first.endswith(":") and rest and all(not line or line.startswith("  ") for line in rest):
            return "\n".join(indent + line for line in text.splitlines())
        return super()._fill_text(text, width, indent)


def examples_text(examples) -> str:
    """``examples:`` and each ``(command line, what it does)`` pair on two lines."""
    lines = ["examples:"]
    for command, what in examples:
        lines += [f"  {command}", f"      {what}"]
    return "\n".join(lines)


def add_command(subparsers, name: str, *, help: str, description: str, examples, usage: str | None = None):
    """A subcommand's parser: ``help`` is its line in ``slipkit --help``, ``examples``
    two or three ``(command line, what it does)`` pairs shown at the end of its own."""
    return subparsers.add_parser(name, help=help, description=description, usage=usage,
                                 epilog=examples_text(examples), formatter_class=TeachingFormatter)


def option_groups(parser: argparse.ArgumentParser, names) -> argparse.Namespace:
    """Argument groups of ``parser`` for ``names`` (keys of :data:`GROUP_TITLES`), made in
    that table's order so that ``--help`` shows them so whatever order options are added in."""
    return argparse.Namespace(**{name: parser.add_argument_group(title) for name, title in GROUP_TITLES.items()
                                 if name in names})


def commands_text(subparsers) -> str:
    """The registered commands, one line each: name and its ``help``."""
    # The subparsers action keeps one pseudo-action per command, with its help, in order.
    commands = [(action.dest, action.help or "") for action in subparsers._choices_actions]
    width = max(len(name) for name, _ in commands)
    lines = ["commands (slipkit COMMAND --help: its options and examples):"]
    lines += [f"  {name:<{width}}  {what}" for name, what in commands]
    return "\n".join(lines)
