"""``awdcli run STUDY``: run a study (matrix of cases) and write its tables and figures."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer

from awdcli.cli.contract import check_max_cases, handle_errors, output_folder, print_json
from awdcli.errors import InputError
from awdcli.study.matrix import MAX_CASES

HELP = (
    "Run a study: every case of its matrix, with metrics, ratings and figures.\n\n"
    "Cases run in parallel processes (--jobs, default: the number of cores) or on a Dask "
    "cluster (--executor dask --scheduler ADDRESS). Results are cached in OUT by the "
    "content hash of each case's resolved inputs: running again only computes changed or "
    "missing cases (--force recomputes all); an interrupted run resumes where it stopped. "
    "The first run of an installation compiles the numerical kernels once (about 1.5 minutes on 2 cores, "
    "shown on stderr); progress shows each running case in simulated seconds.\n\n"
    "Writes into OUT (default runs/<study name>): OUT/summary.csv and .parquet, OUT/ratings.csv, "
    "OUT/cases/<id>/timeseries.parquet, OUT/figures/ and OUT/study.resolved.yaml. A study "
    "with a sample block also writes OUT/uncertainty.csv, go.csv, robustness.csv and "
    "sensitivity.csv (docs/uncertainty.md). Exit code "
    "0 when every case succeeded, 1 when some failed (each recorded with its reason), 2 for "
    "invalid input.\n\n"
    "Example: awdcli run studies/quickstart.yaml --out runs/quickstart --jobs 2"
)


def default_out(study_name: str) -> Path:
    """The run directory of a study without ``--out``: ``runs/<study name>``, the study's
    ``name`` made a safe folder name as case ids are (``layouts-traction``)."""
    from awdcli.study.spec import study_folder_name

    return Path("runs") / study_folder_name(study_name)


def _records(df) -> list[dict]:
    out = []
    for rec in df.to_dict(orient="records"):
        out.append({k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in rec.items()})
    return out


def register(app: typer.Typer) -> None:
    @app.command("run", help=HELP)
    @handle_errors
    def run(
        study: Path = typer.Argument(..., help="Study file, or a case file for one case (YAML or TOML)."),
        out: Optional[Path] = typer.Option(None, "--out", "-o", help="Run directory [default: runs/<study name>]."),
        jobs: Optional[int] = typer.Option(None, "--jobs", "-j", help="Parallel worker processes [default: cores]."),
        executor: str = typer.Option("local", "--executor", help="local (processes) or dask."),
        scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Dask scheduler address (with --executor dask)."),
        worker_timeout: float = typer.Option(60.0, "--worker-timeout", help="With --executor dask: time without any worker before the waiting cases fail (exit 1) [s]."),
        force: bool = typer.Option(False, "--force", help="Recompute every case, ignoring the cache."),
        fmt: str = typer.Option("text", "--format", help="text, or json (the summary on stdout)."),
        output_format: Optional[str] = typer.Option(None, "--timeseries-format", help="parquet or csv (default: the study's output.format)."),
        runner: str = typer.Option("awdcli.manoeuvres.simulate:run_case", "--runner", help="Case runner as module:function (default: the simulator)."),
        no_figures: bool = typer.Option(False, "--no-figures", help="Skip the figures."),
        quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress display."),
        max_cases: int = typer.Option(MAX_CASES, "--max-cases", help="Largest study matrix accepted (cases before exclusions)."),
    ) -> None:
        from awdcli.sample.plan import prepare_file, write_plan
        from awdcli.study.engine import run_study
        from awdcli.study.executors import make_executor
        from awdcli.study.runner import load_runner

        if fmt not in ("text", "json"):
            raise InputError(f"must be text or json, got {fmt!r}", "<command line>", "--format")
        if output_format not in (None, "parquet", "csv"):
            raise InputError(f"must be parquet or csv, got {output_format!r}", "<command line>", "--timeseries-format")
        if jobs is not None and jobs < 1:
            raise InputError(f"must be >= 1, got {jobs}", "<command line>", "--jobs")
        if executor != "dask" and scheduler:
            raise InputError("--scheduler needs --executor dask", "<command line>", "--scheduler")
        check_max_cases(max_cases)
        load_runner(runner)  # fail early on a bad --runner
        prepared, plan = prepare_file(study, runner=runner, output_format=output_format,
                                      max_cases=max_cases)
        out_dir = output_folder(out or default_out(prepared.spec.name))
        ex = make_executor(executor, jobs, scheduler, worker_timeout)
        if plan is not None:
            write_plan(prepared, plan, out_dir)
        res = run_study(prepared, out_dir, ex, force=force, progress=not quiet, figures=not no_figures)
        if plan is not None:
            from awdcli.sample.outputs import evaluate

            sampled = evaluate(res.out, figures=not no_figures)
            res.figures += sampled.figures
            for msg in sampled.errors:
                typer.echo(f"warning: {msg}", err=True)
        counts = {"cases": len(res.summary), "ok": int((res.summary["status"] == "ok").sum()),
                  "failed": res.failed, "computed": res.computed, "cached": res.cached}
        if fmt == "json":
            print_json({"study": prepared.spec.name, "out": str(res.out), "counts": counts,
                        "summary": _records(res.summary),
                        "figures": [str(p) for p in res.figures]})
        else:
            typer.echo(
                f"{prepared.spec.name}: {counts['ok']}/{counts['cases']} cases ok, {counts['failed']} failed "
                f"({counts['computed']} computed, {counts['cached']} cached) -> {res.out}", err=True)
        raise typer.Exit(code=res.exit_code)
