"""The ``awdcli`` root command.

Each command lives in its own module under :mod:`awdcli.cli` with a ``register(app)``
function; :data:`COMMAND_MODULES` lists them in the order ``--help`` shows them.
"""

from __future__ import annotations

import importlib
import sys
from typing import Optional

import typer
from typer.core import TyperGroup

from awdcli import __version__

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


for _name in COMMAND_MODULES:
    importlib.import_module(f"awdcli.cli.{_name}").register(app)


def main() -> None:
    """Console-script entry point."""
    try:
        app(prog_name="awdcli")
    except SystemExit:
        raise
    except KeyboardInterrupt:  # pragma: no cover - interactive
        print("error: interrupted", file=sys.stderr)
        raise SystemExit(130)
