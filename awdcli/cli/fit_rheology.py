"""``awdcli fit-rheology FILE``: silicone fluid parameters from rheometer flow sweeps."""

from __future__ import annotations

import sys
from enum import Enum
from pathlib import Path
from typing import Optional

import typer

from awdcli.cli.contract import handle_errors, print_json
from awdcli.cli.fit_options import FigurePath, Format, OutputFormat, ReportPath, help_text
from awdcli.errors import InputError

_HELP = """Fit silicone rheology from rotational-rheometer flow sweeps (thesis 5.2, 5.5).

For each temperature step: nominal (zero-shear) viscosity, critical shear rate and slope m of
the Tung-Linden law (eq. 5.4), with standard errors and R^2; across steps: the temperature
law (log-log constant A, eq. 5.1, or the Dow Corning law, eq. 5.2). FILE is a plain CSV
(columns shear_rate_1ps, viscosity_Pas or kinematic_viscosity_cSt or shear_stress_Pa,
temperature_C; several temperatures in one file) or a TRIOS-style text export.

Writes the fluid file (--out, a `kind: fluid` file a study can use at once), a JSON fit
report with residuals, a CSV of data, fit and residuals, and a figure on log axes. Density,
thermal expansion and the thermal properties come from --base (a library fluid or a file).
`--format json` prints the report on stdout.

Example: awdcli fit-rheology fluids/examples/lsd2_trios.txt --out fluids/myfluid.yaml
"""
HELP = help_text(_HELP)


class Law(str, Enum):
    """Temperature law fitted across the steps (eq. 5.1 or eq. 5.2)."""

    log_log = "log_log"
    dow_corning = "dow_corning"


def _figure(result, path: Path, title: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5))
    colors = plt.cm.viridis(np.linspace(0.0, 0.9, len(result.steps)))
    for s, c in zip(result.steps, colors):
        lab = f"{s.temperature_K - 273.15:.1f} C"
        ax1.loglog(s.shear_rate_1ps, s.nu_data_m2ps * 1e6, "o", ms=4, color=c, label=f"data {lab}")
        g = np.logspace(np.log10(s.shear_rate_1ps.min()), np.log10(s.shear_rate_1ps.max()), 100)
        ax1.loglog(g, s.nu(g) * 1e6, "-", color=c, label=f"eq. 5.4 fit {lab}")
    ax1.set_xlabel("shear rate [1/s]")
    ax1.set_ylabel("kinematic viscosity [cSt]")
    ax1.set_title("Viscosity vs shear rate (Tung-Linden, eq. 5.4)")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=7, ncol=2)
    t_c = np.array([s.temperature_K for s in result.steps]) - 273.15
    nu_t = np.array([s.nu_m2ps for s in result.steps]) * 1e6
    ax2.semilogy(t_c, nu_t, "s", color="k", label="zero-shear viscosity of each step")
    if result.temperature is not None:
        tt = np.linspace(min(t_c.min(), 25.0), t_c.max(), 100)
        eq = "5.1" if result.temperature.law == "log_log" else "5.2"
        ax2.semilogy(
            tt, result.temperature.nu(tt + 273.15) * 1e6, "-", color="C3",
            label=f"{result.temperature.law} law (eq. {eq}) fit",
        )
    ax2.set_xlabel("temperature [C]")
    ax2.set_ylabel("zero-shear kinematic viscosity [cSt]")
    ax2.set_title("Viscosity vs temperature")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    from awdcli.outputs import save_figure

    return save_figure(fig, path)


def _table(result):
    import numpy as np
    import pandas as pd

    frames = []
    for s in result.steps:
        fitted = s.nu(s.shear_rate_1ps)
        frames.append(
            pd.DataFrame(
                {
                    "temperature_C": np.full(s.n_points, s.temperature_K - 273.15),
                    "shear_rate_1ps": s.shear_rate_1ps,
                    "kinematic_viscosity_m2ps": s.nu_data_m2ps,
                    "fitted_kinematic_viscosity_m2ps": fitted,
                    "residual_log10": s.residuals_log10,
                }
            )
        )
    return pd.concat(frames, ignore_index=True)


