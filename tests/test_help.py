"""`--help`: every option shows its default, and `biped --help` shows every summary whole."""

import pytest
import typer
from typer.testing import CliRunner

from biped_cli.cli.main import app

GROUP = typer.main.get_command(app)  # Typer's click group (Typer vendors click: no import)
COMMANDS = sorted(GROUP.commands)


def test_every_command_is_checked():
    assert {"learn", "execute", "detect", "gait", "config", "reproduce", "report"} <= set(COMMANDS)


@pytest.mark.parametrize("name", COMMANDS)
def test_every_option_shows_its_default(name):
    command = GROUP.commands[name]
    parent = GROUP.context_class(GROUP, info_name="biped")
    ctx = command.context_class(command, info_name=name, parent=parent)
    for param in command.get_params(ctx):
        if param.param_type_name != "option" or param.name == "help":
            continue
        opts, text = param.get_help_record(ctx)
        assert "default" in text.lower() or "[required]" in text, f"{name} {opts}: {text}"


@pytest.mark.parametrize("name", COMMANDS)
def test_help_page_renders_with_the_defaults(name):
    result = CliRunner().invoke(app, [name, "--help"], terminal_width=80)
    assert result.exit_code == 0, result.output
    assert "default" in result.output


def test_top_level_summaries_fit_without_truncation():
    result = CliRunner().invoke(app, ["--help"], terminal_width=80)
    assert result.exit_code == 0
    listed = result.output.split("Commands:")[1].strip().splitlines()
    assert [line.split()[0] for line in listed] == list(GROUP.commands)  # one line each
    for line in listed:  # each summary whole: a sentence, not cut off with an ellipsis
        assert line.endswith(".") and not line.endswith("...") and "…" not in line, line
    assert all(len(line) <= 80 for line in result.output.splitlines())
