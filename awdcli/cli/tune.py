"""``awdcli tune FILE --out DIR``: optimise a study's variables with Optuna."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer

from awdcli.cli.contract import handle_errors, print_json
from awdcli.errors import InputError

HELP = (
    "Optimise a study: search the variables of its tune: block for the best objectives "
    "within the constraints (Optuna: TPE for one objective, NSGA-II for several).\n\n"
    "FILE is a study file with a tune: block, or a tune file (kind: tune) naming its study. "
    "Every trial runs the study's cases with the trial's values through the study engine "
    "(cache, executors: --jobs, or --executor dask --scheduler ADDRESS) in "
    "DIR/trials/<digest>/. The search state is DIR/tune.sqlite3: running again resumes a "
    "killed tune without repeating finished trials, and several tune commands on one DIR "
    "share the study and its trial budget.\n\n"
    "Writes DIR/trials.csv and .parquet, DIR/pareto.csv, DIR/references.csv, "
    "DIR/figures/pareto.png and convergence.png, and DIR/best/ (the best feasible values as "
    "fluid/device files and a study file). Exit code 0 with a feasible result, 1 when no "
    "trial is feasible, 2 for invalid input.\n\n"
    "Example: awdcli tune studies/tune/vc_fluid.yaml --out runs/tune-vc-fluid --jobs 2"
)


def _clean(v):
    """A JSON value of a table cell: NaN and missing values become None."""
    import pandas as pd

    if v is None or v is pd.NA or (isinstance(v, float) and not math.isfinite(v)):
        return None
    if hasattr(v, "item"):
        return _clean(v.item())
    return v


def register(app: typer.Typer) -> None:
    @app.command("tune", help=HELP)
    @handle_errors
    def tune(
        file: Path = typer.Argument(..., help="Study file with a tune: block, or a tune file."),
        out: Optional[Path] = typer.Option(None, "--out", "-o", help="Tune directory [default: runs/tune-<file stem>]."),
        jobs: Optional[int] = typer.Option(None, "--jobs", "-j", help="Cases run at once, local processes [default: cores]."),
        executor: str = typer.Option("local", "--executor", help="local (processes) or dask."),
        scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Dask scheduler address (with --executor dask)."),
        runner: str = typer.Option("awdcli.manoeuvres.simulate:run_case", "--runner", help="Case runner as module:function (default: the simulator)."),
        fmt: str = typer.Option("text", "--format", help="text, or json (the best trial and the front on stdout)."),
        no_figures: bool = typer.Option(False, "--no-figures", help="Skip the figures."),
        quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress display."),
    ) -> None:
        from awdcli.config.tuning import load_tune
        from awdcli.study.executors import ProcessExecutor, SerialExecutor, default_jobs, make_executor
        from awdcli.study.runner import load_runner
        from awdcli.tune.problem import build_problem
        from awdcli.tune.progress import TuneProgress
        from awdcli.tune.results import write_all, write_tables
        from awdcli.tune.search import counted, open_study, run_tune

        if fmt not in ("text", "json"):
            raise InputError(f"must be text or json, got {fmt!r}", "<command line>", "--format")
        if jobs is not None and jobs < 1:
            raise InputError(f"must be >= 1, got {jobs}", "<command line>", "--jobs")
        if executor not in ("local", "dask"):
            raise InputError(f"unknown executor {executor!r} (use local or dask)", "<command line>", "--executor")
        if executor != "dask" and scheduler:
            raise InputError("--scheduler needs --executor dask", "<command line>", "--scheduler")
        if executor == "dask" and jobs is not None:
            raise InputError("--jobs is for the local executor (Dask uses its workers' threads)",
                             "<command line>", "--jobs")
        load_runner(runner)
        problem = build_problem(load_tune(file), runner=runner)
        out_dir = out or Path("runs") / f"tune-{file.stem}"
        if executor == "dask":
            probe = make_executor("dask", None, scheduler)
            slots = probe.slots
            probe.client.close()
        else:
            slots = default_jobs() if jobs is None else jobs

        # local: one pool of worker processes for the whole search (trials run side by side
        # in threads share it); Dask: a client per trial
        shared = None if executor == "dask" else (
            ProcessExecutor(slots, keep_pool=True) if slots > 1 else SerialExecutor())

        def new_executor(n: int):
            return make_executor("dask", None, scheduler) if shared is None else shared

        out_dir.mkdir(parents=True, exist_ok=True)
        study = open_study(problem, out_dir)
        prog = TuneProgress(problem, already=counted(study), enabled=not quiet)
        def tables(run) -> None:
            write_tables(problem, study, out_dir, run.references)

        try:
            run = run_tune(problem, out_dir, new_executor, slots, progress=prog, on_trial=tables, study=study)
        finally:
            prog.close()
            if shared is not None and hasattr(shared, "close"):
                shared.close()
        res = write_all(problem, study, out_dir, run.references, figures=not no_figures)
        done = res.trials[res.trials["state"] == "complete"]
        best = None if res.best is None else {k: _clean(v) for k, v in res.best.items()}
        if fmt == "json":
            print_json({
                "tune": problem.name, "out": str(out_dir), "trials": len(res.trials),
                "complete": len(done), "feasible": int(done["feasible"].sum()) if len(done) else 0,
                "started": run.started, "stopped_by": run.stopped_by, "best": best,
                "pareto": [{k: _clean(v) for k, v in r.items()} for r in res.front.to_dict(orient="records")],
                "references": [{k: _clean(v) for k, v in r.items()} for r in res.references.to_dict(orient="records")],
                "best_dir": None if res.best_dir is None else str(res.best_dir),
                "figures": [str(p) for p in res.figures],
            })
        else:
            if best is None:
                typer.echo(f"{problem.name}: no feasible trial among {len(done)} finished -> {out_dir}", err=True)
            else:
                objs = ", ".join(f"{o.label} {best[o.label]:.6g}" for o in problem.objectives)
                vals = ", ".join(f"{v.label} {best[v.label]}" for v in problem.variables)
                typer.echo(f"{problem.name}: best feasible trial {best['trial']}: {objs} ({vals}); "
                           f"{int(done['feasible'].sum())}/{len(done)} finished trials feasible -> {out_dir}",
                           err=True)
        raise typer.Exit(code=0 if res.best is not None else 1)

