"""``awdcli compare RUN_DIR...``: merge the summaries of runs into one rated table and chart."""

from __future__ import annotations

import math
from pathlib import Path
from typing import List, Optional

import typer

from awdcli.cli.contract import handle_errors, output_folder, print_json
from awdcli.errors import InputError

HELP = (
    "Merge the summaries of several runs and rate one metric against a reference case.\n\n"
    "The reference is a case id (RUN:CASE when the id is in several runs) or COLUMN=VALUE "
    "(then one reference per group). Prints the rated table (text or --format json) and, "
    "with --out, writes OUT/compare_<metric>.csv and a bar chart OUT/compare_<metric>.png.\n\n"
    "Example: awdcli compare runs/layouts runs/vc-fluids --metric max_drawbar_pull_N "
    "--reference layout=O-L-O --group-by soil --out runs/compare"
)


def register(app: typer.Typer) -> None:
    @app.command("compare", help=HELP)
    @handle_errors
    def compare(
        run_dirs: List[Path] = typer.Argument(..., help="Run directories written by awdcli run."),
        metric: str = typer.Option(..., "--metric", "-m", help="Metric column to rate (e.g. max_drawbar_pull_N)."),
        reference: str = typer.Option(..., "--reference", "-r", help="Reference case id, RUN:CASE or COLUMN=VALUE."),
        group_by: Optional[List[str]] = typer.Option(None, "--group-by", "-g", help="Columns defining the groups (repeatable)."),
        out: Optional[Path] = typer.Option(None, "--out", "-o", help="Folder for the table and chart."),
        fmt: str = typer.Option("text", "--format", help="text or json."),
    ) -> None:
        from awdcli.outputs import write_table
        from awdcli.study.figures import _safe
        from awdcli.study.report import compare_chart, compare_runs

        if fmt not in ("text", "json"):
            raise InputError(f"must be text or json, got {fmt!r}", "<command line>", "--format")
        if out is not None:
            output_folder(out)
        groups = list(group_by or [])
        table = compare_runs(run_dirs, metric, reference, groups)
        files = []
        if out is not None:
            stem = f"compare_{_safe(metric)}"
            files.append(str(write_table(table, out / f"{stem}.csv")))
            files.append(str(compare_chart(table, metric, groups, out / f"{stem}.png", reference)))
        if fmt == "json":
            rows = [{k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in r.items()}
                    for r in table.to_dict(orient="records")]
            print_json({"metric": metric, "reference": reference, "rows": rows, "files": files})
        else:
            cols = [*groups, "run", "case_id", "value", "rating_pct"]
            typer.echo(table[cols].to_string(index=False, float_format=lambda v: f"{v:.4g}"))
            for f in files:
                typer.echo(f"wrote {f}", err=True)
