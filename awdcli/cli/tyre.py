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
override it; --rigid uses the rigid-wheel model (--wong-reece with the Wong-Reece stress
distribution). The load is held fixed; driven slips keep the tread speed at --speed, braked
slips the hub speed. --pass 2 runs the wheel in the rut of an identical wheel ahead.

Writes OUT/tyre_sweep.csv (one row per operating point: slip, slip_angle_deg, load_N,
sinkage_m, Fx_N, Fy_N, Mz_Nm, drive_torque_Nm, rolling_resistance_N, mode, then the other
model outputs) and OUT/tyre_sweep.png (forces, sinkage and drive torque versus slip).
--format json prints the same table on stdout.

Example: awdcli tyre sweep --vehicle defender110 --axle front --soil loam --load 6000 --slip -0.5:1:0.05 --slip-angle 0,2,5,10 --out runs/tyre
"""


class Axle(str, Enum):
    front = "front"
    rear = "rear"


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
        rigid: bool = typer.Option(False, "--rigid", help="Rigid-wheel model instead of the elastic tyre."),
        wong_reece: bool = typer.Option(False, "--wong-reece", help="Rigid wheel with the Wong-Reece stress distribution."),
        slip: str = typer.Option("-0.5:1:0.05", "--slip", help="Slip range start:stop:step within [-1, 1]."),
        slip_angle: str = typer.Option("0", "--slip-angle", help="Slip angles [deg], comma list."),
        passes: int = typer.Option(1, "--pass", help="1: virgin soil, 2: in the rut of a wheel ahead."),
        speed: float = typer.Option(3.0, "--speed", help="Reference speed [m/s]."),
        out: Path = typer.Option(Path("."), "--out", help="Output folder."),
        fmt: Format = typer.Option(Format.text, "--format", help="text or json (table on stdout)."),
    ) -> None:
        from awdcli.config import load_soil, load_vehicle
        from awdcli.outputs import save_figure, write_table
        from awdcli.terra import make_options, soil_from_config, tyre_from_config
        from awdcli.terra.sweep import tyre_sweep

        for name, val in (("load", load), ("radius", radius), ("width", width),
                          ("pressure", pressure), ("speed", speed)):
            if val is not None and not val > 0.0:
                raise InputError(f"must be > 0, got {val:g}", file=CLI, field=name)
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
        opts = make_options(rigid=rigid or wong_reece, wong_reece=wong_reece)
        table = tyre_sweep(soil_from_config(soil_cfg), tyre, opts, load, slips, angles,
                           passes=passes, speed_mps=speed)
        csv_path = write_table(table, Path(out) / "tyre_sweep.csv")
        model = "Wong-Reece rigid wheel" if wong_reece else ("rigid wheel" if rigid else
                                                              "elastic tyre")
        title = (f"{model} R = {tyre.radius:.3f} m, b = {tyre.width:.3f} m, "
                 f"p = {tyre.inflation_pressure / 1e5:.2f} bar on {soil_cfg.name}, "
                 f"load {load:g} N, pass {passes}")
        png_path = save_figure(sweep_figure(table, title), Path(out) / "tyre_sweep.png")
        if fmt is Format.json:
            print_json(table.to_dict(orient="records"))
        else:
            typer.echo(f"wrote {csv_path} ({len(table)} operating points) and {png_path}")

    app.add_typer(tyre_app, name="tyre")
