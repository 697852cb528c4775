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
the Tung-Linden law (eq. 5.4), with standard errors and R^2. Then one global fit of the whole
law to every point: nu0 at 25 C, the temperature constant (log-log A, eq. 5.1, or the Dow
Corning slope B, eq. 5.2, fitted unless --dow-corning-slope thesis), one critical shear rate
and one slope m (with --shift-critical-rate, the critical rate follows time-temperature
superposition). The fluid file takes the global values. FILE is a plain CSV (columns
shear_rate_1ps, viscosity_Pas or kinematic_viscosity_cSt or shear_stress_Pa, temperature_C;
several temperatures in one file) or a TRIOS-style text export.

Dynamic viscosity and shear stress become kinematic viscosity with the fluid's density
(nu = mu / rho(T)): give it with --density (and --expansion), or name the fluid it comes
from with --base; a dynamic-viscosity file without either is refused. Two sweeps at the same
temperature are refused unless --merge-duplicates.

Writes the fluid file (--out, a `kind: fluid` file a study can use at once), a JSON fit
report with residuals, a CSV of data, fit and residuals, and a figure on log axes. Thermal
properties the rheometer does not measure come from --base (default lsd2).
`--format json` prints the report on stdout.

Example: awdcli fit-rheology fluids/examples/lsd2_trios.txt --density 976 --shift-critical-rate --out fluids/myfluid.yaml
"""
HELP = help_text(_HELP)


class Law(str, Enum):
    """Temperature law fitted across the steps (eq. 5.1 or eq. 5.2)."""

    log_log = "log_log"
    dow_corning = "dow_corning"


class Slope(str, Enum):
    """Slope B of the Dow Corning law: fitted, or the thesis's 722.5 + 3.2e-5 nu0 (eq. 5.2)."""

    free = "free"
    thesis = "thesis"