def register(app: typer.Typer) -> None:
    """Add the ``fit-rheology`` command to ``app``."""

    @app.command("fit-rheology", help=HELP)
    @handle_errors
    def fit_rheology(
        file: Path = typer.Argument(..., help="Rheometer file: plain CSV or TRIOS-style export."),
        out: Path = typer.Option(
            Path("runs/fit-rheology/fluid.yaml"), "--out", "-o", help="Fluid file to write (YAML)."
        ),
        name: Optional[str] = typer.Option(
            None, "--name", help="Fluid name (default: stem of --out)."
        ),
        base: str = typer.Option(
            "lsd2", "--base", help="Fluid giving density, expansion and thermal properties."
        ),
        law: Law = typer.Option(
            Law.log_log, "--temperature-law", help="Temperature law across steps."
        ),
        fit_temperature: bool = typer.Option(
            True, "--fit-temperature/--no-fit-temperature",
            help="Fit the temperature law across steps (needs two or more steps for A).",
        ),
        shift: bool = typer.Option(
            False, "--shift-critical-rate",
            help="Carry the critical shear rate to 25 C by time-temperature superposition.",
        ),
        report_path: ReportPath = None,
        figure_path: FigurePath = None,
        table_path: Optional[Path] = typer.Option(
            None, "--table", help="CSV of data, fit and residuals (default: OUT stem + _fit.csv)."
        ),
        fmt: OutputFormat = Format.text,
    ) -> None:
        import yaml

        from awdcli.config import load_fluid
        from awdcli.config.fitted import file_mapping, fit_output_paths, fitted_config
        from awdcli.config.rheometer import load_rheometer
        from awdcli.outputs import write_json, write_table, write_text
        from awdcli.visco import fit as vfit
        from awdcli.visco import rheology

        base_fluid = load_fluid(base)
        # only the base fluid's density and thermal expansion are used here
        base_params = rheology.from_config(
            base_fluid.model_copy(update={"temperature_law": "dow_corning"})
        )
        data = load_rheometer(file)
        src = str(file)
        if fit_temperature and law is Law.log_log and len(data.steps) < 2:
            raise InputError(
                f"one temperature step only ({data.steps[0].temperature_K - 273.15:.1f} C): the "
                "temperature constant A needs at least two (or use --no-fit-temperature)",
                file=src, field="temperature",
            )
        steps = [
            (
                s.shear_rate_1ps,
                vfit.kinematic_from_measured(
                    s.quantity, s.shear_rate_1ps, s.values, s.temperatures_K, base_params
                ),
            )
            for s in data.steps
        ]
        try:
            result = vfit.fit_rheometer(
                [s.temperature_K for s in data.steps], steps, law=law.value,
                fit_temperature=fit_temperature,
                loglog_constant_A=base_fluid.temperature_constant_A,
                shift_critical_rate=shift,
            )
        except ValueError as exc:
            raise InputError(str(exc), file=src) from None
        fluid_name = name or out.stem
        ref_c = result.steps[result.reference_step].temperature_K - 273.15
        notes = [
            f"fitted from {Path(src).name} ({data.kind}, {len(data.steps)} temperature steps)",
            "density, thermal expansion, bulk modulus, conductivity, specific heat from "
            f"{base_fluid.name}",
            f"critical shear rate and slope m from the {ref_c:.1f} C step"
            + (" (critical shear rate shifted to 25 C)" if shift else ""),
        ]
        if result.temperature is None or result.temperature.loglog_constant_A is None:
            notes.append(f"temperature constant A from {base_fluid.name}")
        cfg = fitted_config(
            lambda: vfit.fluid_config(
                result, base_fluid, fluid_name, f"silicone fluid fitted from {Path(src).name}",
                law.value, notes,
            ),
            src,
        )
        fluid_dict = file_mapping(cfg)
        paths = fit_output_paths(out, report=report_path, figure=figure_path, table=table_path)
        report_path, figure_path, table_path = paths["report"], paths["figure"], paths["table"]
        rep = {
            "file": src,
            "file_kind": data.kind,
            "encoding": data.encoding,
            "metadata": data.metadata,
            "temperature_law": law.value,
            **vfit.report(result),
            "step_names": [s.name for s in data.steps],
            "fluid": fluid_dict,
            "outputs": {
                "fluid": str(out), "report": str(report_path),
                "figure": str(figure_path), "table": str(table_path),
            },
        }
        write_text(out, yaml.safe_dump(fluid_dict, sort_keys=False))
        write_json(report_path, rep)
        write_table(_table(result), table_path)
        _figure(result, figure_path, f"Rheology fit: {Path(src).name}")
        if fmt is Format.json:
            print_json(rep)
            return
        def pm(v, se, scale=1.0):
            return f"{v * scale:.5g} +- {se * scale:.2g}"

        lines = [f"{'T [C]':>7}  {'nu_T [cSt]':<20}{'gc [1/s]':<18}{'m':<20}R^2"]
        for s in result.steps:
            lines.append(
                f"{s.temperature_K - 273.15:7.1f}  {pm(s.nu_m2ps, s.nu_se_m2ps, 1e6):<20}"
                f"{pm(s.shear_rate_crit_1ps, s.shear_rate_crit_se_1ps):<18}"
                f"{pm(s.slope_m, s.slope_m_se):<20}{s.r2:.4f}"
            )
        t = result.temperature
        if t is not None:
            a = "" if t.loglog_constant_A is None else (
                f", A = {pm(t.loglog_constant_A, t.loglog_constant_A_se)}"
            )
            lines.append(
                f"{t.law} law: nu0(25 C) = {pm(t.nu0_m2ps, t.nu0_se_m2ps)} m^2/s{a}, "
                f"R^2 = {t.r2:.4f}"
            )
        lines.append(f"wrote {out}, {report_path}, {table_path}, {figure_path}")
        sys.stdout.write("\n".join(lines) + "\n")
