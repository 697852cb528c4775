"""``awdcli rig``: the visco-lock device test rig (thesis 5.5-5.6)."""

from __future__ import annotations

import sys
from enum import Enum
from pathlib import Path
from typing import Optional

import typer

from awdcli.cli.contract import handle_errors, output_folder, print_json
from awdcli.errors import InputError

RIG_HELP = """Run a visco-lock device on the test rig: output side locked, input driven by a
speed profile (default 0 -> 100 rpm in 10 s, hold 25 s, back to zero in 10 s).

Writes OUT/rig.csv (time_s, speed_diff_rpm, torque_Nm, viscous_torque_Nm,
coulomb_torque_Nm, core_temp_C, housing_temp_C, pressure_Pa, air_volume_fraction,
free_void_fraction, plate_position, tab_twist_rad, mode) and OUT/rig.png (time histories
like fig. 5.26/5.30).
The summary gives two events: edge contact (first time the plates touch, with Coulomb
torque) and hump onset (first time in contact with the voids filled by the fluid's
expansion: the thesis's sudden torque rise).
When the core passes the fluid's maximum service temperature or the bulk pressure the
housing's pressure rating, the run also writes OUT/events.csv (time_s, quantity, value,
limit), lists the events in the summary (limits_exceeded: true) and warns on stderr;
--stop-at-limit ends the run there.
With --compare-models also OUT/rig_models.csv and OUT/rig_models.png (torque vs
differential speed for the four model levels, like fig. 5.7).

--profile takes segments 'ramp:TARGET_RPM:SECONDS' and 'hold:SECONDS' separated by commas,
or a CSV file with columns time_s and speed_rpm (or speed_radps).

Example: awdcli rig --device lsd2 --fluid lsd2 --temperature 26 --out runs/rig

Example: awdcli rig --device vc --profile ramp:100:10,hold:590 --drive-torque-limit 500 --out runs/vc_hump

--drive-torque-limit makes the drive a speed-controlled motor with a torque limit: once the
unit takes more (hump), the drive slows and the unit locks instead of running away.
"""


class ModelLevel(str, Enum):
    newtonian = "newtonian"
    isothermal = "isothermal"
    adiabatic = "adiabatic"
    full = "full"


class Format(str, Enum):
    text = "text"
    json = "json"


def _unit(device: str, fluid: Optional[str], model: str, ambient_C: float, shift: bool = False,
          centring: bool = False, adiabatic_drum: bool = False):
    from awdcli.config import load_device, load_fluid
    from awdcli.visco.params import from_config

    dev = load_device(device)
    fluid_ref = fluid or dev.default_fluid
    if not fluid_ref:
        raise InputError("the device names no default fluid; give --fluid", file="<command line>", field="fluid")
    flu = load_fluid(fluid_ref)
    try:
        unit = from_config(dev, flu, model=model, shift_critical_rate=shift, ambient_K=ambient_C + 273.15,
                           centring_lift=centring, adiabatic_drum=adiabatic_drum)
        return unit, dev.name, flu.name
    except ValueError as exc:
        field, _, problem = str(exc).partition(": ")
        raise InputError(problem or str(exc), file=f"{device} + {fluid_ref}", field=field) from None


