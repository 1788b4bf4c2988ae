"""The CLI's one-line help of each command (``apprentice --help``, from ``cli.COMMAND_MODULES``,
the one place it is written) is true: every option it names is one the command takes, and
``recognize``'s says it also reads typed texts (``--text``), which it does."""

import re

import pytest

from apprentice import cli


def _options(command: str) -> set[str]:
    parser = cli.build_parser_for([command])
    (subparsers,) = [action for action in parser._actions if action.dest == "command"]
    return {
        option
        for action in subparsers.choices[command]._actions
        for option in action.option_strings
    }


@pytest.mark.parametrize("command", sorted(cli.COMMAND_MODULES))
def test_the_options_a_commands_help_names_exist(command):
    help_text = cli.COMMAND_MODULES[command][1]
    named = set(re.findall(r"--[a-z][a-z-]*", help_text))
    assert named <= _options(command), f"{command}: {help_text!r}"


def test_recognize_says_it_understands_typed_texts():
    assert "--text" in _options("recognize")
    assert "--text" in cli.COMMAND_MODULES["recognize"][1]


def test_the_help_is_written_once():
    # No command module keeps a second copy (HELP) that could drift from the CLI's.
    for module_name, _ in cli.COMMAND_MODULES.values():
        module = cli._load(module_name)
        assert {"HELP", "NAME"}.isdisjoint(vars(module)), module_name
