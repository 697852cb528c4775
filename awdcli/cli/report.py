"""``awdcli report RUN_DIR``: re-render ratings and figures from stored results."""

from __future__ import annotations

from pathlib import Path

import typer

from awdcli.cli.contract import handle_errors, print_json
from awdcli.errors import InputError

HELP = (
    "Re-render the ratings and figures of a run from its stored results.\n\n"
    "Writes RUN_DIR/ratings.csv and RUN_DIR/figures/ again from the stored summary and time "
    "histories, without simulating; for a sampled study also its uncertainty, go, "
    "robustness and sensitivity tables and charts (for example after deleting figures, or to apply a newer "
    "awdcli's charts).\n\n"
    "Example: awdcli report runs/quickstart"
)


def register(app: typer.Typer) -> None:
    @app.command("report", help=HELP)
    @handle_errors
    def report(
        run_dir: Path = typer.Argument(..., help="Run directory written by awdcli run."),
        fmt: str = typer.Option("text", "--format", help="text or json."),
    ) -> None:
        from awdcli.sample.outputs import evaluate, is_sampled
        from awdcli.study.report import rerender

        if fmt not in ("text", "json"):
            raise InputError(f"must be text or json, got {fmt!r}", "<command line>", "--format")
        rep = rerender(run_dir)
        if is_sampled(run_dir):
            sampled = evaluate(run_dir)
            rep.figures += sampled.figures
            rep.errors += sampled.errors
        for msg in rep.errors:
            typer.echo(f"warning: {msg}", err=True)
        if fmt == "json":
            print_json({"run": str(run_dir), "figures": [str(p) for p in rep.figures],
                        "warnings": rep.errors})
        else:
            for p in rep.figures:
                typer.echo(str(p))