def _pyplot():
    """matplotlib.pyplot on the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def pressure_axis_is_log(pressure) -> bool:
    """A log axis only for a pressure that spans more than a decade (a hump's rise); a bulk
    pressure that stays near 1 bar reads better on a linear axis."""
    import numpy as np

    p = np.asarray(pressure, dtype=float)
    p = p[np.isfinite(p) & (p > 0)]
    return bool(p.size) and float(p.max() / p.min()) > 10.0


def peak_reached(time_s, torque_Nm, rel_tol: float = 0.005) -> tuple[float, float]:
    """The peak torque [N m], the largest magnitude with its sign (reverse rotation gives a
    negative peak), and the first time [s] the torque comes within ``rel_tol`` of it (the
    start of a plateau, e.g. at the drive torque limit, rather than a noise maximum on it)."""
    import numpy as np

    tq = np.asarray(torque_Nm, dtype=float)
    peak = float(tq[int(np.nanargmax(np.abs(tq)))])
    sign = 1.0 if peak >= 0.0 else -1.0
    first = int(np.argmax(sign * tq >= abs(peak) * (1.0 - rel_tol)))
    return peak, float(np.asarray(time_s, dtype=float)[first])


def rig_figure(table, title: str, events: Optional[dict] = None):
    """Time histories of one rig run (fig. 5.26 / 5.30 panels); ``events`` (``edge_contact_s``,
    ``hump_onset_s`` [s] or None) are marked on the torque panel."""
    plt = _pyplot()
    t = table["time_s"]
    fig, axes = plt.subplots(3, 2, figsize=(11, 10), sharex=True)
    ax = axes[0, 0]
    ax.plot(t, table["speed_diff_rpm"], color="k", label="differential speed")
    ax.set_ylabel("speed difference [rpm]")
    ax.set_title("(a) input speed")
    ax = axes[0, 1]
    ax.plot(t, table["torque_Nm"], label="total")
    ax.plot(t, table["viscous_torque_Nm"], "--", label="viscous shear")
    ax.plot(t, table["coulomb_torque_Nm"], ":", label="Coulomb")
    for key, label, style in (("edge_contact_s", "edge contact", "--"), ("hump_onset_s", "hump onset (voids filled)", "-.")):
        when = (events or {}).get(key)
        if when is not None:
            ax.axvline(when, color="0.5", linestyle=style, linewidth=1.0, label=f"{label}, {when:.2f} s")
    ax.set_ylabel("torque [N m]")
    ax.set_title("(b) transmitted torque")
    ax = axes[1, 0]
    ax.plot(t, table["core_temp_C"], label="core")
    ax.plot(t, table["housing_temp_C"], label="housing")
    ax.set_ylabel("temperature [C]")
    ax.set_title("(c) temperatures")
    ax = axes[1, 1]
    bar = table["pressure_Pa"] / 1e5
    ax.plot(t, bar, color="tab:red", label="bulk pressure")
    if pressure_axis_is_log(bar):
        ax.set_yscale("log")
        ax.set_ylabel("bulk pressure [bar] (log scale)")
    else:
        ax.set_ylabel("bulk pressure [bar]")
    ax2 = ax.twinx()
    ax2.plot(t, 100.0 * table["air_volume_fraction"], color="tab:blue", label="air voids")
    ax2.set_ylabel("air voids [% of housing volume]")
    ax.set_title("(d) bulk pressure and air voids")
    lines = ax.get_lines() + ax2.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], loc="best")
    ax = axes[2, 0]
    ax.plot(t, table["plate_position"], color="tab:green", label="inner plate position h/S")
    ax.set_ylabel("plate position h/S [-]")
    ax.set_xlabel("time [s]")
    ax.set_title("(e) inner plate axial position")
    ax = axes[2, 1]
    ax.plot(t, 1e3 * table["tab_twist_rad"], color="tab:purple", label="tab twist")
    ax.set_ylabel("tab twist [mrad]", color="tab:purple")
    ax.set_xlabel("time [s]")
    ax.set_title("(f) tab twist and mode")
    ax2 = ax.twinx()  # the mode on its own axis: shear or hump, not a number of mrad
    ax2.plot(t, table["mode"], color="0.4", drawstyle="steps-post", label="mode")
    ax2.set_ylim(-0.15, 1.15)
    ax2.set_yticks([0, 1], ["shear", "hump"])
    ax2.set_ylabel("mode")
    lines = ax.get_lines() + ax2.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], loc="best")
    for a in (axes[0, 0], axes[0, 1], axes[1, 0], axes[2, 0]):
        a.legend(loc="best")
    for a in axes.flat:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def models_figure(tables: dict, title: str):
    """Torque vs differential speed for several model levels (fig. 5.7)."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.5))
    for ax, log in zip(axes, (False, True)):
        for name, tb in tables.items():
            keep = tb["torque_Nm"] > 0.0 if log else slice(None)
            ax.plot(tb["speed_diff_rpm"][keep], tb["torque_Nm"][keep], label=name)
        ax.set_xlabel("differential speed [rpm]")
        ax.set_ylabel("shear torque [N m]" + (" (log scale)" if log else ""))
        if log:
            ax.set_yscale("log")
        ax.grid(True, alpha=0.3, which="both")
        ax.legend(title="model level")
    axes[0].set_title("linear scale")
    axes[1].set_title("log scale")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def register(app: typer.Typer) -> None:
    """Add the ``rig`` command to ``app``."""

    @app.command("rig", help=RIG_HELP)
    @handle_errors
    def rig_cmd(
        device: str = typer.Option("lsd2", "--device", help="Device library name or file."),
        fluid: Optional[str] = typer.Option(None, "--fluid", help="Fluid library name or file (default: the device's)."),
        profile: Optional[str] = typer.Option(None, "--profile", help="Speed profile segments or a CSV file."),
        temperature: float = typer.Option(26.0, "--temperature", help="Initial skin (core and housing) temperature [C]."),
        ambient: float = typer.Option(25.0, "--ambient", help="Surrounding air temperature [C]."),
        model: ModelLevel = typer.Option(ModelLevel.full, "--model", help="Model level."),
        compare_models: bool = typer.Option(False, "--compare-models", help="Also run and overlay all four model levels."),
        dt: float = typer.Option(1e-3, "--dt", help="Integration step [s]."),
        drive_limit: Optional[float] = typer.Option(
            None, "--drive-torque-limit", help="Torque limit of the drive [N m] (default: ideal speed source)."
        ),
        centring: bool = typer.Option(
            False, "--centring-lift",
            help="Add the centring lift of the plates' symmetric texture to the axial force (not in the thesis).",
        ),
        adiabatic_drum: bool = typer.Option(
            False, "--adiabatic-drum",
            help="Adiabatic level: count the drum (housing) in the core's thermal mass (eq. 5.20's symbol list).",
        ),
        stop_at_limit: bool = typer.Option(
            False, "--stop-at-limit",
            help="Stop when the core passes the fluid's maximum service temperature or the bulk pressure the housing's rating.",
        ),
        shift: bool = typer.Option(
            False, "--shift-critical-rate", help="Shift the critical shear rate with temperature (time-temperature superposition)."
        ),
        out: Path = typer.Option(Path("rig"), "--out", help="Output folder."),
        fmt: Format = typer.Option(Format.text, "--format", help="Summary format on stdout."),
        no_figure: bool = typer.Option(False, "--no-figure", help="Skip the figures."),
    ) -> None:
        import pandas as pd

        from awdcli.manoeuvres.rig_profile import load_profile
        from awdcli.outputs import save_figure, write_table
        from awdcli.sim.rig import run_rig
        from awdcli.visco.params import with_model

        if not (temperature > -273.15):
            raise InputError(f"must be above -273.15 C, got {temperature}", file="<command line>", field="temperature")
        if not (ambient > -273.15):
            raise InputError(f"must be above -273.15 C, got {ambient}", file="<command line>", field="ambient")
        if drive_limit is not None and not (drive_limit > 0.0 and drive_limit < float("inf")):
            raise InputError(f"must be > 0 N m, got {drive_limit}", file="<command line>", field="drive-torque-limit")
        if not (0.0 < dt <= 0.01):
            raise InputError(f"must be in (0, 0.01] s, got {dt}", file="<command line>", field="dt")
        output_folder(out)
        t_prof, w_prof = load_profile(profile)
        params, dev_name, flu_name = _unit(device, fluid, model.value, ambient, shift, centring, adiabatic_drum)
        temp_K = temperature + 273.15
        out_dt = max(dt, 0.05 if t_prof[-1] <= 120.0 else 0.25)
        result = run_rig(params, t_prof, w_prof, temp_K, dt_s=dt, output_dt_s=out_dt, drive_torque_limit_Nm=drive_limit,
                         stop_at_limit=stop_at_limit)
        files = [str(write_table(result.table, out / "rig.csv"))]
        events = result.meta["events"]
        if events:
            files.append(str(write_table(pd.DataFrame(events, columns=["time_s", "quantity", "value", "limit"]),
                                         out / "events.csv")))
        title = f"rig: {dev_name} with fluid {flu_name}, {model.value} model, start {temperature:g} C"
        if not no_figure:
            files.append(str(save_figure(rig_figure(result.table, title, result.meta), out / "rig.png")))
        summary = {
            "device": dev_name,
            "fluid": flu_name,
            "model": model.value,
            "initial_temp_C": temperature,
            "shift_critical_rate": shift,
            "centring_lift": centring,
            "adiabatic_drum": adiabatic_drum,
            "duration_s": float(t_prof[-1]),
            "peak_torque_Nm": peak_reached(result.table["time_s"], result.table["torque_Nm"])[0],
            "peak_torque_time_s": peak_reached(result.table["time_s"], result.table["torque_Nm"])[1],
            "final_core_temp_C": float(result.table["core_temp_C"].iloc[-1]),
            "max_pressure_Pa": float(result.table["pressure_Pa"].max()),
            "edge_contact_s": result.meta["edge_contact_s"],
            "hump_onset_s": result.meta["hump_onset_s"],
            "work_J": result.work_J,
            "energy_balance_error": (result.stored_J + result.heat_out_J - result.work_J) / max(abs(result.work_J), 1e-12),
            "drive_torque_limit_Nm": drive_limit,
            "limits": {"max_service_temp_C": params.max_temp_K - 273.15, "pressure_rating_Pa": params.max_pressure_Pa},
            "events": events,
            "limits_exceeded": bool(events),
            "stopped_at_limit": result.meta["stopped_at_limit"],
            "max_substeps": result.meta["max_substeps"],
            "converged": result.meta["converged"],
            "wall_time_s": result.meta["wall_time_s"],
        }
        for e in events:
            print(f"warning: {e['quantity']} {e['value']:.4g} exceeds the limit {e['limit']:.4g} at {e['time_s']:.2f} s"
                  + (" (run stopped)" if result.meta["stopped_at_limit"] else ""), file=sys.stderr)
        if not result.meta["converged"]:
            print(f"warning: the plate position needed more than {result.meta['max_substeps']} sub-steps per step; "
                  "the result may not be converged (use a smaller --dt)", file=sys.stderr)
        if compare_models:
            tables = {}
            peaks = {}
            for level in ModelLevel:
                r = result if level is model else run_rig(
                    with_model(params, level.value), t_prof, w_prof, temp_K, dt_s=dt, output_dt_s=out_dt,
                    drive_torque_limit_Nm=drive_limit, stop_at_limit=stop_at_limit,
                )
                tables[level.value] = r.table
                peaks[level.value] = float(r.table["torque_Nm"].iloc[int(r.table["torque_Nm"].abs().to_numpy().argmax())])
            long = pd.concat([tb.assign(model=name) for name, tb in tables.items()], ignore_index=True)
            files.append(str(write_table(long, out / "rig_models.csv")))
            if not no_figure:
                fig = models_figure(tables, f"shear torque by model level: {dev_name}, fluid {flu_name}")
                files.append(str(save_figure(fig, out / "rig_models.png")))
            summary["peak_torque_by_model_Nm"] = peaks
        summary["files"] = files
        if fmt is Format.json:
            print_json(summary)
            return
        edge = ("no edge contact" if summary["edge_contact_s"] is None
                else f"edge contact from {summary['edge_contact_s']:.2f} s")
        hump = "no hump" if summary["hump_onset_s"] is None else f"hump from {summary['hump_onset_s']:.2f} s"
        typer.echo(
            f"{dev_name}/{flu_name} {model.value}: peak torque {summary['peak_torque_Nm']:.1f} N m, first "
            f"reached at {summary['peak_torque_time_s']:.1f} s, core {summary['final_core_temp_C']:.1f} C at the end, "
            f"max pressure {summary['max_pressure_Pa'] / 1e5:.2f} bar, {edge}, {hump}"
            + (f", {len(events)} limit event(s)" if events else "")
        )
        for f in files:
            print(f"wrote {f}", file=sys.stderr)
