"""The README's commands work as written.

Every ``awdcli`` command of the README's shell blocks names an existing command and options it
has; the fast ones (``validate``, ``list``, ``show``) are run from the repository root; the run
directories that ``compare`` and ``report`` read are the ones ``run`` writes (its ``--out``, or
the default folder ``runs/<study name>`` of a shipped study); every file an example reads exists.
"""

import glob
import re
import shlex
from pathlib import Path

import pytest
import typer.main
import yaml
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.cli.run import default_out

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
TREE = typer.main.get_command(app)

#: Commands quick enough to run here (no simulation, no fit, no figure).
FAST = {"validate", "list", "show"}


def _shell_commands() -> list[list[str]]:
    out = []
    for lang, body in re.findall(r"```(\w*)\n(.*?)```", README, re.S):
        if lang not in ("bash", "sh", "console"):
            continue
        text = body.replace("\\\n", " ")
        for line in text.splitlines():
            for part in line.split("&&"):
                words = shlex.split(part.split(">")[0], comments=True)
                if words and words[0] == "awdcli":
                    out.append(words[1:])
    return out


COMMANDS = _shell_commands()


def _resolve(words):
    """(click command, its path, the remaining words) of ``awdcli WORDS``."""
    cmd, path, rest = TREE, [], list(words)
    while rest and rest[0] in getattr(cmd, "commands", {}):
        cmd = cmd.commands[rest[0]]
        path.append(rest.pop(0))
    return cmd, path, rest


def _option(words, name):
    return words[words.index(name) + 1] if name in words else None


def test_readme_has_commands_of_every_kind():
    assert {c[0] for c in COMMANDS} >= {"run", "validate", "list", "show", "compare", "report", "rig"}


@pytest.mark.parametrize("words", COMMANDS, ids=[" ".join(c)[:60] for c in COMMANDS])
def test_command_and_options_exist(words):
    cmd, path, rest = _resolve(words)
    assert path, f"awdcli {' '.join(words)}: no such command"
    assert not getattr(cmd, "commands", None), f"awdcli {' '.join(words)}: a group, not a command"
    known = {o for p in cmd.params for o in (*p.opts, *p.secondary_opts)}
    for w in rest:
        if w.startswith("--"):
            assert w in known, f"awdcli {' '.join(path)} has no option {w}"


def _inputs(words):
    """The input files an example reads: its arguments and --base/--fluid/--device values that
    look like repository paths (outputs and library names excluded)."""
    cmd, path, rest = _resolve(words)
    skip_next = False
    for i, w in enumerate(rest):
        if skip_next:
            skip_next = False
            continue
        if w.startswith("-"):
            skip_next = w in ("--out", "-o", "--scheduler", "--metric", "--reference", "--group-by",
                              "--format", "--temperature-law", "--profile", "--device", "--fluid",
                              "--temperature", "--drive-torque-limit", "--vehicle", "--axle",
                              "--soil", "--load", "--slip", "--slip-angle", "--base", "--jobs",
                              "--executor")
            continue
        if "/" in w and not w.startswith("runs/") and path[0] != "show":
            yield w


@pytest.mark.parametrize("words", COMMANDS, ids=[" ".join(c)[:60] for c in COMMANDS])
def test_files_read_by_the_examples_exist(words):
    for pattern in _inputs(words):
        assert glob.glob(str(ROOT / pattern)), f"README example reads {pattern}, which does not exist"


#: Fast commands that read no output of an earlier README command (runs/...).
FAST_COMMANDS = [c for c in COMMANDS if c[0] in FAST and not any(w.startswith("runs/") for w in c)]


@pytest.mark.parametrize("words", FAST_COMMANDS, ids=[" ".join(c)[:60] for c in FAST_COMMANDS])
def test_fast_commands_run(words, monkeypatch):
    monkeypatch.chdir(ROOT)
    args = []
    for w in words:
        args += sorted(glob.glob(w)) if "*" in w else [w]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, f"awdcli {' '.join(words)}:\n{result.output}"
    assert result.stdout.strip()


def _study_name(path: Path) -> str:
    return str(yaml.safe_load(path.read_text(encoding="utf-8"))["name"])


def test_run_directories_read_are_the_ones_run_writes():
    written = {str(default_out(_study_name(p))) for p in ROOT.glob("studies/**/*.yaml")}
    for words in COMMANDS:
        if words[0] == "run":
            out = _option(words, "--out") or _option(words, "-o")
            written.add(out or str(default_out(_study_name(ROOT / words[1]))))
    for words in COMMANDS:
        if words[0] in ("compare", "report"):
            for w in words[1:]:
                if w.startswith("runs/") and w != _option(words, "--out"):
                    assert w in written, f"awdcli {words[0]} reads {w}, which no run writes " \
                                         f"(run writes {sorted(written)})"


def test_default_run_directory_is_the_study_name():
    assert str(default_out("layouts-traction")) == "runs/layouts-traction"
    assert str(default_out("my study/1")) == "runs/my-study-1"
    assert str(default_out("..")) == "runs/study"
    assert "runs/<study name>" in README
