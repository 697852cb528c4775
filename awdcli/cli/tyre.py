"""``awdcli tyre sweep``: the tyre-soil model as a single-wheel test rig (thesis 3.2)."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Optional

import typer

from awdcli.cli.contract import handle_errors, output_folder, print_json
from awdcli.errors import InputError

CLI = "<command line>"

SWEEP_HELP = """Run one tyre on a soil in steady state over slip and slip angle.

The tyre comes from a vehicle (--vehicle, --axle) and any of --radius, --width, --pressure
override it. --rigid uses the rigid-wheel model: the undeflected tyre on the soil with the
elastic rebound of the soil behind bottom dead centre (eq. 3.19, from the soil's Cb); add
--no-rebound for the thesis's rigid wheel of eq. 3.11, whose contact ends at bottom dead
centre. --soft-soil-mode switch applies the rigid/elastic switch of thesis 3.2.3 to the
elastic tyre (rigid rim where the rigid-wheel ground pressure is below inflation plus
carcass pressure), --curved-contact the curved-contact correction of its reaction. --wong-reece uses the Wong-Reece stress distribution with theta_m = (c1 + c2 i)
theta_1 (c1, c2 from the soil file, or --c1, --c2). The load is held fixed; driven slips
keep the tread speed at --speed, braked slips the hub speed. --pass 2 runs the wheel in the
rut of an identical wheel ahead.

Writes OUT/tyre_sweep.csv (one row per operating point: slip, slip_angle_deg, load_N,
sinkage_m, Fx_N, Fy_N, Mz_Nm, drive_torque_Nm, rolling_resistance_N, mode, then the other
model outputs, and for reference Bekker's closed forms at the load: sinkage_eq312_m
(eq. 3.12) and compaction_resistance_eq314_N (eq. 3.14 at that sinkage)) and
OUT/tyre_sweep.png (forces, sinkage and drive torque versus slip). --format json prints the
same table on stdout.

Example: awdcli tyre sweep --vehicle defender110 --axle front --soil loam --load 6000 --slip -0.5:1:0.05 --slip-angle 0,2,5,10 --out runs/tyre
"""


class Axle(str, Enum):
    front = "front"
    rear = "rear"


class SoftSoilMode(str, Enum):
    elastic = "elastic"
    switch = "switch"


class Format(str, Enum):
    text = "text"
    json = "json"


def parse_slip_range(text: str):
    """``start:stop:step`` -> slip array [-] (InputError on bad text)."""
    from awdcli.terra.sweep import slip_grid

    parts = text.split(":")
    if len(parts) == 1:
        parts = [parts[0], parts[0], "1"]
    if len(parts) != 3:
        raise InputError(f"expected start:stop:step, got {text!r}", file=CLI, field="slip")
    try:
        start, stop, step = (float(p) for p in parts)
    except ValueError:
        raise InputError(f"expected numbers start:stop:step, got {text!r}", file=CLI,
                         field="slip") from None
    try:
        return slip_grid(start, stop, step)
    except ValueError as exc:
        raise InputError(str(exc), file=CLI, field="slip") from None


def parse_angles(text: str) -> list[float]:
    """``0,2,5,10`` -> slip angles [deg] (InputError on bad text)."""
    try:
        values = [float(p) for p in text.split(",") if p.strip()]
    except ValueError:
        raise InputError(f"expected a comma list of degrees, got {text!r}", file=CLI,
                         field="slip-angle") from None
    if not values:
        raise InputError("no slip angle given", file=CLI, field="slip-angle")
    for v in values:
        if not -89.0 <= v <= 89.0:
            raise InputError(f"slip angle must lie in [-89, 89] deg, got {v}", file=CLI,
                             field="slip-angle")
    return values


def contact_modes(modes) -> str:
    """The contact modes the sweep actually used, for the title: the elastic tyre model runs
    in rigid mode where the soil yields before the tyre deflects (loam at the appendix A
    pressures, docs/soils.md), which the title must say."""
    counts = {m: int(n) for m, n in modes.value_counts().items()}
    if not counts:
        return ""
    if len(counts) == 1:
        (mode,) = counts
        return f" in {mode} mode at every point"
    parts = [f"{m} at {n} point{'s' if n != 1 else ''}" for m, n in sorted(counts.items())]
    return " (modes: " + ", ".join(parts) + ")"


def sweep_figure(table, title: str):
    """Forces [N], sinkage [cm] and drive torque [N m] versus slip [-], a line per slip angle."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    for alpha, part in table.groupby("slip_angle_deg", sort=True):
        lab = f"slip angle {alpha:g} deg"
        axes[0, 0].plot(part["slip"], part["Fx_N"], marker=".", label=lab)
        axes[0, 1].plot(part["slip"], part["Fy_N"], marker=".", label=lab)
        axes[1, 0].plot(part["slip"], part["sinkage_m"] * 100.0, marker=".", label=lab)
        axes[1, 1].plot(part["slip"], part["drive_torque_Nm"], marker=".", label=lab)
    labels = (("net tractive force Fx [N]", "(a) longitudinal force"),
              ("lateral force Fy [N]", "(b) lateral force"),
              ("sinkage [cm]", "(c) sinkage (static + slip)"),
              ("drive torque [N m]", "(d) drive (resisting) torque"))
    for ax, (ylab, ttl) in zip(axes.flat, labels):
        ax.set_ylabel(ylab)
        ax.set_title(ttl)
        ax.grid(True, alpha=0.3)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("longitudinal slip [-]")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def register(app: typer.Typer) -> None:
    """Add the ``tyre`` command group (``tyre sweep``) to ``app``."""
    tyre_app = typer.Typer(help="The tyre-soil model on its own (single-wheel test rig).\n\n"
                           "Example: awdcli tyre sweep --soil clay --load 6000",
                           no_args_is_help=True)

    @tyre_app.command("sweep", help=SWEEP_HELP)
    @handle_errors
    def sweep_cmd(
        soil: str = typer.Option(..., "--soil", help="Soil: library name (clay, loam, sand) or file."),
        load: float = typer.Option(6000.0, "--load", help="Vertical wheel load [N]."),
        vehicle: str = typer.Option("defender110", "--vehicle", help="Vehicle (library name or file) giving the tyre."),
        axle: Axle = typer.Option(Axle.front, "--axle", help="Axle whose tyre and inflation pressure to use."),
        radius: Optional[float] = typer.Option(None, "--radius", help="Free tyre radius [m] (overrides the vehicle)."),
        width: Optional[float] = typer.Option(None, "--width", help="Contact width [m] (overrides the vehicle)."),
        pressure: Optional[float] = typer.Option(None, "--pressure", help="Inflation pressure [bar] (overrides the vehicle)."),
        rigid: bool = typer.Option(False, "--rigid", help="Rigid-wheel model instead of the elastic tyre, with the soil's elastic rebound behind bottom dead centre (see --no-rebound)."),
        no_rebound: bool = typer.Option(False, "--no-rebound", help="No elastic rebound: the contact ends at bottom dead centre (with --rigid the thesis's rigid wheel, eq. 3.11)."),
        wong_reece: bool = typer.Option(False, "--wong-reece", help="Rigid wheel with the Wong-Reece stress distribution."),
        c1: Optional[float] = typer.Option(None, "--c1", help="Wong-Reece theta_m = (c1 + c2 i) theta_1: c1 [-] (default: the soil file's wong_reece_c1)."),
        c2: Optional[float] = typer.Option(None, "--c2", help="Wong-Reece slip coefficient c2 [-] (default: the soil file's wong_reece_c2)."),
        soft_soil_mode: Optional[SoftSoilMode] = typer.Option(None, "--soft-soil-mode", help="Elastic tyre on soft soil: elastic (always deflects), or switch (rigid/elastic switch of thesis 3.2.3); default: the vehicle's tyre.soft_soil_mode."),
        curved_contact: Optional[bool] = typer.Option(None, "--curved-contact/--flat-contact", help="Curved-contact correction of the tyre reaction (3.2.3.2); default: the vehicle's tyre.curved_contact_correction."),
        slip_sinkage_delta: Optional[float] = typer.Option(None, "--slip-sinkage-delta", help="Regulariser delta of the slip sinkage, eq. 3.48 [-] (default: the vehicle's tyre.slip_sinkage_delta, 0.25)."),
        slip: str = typer.Option("-0.5:1:0.05", "--slip", help="Slip range start:stop:step within [-1, 1]."),
        slip_angle: str = typer.Option("0", "--slip-angle", help="Slip angles [deg], comma list."),
        passes: int = typer.Option(1, "--pass", help="1: virgin soil, 2: in the rut of a wheel ahead."),
        speed: float = typer.Option(3.0, "--speed", help="Reference speed [m/s]."),
        out: Path = typer.Option(Path("."), "--out", help="Output folder."),
        fmt: Format = typer.Option(Format.text, "--format", help="text or json (table on stdout)."),
    ) -> None:
        from awdcli.config import load_soil, load_vehicle
        from awdcli.config.units import check_plausible
        from awdcli.outputs import save_figure, write_table
        from awdcli.terra import make_options, soil_from_config, tyre_from_config
        from awdcli.terra.sweep import tyre_sweep

        for name, val in (("load", load), ("radius", radius), ("width", width),
                          ("pressure", pressure), ("speed", speed),
                          ("slip-sinkage-delta", slip_sinkage_delta)):
            if val is not None and not val > 0.0:
                raise InputError(f"must be > 0, got {val:g}", file=CLI, field=name)
        for name, val, quantity in (("pressure", pressure, "inflation_pressure_bar"),
                                    ("radius", radius, "tyre_radius_m"),
                                    ("width", width, "tyre_width_m")):
            if val is not None:
                try:
                    check_plausible(val, quantity)
                except ValueError as exc:
                    raise InputError(str(exc), file=CLI, field=name) from None
        for name, val in (("c1", c1), ("c2", c2)):
            if val is not None and not 0.0 <= val <= 1.0:
                raise InputError(f"must lie in [0, 1], got {val:g}", file=CLI, field=name)
            if val is not None and not wong_reece:
                raise InputError("applies to the Wong-Reece wheel only: add --wong-reece",
                                 file=CLI, field=name)
        if passes not in (1, 2):
            raise InputError(f"must be 1 or 2, got {passes}", file=CLI, field="pass")
        output_folder(Path(out))
        slips = parse_slip_range(slip)
        angles = parse_angles(slip_angle)
        soil_cfg = load_soil(soil)
        veh = load_vehicle(vehicle)
        tyre = tyre_from_config(veh.tyre, axle.value)
        if radius is not None:
            tyre = tyre._replace(radius=radius, rolling_radius=min(tyre.rolling_radius, radius))
        if width is not None:
            tyre = tyre._replace(width=width)
        if pressure is not None:
            tyre = tyre._replace(inflation_pressure=pressure * 1e5)
        delta = veh.tyre.slip_sinkage_delta if slip_sinkage_delta is None else slip_sinkage_delta
        opts = make_options(rigid=rigid or wong_reece, wong_reece=wong_reece,
                            c1=soil_cfg.wong_reece_c1 if c1 is None else c1,
                            c2=soil_cfg.wong_reece_c2 if c2 is None else c2,
                            rebound=not no_rebound,
                            mode_switch=(veh.tyre.soft_soil_mode if soft_soil_mode is None
                                         else soft_soil_mode.value) == "switch",
                            curved_contact=(veh.tyre.curved_contact_correction
                                            if curved_contact is None else curved_contact),
                            slip_sinkage_delta=delta)
        table = tyre_sweep(soil_from_config(soil_cfg), tyre, opts, load, slips, angles,
                           passes=passes, speed_mps=speed)
        csv_path = write_table(table, Path(out) / "tyre_sweep.csv")
        if wong_reece:
            model = f"Wong-Reece rigid wheel (c1 = {opts.c1:g}, c2 = {opts.c2:g})"
        elif rigid:
            model = "Rigid wheel, no rebound" if no_rebound else "Rigid wheel"
        else:
            model = "Elastic tyre model" + (" (rigid/elastic switch)" if opts.mode_switch else "") + (
                ", curved contact" if opts.curved_contact else "") + (
                ", no rebound" if no_rebound else "")
        modes = "" if (rigid or wong_reece) and set(table["mode"]) <= {"rigid"} else contact_modes(table["mode"])
        title = (f"{model}{modes}: R = {tyre.radius:.3f} m, b = {tyre.width:.3f} m, "
                 f"p = {tyre.inflation_pressure / 1e5:.2f} bar on {soil_cfg.name}, "
                 f"load {load:g} N, pass {passes}")
        png_path = save_figure(sweep_figure(table, title), Path(out) / "tyre_sweep.png")
        if fmt is Format.json:
            print_json(table.to_dict(orient="records"))
        else:
            typer.echo(f"wrote {csv_path} ({len(table)} operating points) and {png_path}")

    app.add_typer(tyre_app, name="tyre")
