"""Every command's ``--help`` shows its texts as written: units, defaults, examples, option names.

The help of each command in the command tree (whoever registers it) is rendered at 80
columns and compared with the texts in the source: every paragraph of the command's help and
every option's help must appear in the output word for word (line breaks aside), so a unit
such as ``[m]``, a default such as ``runs/<study name>`` or an example such as
``ramp:100:10,hold:590`` cannot be lost to markup, and no option name or example is broken.
"""

import re

import pytest
import typer.main
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.cli.command_class import AwdCommand, AwdGroup

ROOT = typer.main.get_command(app)


def _walk(cmd, path):
    yield path, cmd
    for name, sub in sorted(getattr(cmd, "commands", {}).items()):
        yield from _walk(sub, [*path, name])


COMMANDS = list(_walk(ROOT, []))
IDS = [" ".join(p) or "awdcli" for p, _ in COMMANDS]


def _flat(text: str) -> str:
    return " ".join(text.split())


def _help(path):
    result = CliRunner().invoke(app, [*path, "--help"], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    return result.stdout


def _source_paragraphs(text: str):
    return [_flat(p) for p in (text or "").split("\n\n") if p.strip() and p.strip() != "\b"]


@pytest.mark.parametrize("path,cmd", COMMANDS, ids=IDS)
def test_help_shows_every_text_of_the_source(path, cmd):
    out = _help(path)
    flat = _flat(out)
    for par in _source_paragraphs(cmd.help):
        assert par in flat, f"help paragraph lost or changed:\n{par}\n---\n{out}"
    for param in cmd.params:
        if param.help:
            assert _flat(param.help) in flat, f"help of {param.opts} lost:\n{param.help}\n---\n{out}"


@pytest.mark.parametrize("path,cmd", COMMANDS, ids=IDS)
def test_help_fits_80_columns_with_whole_option_names(path, cmd):
    out = _help(path)
    for line in out.splitlines():
        assert len(line) <= 80, f"line wider than 80 columns: {line!r}"
    words = set(out.split())
    for param in cmd.params:
        for opt in param.opts + param.secondary_opts:
            if opt.startswith("-"):
                assert any(w.strip(",") == opt for w in words), f"option {opt} not shown whole"
    # no option name or example broken at a hyphen across lines
    assert not re.search(r"[A-Za-z]-\n", out), out


def test_units_defaults_and_examples_named_in_issue_are_shown():
    sweep = _flat(_help(["tyre", "sweep"]))
    for unit in ("Free tyre radius [m]", "Contact width [m]", "Inflation pressure [bar]",
                 "Slip angles [deg]", "Reference speed [m/s]", "Vertical wheel load [N]"):
        assert unit in sweep
    rig = _flat(_help(["rig"]))
    assert "Integration step [s]" in rig
    assert "--profile ramp:100:10,hold:590 --drive-torque-limit 500" in rig
    assert "Run directory [default: runs/<study name>]" in _flat(_help(["run"]))


@pytest.mark.parametrize("path,cmd", COMMANDS, ids=IDS)
def test_every_number_option_names_its_unit(path, cmd):
    ctx = cmd.make_context(" ".join(path) or "awdcli", ["--help"], resilient_parsing=True)
    for param in cmd.params:
        record = param.get_help_record(ctx)
        if record and "<float>" in record[0]:
            assert re.search(r"\[[^\]]+\]", param.help or ""), \
                f"{param.opts} is a number without a unit in its help (write [unit], or [-])"


@pytest.mark.parametrize("path,cmd", COMMANDS, ids=IDS)
def test_every_command_uses_the_awdcli_classes(path, cmd):
    """Commands added later get the plain help and the finite-number check too."""
    assert isinstance(cmd, (AwdCommand, AwdGroup)) or not path, type(cmd)
