"""The ``awdcli`` root command.

Each command lives in its own module under :mod:`awdcli.cli` with a ``register(app)``
function; :data:`COMMAND_MODULES` lists them in the order ``--help`` shows them.
"""

from __future__ import annotations

import importlib
import os
import sys
import warnings
from typing import Optional

import typer
from typer.core import TyperGroup

from awdcli import __version__
from awdcli.cli.command_class import AwdContext, apply_command_class, check_finite

COMMAND_MODULES: list[str] = [
    "run",
    "compare",
    "report",
    "validate",
    "catalogue",
    "fit_rheology",
    "rig",
    "fit_soil",
    "tyre",
    "tune",
]

class OneLineErrorGroup(TyperGroup):
    """Root group whose usage errors follow the error contract: one line, exit code 2."""

    context_class = AwdContext

    def parse_args(self, ctx, args):
        rest = super().parse_args(ctx, args)
        check_finite(self, ctx)
        return rest

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except typer.Abort:
            print("error: aborted", file=sys.stderr)
            sys.exit(1)
        except Exception as exc:
            if not hasattr(exc, "format_message") or not hasattr(exc, "exit_code"):
                raise
            if type(exc).__name__ == "NoArgsIsHelpError":
                # a group called without its command: the help screen, as click does (exit 2)
                print(exc.format_message(), file=sys.stderr)
                sys.exit(exc.exit_code)
            ctx = getattr(exc, "ctx", None)
            where = f"{ctx.command_path}: " if ctx is not None else ""
            message = " ".join(str(exc.format_message()).split())
            print(f"error: {where}{message}", file=sys.stderr)
            sys.exit(exc.exit_code)
        sys.exit(rv if isinstance(rv, int) else 0)


app = typer.Typer(
    cls=OneLineErrorGroup,
    name="awdcli",
    help=(
        "Declarative study runner for all-wheel-drive off-road vehicles on deformable soil.\n\n"
        "Example: awdcli run studies/quickstart.yaml --out runs/quickstart"
    ),
    no_args_is_help=True,
    add_completion=False,
    # help texts are plain text: units like [m] and examples like ramp:100:10 are shown as
    # written (rich markup would read them as style tags and emoji codes); the root's mode
    # applies to every command and sub-group
    rich_markup_mode=None,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"awdcli {__version__}")
        raise typer.Exit()


@app.callback()
def root(
    ctx: typer.Context,
    version: Optional[bool] = typer.Option(
        None, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
    debug: bool = typer.Option(False, "--debug", help="Show full tracebacks of internal errors."),
) -> None:
    """awdcli: AWD off-road vehicle studies on soft soil."""
    ctx.obj = {"debug": debug}
    if not debug:
        quiet_library_warnings()


#: Warnings asked for by the user (``-W``, ``PYTHONWARNINGS``) when awdcli started.
_USER_WARNINGS = bool(sys.warnoptions or os.environ.get("PYTHONWARNINGS"))


def quiet_library_warnings() -> None:
    """Keep warnings of the libraries (numba, numpy, pandas: deprecations, future changes) off
    stderr, in this process and in the worker processes it starts; awdcli reports its own
    messages directly. ``--debug`` and an explicit ``PYTHONWARNINGS`` or ``-W`` keep them."""
    if _USER_WARNINGS:
        return
    warnings.simplefilter("ignore")
    os.environ["PYTHONWARNINGS"] = "ignore"  # inherited by spawned workers


for _name in COMMAND_MODULES:
    importlib.import_module(f"awdcli.cli.{_name}").register(app)
apply_command_class(app)


def main() -> None:
    """Console-script entry point (progress and results survive a closed output pipe)."""
    from awdcli.cli.streams import pipe_safe_stdio

    try:
        with pipe_safe_stdio():
            app(prog_name="awdcli")
    except SystemExit:
        raise
    except KeyboardInterrupt:  # pragma: no cover - interactive
        print("error: interrupted", file=sys.stderr)
        raise SystemExit(130)
