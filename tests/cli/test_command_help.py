"""Help that teaches: ``slipkit --help`` names every command on one line, each command's
help ends with examples that parse, and ``plan``'s options come in groups."""

import argparse
import shlex
import sys
import types

import pytest

from slipkit import cli
from slipkit.cli import build_parser
from slipkit.cli.command_help import GROUP_TITLES, add_command


def _commands(parser):
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return action.choices, {a.dest: a.help for a in action._choices_actions}


def test_slipkit_help_names_every_command_on_one_line():
    parser = build_parser()
    text = parser.format_help()
    commands, helps = _commands(parser)
    assert len(commands) >= 8
    for name in commands:
        lines = [line for line in text.splitlines() if line.split()[:1] == [name]]
        assert len(lines) == 1, (name, lines)
        assert lines[0].split(None, 1)[1] == helps[name]


def test_a_new_command_appears_by_itself(monkeypatch):
    module = types.ModuleType("slipkit_test_extra_command")

    def register(subparsers):
        add_command(subparsers, "tidy", help="put the kitchen back in order", description="Tidy.",
                    examples=[("slipkit tidy", "tidy up")]).set_defaults(func=lambda args: 0)

    module.register = register
    monkeypatch.setitem(sys.modules, module.__name__, module)
    monkeypatch.setattr(cli, "SUBCOMMAND_MODULES", (*cli.SUBCOMMAND_MODULES, module.__name__))
    assert "  tidy       put the kitchen back in order" in build_parser().format_help().splitlines()


def _examples(subparser):
    epilog = subparser.epilog or ""
    assert epilog.startswith("examples:"), f"{subparser.prog}: no examples at the end of its help"
    lines = epilog.splitlines()[1:]
    return [line.strip() for line in lines[0::2]], [line.strip() for line in lines[1::2]]


@pytest.mark.parametrize("name", list(_commands(build_parser())[0]))
def test_every_command_ends_with_examples_that_parse(name):
    subparser = _commands(build_parser())[0][name]
    commands, explanations = _examples(subparser)
    assert 2 <= len(commands) <= 3 and len(explanations) == len(commands) and all(explanations)
    text = subparser.format_help()
    for command, explanation in zip(commands, explanations):
        assert f"  {command}\n      {explanation}" in text   # one line each, not run together
        words = shlex.split(command)
        assert words[0] == "slipkit"
        # Each example is a command line slipkit accepts (parse only; no file is read).
        args = build_parser().parse_args(words[1:])
        assert args.command == words[1]


@pytest.mark.parametrize("name", ["plan", "compare"])
def test_plan_options_come_in_groups_in_order(name):
    subparser = _commands(build_parser())[0][name]
    groups = [g for g in subparser._action_groups if g.title in GROUP_TITLES.values()]
    assert [g.title for g in groups] == [t for t in GROUP_TITLES.values() if t in [g.title for g in groups]]
    assert len(groups) == 6
    grouped = {a.dest for g in groups for a in g._group_actions}
    options = {a.dest for a in subparser._actions if a.option_strings and a.dest != "help"}
    assert options == grouped                                 # no option left in the flat list
    by_flag = {s: g.title.split()[0] for g in groups for a in g._group_actions for s in a.option_strings}
    assert by_flag["--robot"] == "arm" and by_flag["--max-acceleration"] == "limits"
    assert by_flag["--mu"] == "grip" and by_flag["-o"] == "output" and by_flag["--leaf-height"] == "environment"
    if name == "plan":
        task = next(g for g in groups if g.title.startswith("task"))
        assert task._group_actions[0].dest == "strategy"      # first, not last
    output = next(a for a in subparser._actions if "-o" in a.option_strings)
    assert output.metavar == "FILE"                           # not TRAJ.json: CSV and ROS too
    assert len(subparser.format_usage().splitlines()) == 1
