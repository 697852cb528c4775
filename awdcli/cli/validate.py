"""``awdcli validate FILE...``: load and validate input files with everything they reference."""

from __future__ import annotations

from pathlib import Path

import typer

from awdcli.cli.contract import check_max_cases, error_line, handle_errors
from awdcli.errors import InputError
from awdcli.study.matrix import MAX_CASES

HELP = """Validate input files (vehicle, soil, fluid, device, case, study or tune; YAML or TOML).

Each file is loaded with everything it references, overrides applied. A case or study file is checked exactly as `awdcli run` checks it before it simulates: every case of the matrix, the exclusions, metric names, ratings and figures, and whether the simulator can run each case (manoeuvre, inertia, drivetrain); a sample block is expanded into its cases; a tune (a study's tune: block or a tune file) is checked against its study's cases. Prints `ok FILE` per valid file on stdout and one `error: FILE: FIELD: problem` line per invalid file on stderr. Exit code 0 when every file is valid, 2 otherwise.

Example: awdcli validate vehicles/*.yaml soils/clay.yaml studies/quickstart.yaml
"""


def register(app: typer.Typer) -> None:
    """Add the ``validate`` command to ``app``."""

    @app.command("validate", help=HELP)
    @handle_errors
    def validate_cmd(
        files: list[Path] = typer.Argument(..., help="Files to validate.", show_default=False),
        max_cases: int = typer.Option(MAX_CASES, "--max-cases", help="Largest study matrix accepted (cases before exclusions)."),
        runner: str = typer.Option(
            "awdcli.manoeuvres.simulate:run_case", "--runner",
            help="Case runner whose pre-check the cases must pass, as for run (default: the simulator).",
        ),
    ) -> None:
        from awdcli.config import load_any
        from awdcli.config.files import read_mapping
        from awdcli.study.runner import load_runner

        check_max_cases(max_cases)
        load_runner(runner)  # fail early on a bad --runner
        bad = 0
        for path in files:
            try:
                if read_mapping(path).get("kind") in ("case", "study"):
                    from awdcli.sample.plan import prepare_file

                    prepare_file(path, runner=runner, max_cases=max_cases)
                model = load_any(path)
                if getattr(model, "tune", None) is not None:
                    from awdcli.config.tuning import load_tune
                    from awdcli.tune.problem import build_problem

                    build_problem(load_tune(path))
            except InputError as exc:
                bad += 1
                error_line(exc.one_line() if exc.file else InputError(exc.problem, path, exc.field).one_line())
                continue
            typer.echo(f"ok {path}")
        if bad:
            raise typer.Exit(code=2)