DEFAULT_BASE = "lsd2"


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
            label=f"{result.temperature.law} law (eq. {eq}) fitted to the steps",
        )
    gf = result.global_fit
    tt = np.linspace(min(t_c.min(), 25.0), t_c.max(), 100)
    ax2.semilogy(tt, gf.nu_t(tt + 273.15) * 1e6, "--", color="C0",
                 label="global fit of all points (written to the fluid file)")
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
        base: Optional[str] = typer.Option(
            None, "--base",
            help="Fluid (library name or file) giving density, expansion and thermal "
            f"properties (default: {DEFAULT_BASE}; its density is used for dynamic data only "
            "when named here).",
        ),
        density: Optional[float] = typer.Option(
            None, "--density", min=100.0, max=3000.0,
            help="Fluid density at 25 C [kg/m^3], to convert dynamic viscosity or stress.",
        ),
        expansion: Optional[float] = typer.Option(
            None, "--expansion", min=0.0, max=0.01,
            help="Volumetric thermal expansion coefficient [1/K] (default: the base fluid's).",
        ),
        law: Law = typer.Option(
            Law.log_log, "--temperature-law", help="Temperature law across steps."
        ),
        slope: Slope = typer.Option(
            Slope.free, "--dow-corning-slope",
            help="Dow Corning law: fit its slope B [K] (free) or hold the thesis's "
            "722.5 + 3.2e-5 nu0[cSt] (thesis).",
        ),
        merge_duplicates: bool = typer.Option(
            False, "--merge-duplicates",
            help="Fit flow sweeps at the same temperature as one step (else refused).",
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
        from awdcli.config.rheometer import implausible_rows, load_rheometer
        from awdcli.outputs import write_json, write_table, write_text
        from awdcli.visco import fit as vfit
        from awdcli.visco import rheology

        data = load_rheometer(file, merge_duplicates=merge_duplicates)
        src = str(file)
        base_fluid = load_fluid(base or DEFAULT_BASE)
        dynamic = any(s.quantity != "kinematic_viscosity_m2ps" for s in data.steps)
        if dynamic and density is None and base is None:
            raise InputError(
                "the file gives dynamic viscosity or shear stress; converting it to kinematic "
                "viscosity needs the fluid's density: give --density [kg/m^3] (and "
                "--expansion [1/K]), or --base FLUID to take them from a fluid",
                file=src, field="density",
            )
        update = {}
        if density is not None:
            update["density_kg_per_m3"] = density
        if expansion is not None:
            update["thermal_expansion_per_K"] = expansion
        base_fluid = base_fluid.model_copy(update=update)
        rho_src = "--density" if density is not None else f"--base {base_fluid.name}"
        if expansion is None:
            beta_src = f"{base_fluid.name}"
        else:
            beta_src = "--expansion"
        density_note = (
            f"density {base_fluid.density_kg_per_m3:g} kg/m^3 at 25 C ({rho_src}), thermal "
            f"expansion {base_fluid.thermal_expansion_per_K:g} 1/K ({beta_src})"
        )
        if dynamic:
            print(f"kinematic viscosity from {density_note}", file=sys.stderr)
        # only the base fluid's density and thermal expansion are used here
        base_params = rheology.from_config(
            base_fluid.model_copy(
                update={"temperature_law": "dow_corning", "dow_corning_slope_K": None}
            )
        )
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
                s.temperatures_K,
            )
            for s in data.steps
        ]
        for msg in implausible_rows(data, [st[1] for st in steps]):
            print(f"warning: {src}: {msg}", file=sys.stderr)
        held_b = base_fluid.dow_corning_slope_K if base_fluid.temperature_law == "dow_corning" else None
        try:
            result = vfit.fit_rheometer(
                [s.temperature_K for s in data.steps], steps, law=law.value,
                fit_temperature=fit_temperature,
                loglog_constant_A=base_fluid.temperature_constant_A or 1.37,
                shift_critical_rate=shift,
                dow_corning_slope=slope.value,
                dow_corning_slope_K=held_b,
            )
        except ValueError as exc:
            raise InputError(str(exc), file=src) from None
        other = result.better_shift()
        if other is not None:
            print(
                f"warning: {src}: the data fit clearly better "
                f"{'with' if other else 'without'} --shift-critical-rate (rms log10 "
                f"residual {result.other_shift.rmse_log10:.3g} against "
                f"{result.global_fit.rmse_log10:.3g})",
                file=sys.stderr,
            )
        fluid_name = name or out.stem
        gf = result.global_fit
        notes = [
            f"fitted from {Path(src).name} ({data.kind}, {len(data.steps)} temperature steps)",
            f"{density_note}; bulk modulus, conductivity, specific heat from {base_fluid.name}",
            f"nu0, critical shear rate and slope m from one global fit over all {gf.n_points} "
            "points" + (" (critical shear rate shifted with temperature)" if shift else ""),
        ]
        if law is Law.log_log and gf.loglog_constant_A_se is None:
            notes.append(f"temperature constant A held at {gf.loglog_constant_A:g}")
        if law is Law.dow_corning:
            how = {"fitted": "fitted", "held": f"held at {base_fluid.name}'s value",
                   "thesis": "the thesis's 722.5 + 3.2e-5 nu0[cSt] (eq. 5.2)"}[gf.slope_source]
            notes.append(f"Dow Corning slope B = {gf.dow_corning_slope_K:.5g} K: {how}")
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
            "dow_corning_slope": slope.value,
            "density_kg_per_m3": base_fluid.density_kg_per_m3,
            "thermal_expansion_per_K": base_fluid.thermal_expansion_per_K,
            "density_source": rho_src,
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
            if t.dow_corning_slope_K_se is not None:
                a = f", B = {pm(t.dow_corning_slope_K, t.dow_corning_slope_K_se)} K"
            lines.append(
                f"steps' {t.law} law: nu0(25 C) = {pm(t.nu0_m2ps, t.nu0_se_m2ps)} m^2/s{a}, "
                f"R^2 = {t.r2:.4f}"
            )

        def opt(v, se, unit=""):
            return "" if v is None else (f"{v:.5g}{unit} (held)" if se is None else pm(v, se) + unit)

        tconst = (
            f"A = {opt(gf.loglog_constant_A, gf.loglog_constant_A_se)}" if law is Law.log_log
            else f"B = {opt(gf.dow_corning_slope_K, gf.dow_corning_slope_K_se, ' K')}"
        )
        lines.append(
            f"global fit ({gf.n_points} points): nu0(25 C) = {pm(gf.nu0_m2ps, gf.nu0_se_m2ps)} "
            f"m^2/s, {tconst}, gc = {pm(gf.shear_rate_crit_1ps, gf.shear_rate_crit_se_1ps)} 1/s, "
            f"m = {pm(gf.slope_m, gf.slope_m_se)}, R^2 = {gf.r2:.4f}"
        )
        lines.append(f"wrote {out}, {report_path}, {table_path}, {figure_path}")
        sys.stdout.write("\n".join(lines) + "\n")
