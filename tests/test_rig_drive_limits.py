"""The rig's drive model, step control and guard rails (limit events)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.config import load_device, load_fluid
from awdcli.manoeuvres.rig_profile import parse_segments
from awdcli.sim.rig import _drive_speed, run_rig
from awdcli.visco.hump import xi_stop
from awdcli.visco.params import from_config
from awdcli.visco.unit import N_UNIT_CHANNELS, N_UNIT_STATE, X_HOUSING_K, X_MODE, X_PLATE, evaluate, initial_state

runner = CliRunner()


@pytest.fixture(scope="module")
def vc_lift():
    """VC with the centring lift: in the hump mode its torque falls with speed above about 4 rad/s."""
    return from_config(load_device("vc"), load_fluid("vc"), centring_lift=True, vapour_pressure_Pa=101325.0,
                       linear_expansion=False)


def _hump_state(p):
    x = initial_state(p, 210.64 + 273.15)
    x[X_HOUSING_K] = 169.0 + 273.15
    x[X_MODE] = 1.0
    x[X_PLATE] = xi_stop(p)
    return x


def _torque(w, x, p):
    return evaluate(w, x, p)[0]


def test_drive_speed_takes_the_stable_root_of_a_non_monotone_curve(vc_lift):
    p, x = vc_lift, _hump_state(vc_lift)
    # the curve: far above the limit at 4 rad/s, below it at 12 rad/s
    limit = 600.0
    assert _torque(4.0, x, p) > 5 * limit and _torque(12.0, x, p) < limit
    dx, ch = np.zeros(N_UNIT_STATE), np.zeros(N_UNIT_CHANNELS)
    # accelerating from rest towards 12 rad/s the drive stalls at the lower edge of the band
    w1 = _drive_speed(12.0, 0.0, x, p, limit, dx, ch)
    assert 0.0 < w1 < 1.0
    assert _torque(w1, x, p) == pytest.approx(limit, rel=1e-6)
    assert _torque(1.01 * w1, x, p) > limit  # torque rises with speed there: stable
    # inside the band it falls to the same edge; above the band it holds its set speed
    assert _drive_speed(12.0, 6.0, x, p, limit, dx, ch) == pytest.approx(w1, rel=1e-6)
    assert _drive_speed(12.0, 12.0, x, p, limit, dx, ch) == 12.0
    # decelerating into the band from above, it falls through to the lower edge
    assert _drive_speed(6.0, 12.0, x, p, limit, dx, ch) == pytest.approx(w1, rel=1e-6)
    assert _drive_speed(-12.0, 0.0, x, p, limit, dx, ch) == pytest.approx(-w1, rel=1e-6)


def test_drive_limited_hump_shows_what_was_integrated(vc_lift):
    # hot start: the voids are filled, the unit humps during the ramp; the drive (limit 600 N m)
    # stalls below the band and stays there, though above the band the unit would take less
    t, w = parse_segments("ramp:100:2,hold:3")
    r = run_rig(vc_lift, t, w, 212.0 + 273.15, output_dt_s=1e-3, drive_torque_limit_Nm=600.0)
    tb = r.table
    assert r.meta["hump_onset_s"] is not None
    late = tb[tb["time_s"] > 2.5]
    assert (late["speed_diff_rpm"] < 10.0).all()
    assert np.allclose(late["torque_Nm"], 600.0, rtol=1e-6)
    power = tb["torque_Nm"].to_numpy() * tb["speed_diff_rpm"].to_numpy() * np.pi / 30.0
    shown = np.trapezoid(power, tb["time_s"].to_numpy())
    assert shown == pytest.approx(r.work_J, rel=0.01)
    assert r.stored_J + r.heat_out_J == pytest.approx(r.work_J, rel=0.01)


def test_step_control_converges_at_5000_rpm(vc_lift):
    t, w = parse_segments("ramp:5000:1,hold:1")
    fine = run_rig(vc_lift, t, w, 299.15, output_dt_s=0.01, dt_s=5e-5).table
    r = run_rig(vc_lift, t, w, 299.15, output_dt_s=0.01)
    assert r.meta["converged"] and r.meta["max_substeps"] > 1
    tb = r.table
    assert np.max(np.abs(tb["torque_Nm"] - fine["torque_Nm"])) < 0.01 * fine["torque_Nm"].abs().max()
    assert np.max(np.abs(tb["plate_position"] - fine["plate_position"])) < 0.01


def test_limit_events_are_recorded_and_can_stop_the_run():
    p = from_config(load_device("vc"), load_fluid("vc"), max_temp_K=120.0 + 273.15, max_pressure_Pa=3.0e5)
    t, w = parse_segments("ramp:100:10,hold:30")
    r = run_rig(p, t, w, 299.15)
    ev = {e["quantity"]: e for e in r.meta["events"]}
    assert set(ev) == {"core_temp_C", "pressure_Pa"}
    assert ev["core_temp_C"]["value"] > 120.0 == ev["core_temp_C"]["limit"]
    assert ev["pressure_Pa"]["value"] > 3.0e5 == ev["pressure_Pa"]["limit"]
    tb = r.table.set_index("time_s")
    t_T = ev["core_temp_C"]["time_s"]
    assert tb["core_temp_C"].loc[: t_T - 0.05].max() <= 120.0 < tb["core_temp_C"].iloc[-1]
    first = min(e["time_s"] for e in r.meta["events"])
    stopped = run_rig(p, t, w, 299.15, stop_at_limit=True)
    assert stopped.meta["stopped_at_limit"] and len(stopped.meta["events"]) >= 1
    assert stopped.table["time_s"].iloc[-1] == pytest.approx(first, abs=1e-9)
    assert abs(stopped.stored_J + stopped.heat_out_J - stopped.work_J) < 0.01 * stopped.work_J
    quiet = run_rig(from_config(load_device("lsd2"), load_fluid("lsd2")), *parse_segments("ramp:50:2"), 299.15)
    assert quiet.meta["events"] == []


def test_cli_reports_limit_events_and_stops(tmp_path):
    fluid = tmp_path / "cool.yaml"
    fluid.write_text("kind: fluid\nbase: vc\nname: cool\nmax_service_temp_C: 60.0\n")
    args = ["rig", "--device", "vc", "--fluid", str(fluid), "--profile", "ramp:100:10,hold:10", "--no-figure",
            "--format", "json"]
    res = runner.invoke(app, [*args, "--out", str(tmp_path / "a")])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["limits_exceeded"] and data["limits"]["max_service_temp_C"] == 60.0
    ev = [e for e in data["events"] if e["quantity"] == "core_temp_C"]
    assert len(ev) == 1 and ev[0]["value"] > 60.0
    assert "warning: core_temp_C" in res.stderr
    table = pd.read_csv(tmp_path / "a" / "events.csv")
    assert list(table.columns) == ["time_s", "quantity", "value", "limit"] and "core_temp_C" in set(table["quantity"])
    res = runner.invoke(app, [*args, "--stop-at-limit", "--out", str(tmp_path / "b")])
    data = json.loads(res.stdout)
    assert data["stopped_at_limit"]
    tb = pd.read_csv(tmp_path / "b" / "rig.csv")
    assert tb["time_s"].iloc[-1] == pytest.approx(min(e["time_s"] for e in data["events"]))


def test_reverse_rotation_reports_the_signed_peak(tmp_path):
    res = runner.invoke(app, ["rig", "--profile", "ramp:-60:2", "--centring-lift", "--no-figure", "--format", "json",
                              "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    tb = pd.read_csv(tmp_path / "rig.csv")
    assert data["peak_torque_Nm"] < 0.0
    assert data["peak_torque_Nm"] == pytest.approx(tb["torque_Nm"].min())


def test_compare_models_honours_stop_at_limit(tmp_path):
    fluid = tmp_path / "cool.yaml"
    fluid.write_text("kind: fluid\nbase: vc\nname: cool\nmax_service_temp_C: 60.0\n")
    res = runner.invoke(app, ["rig", "--device", "vc", "--fluid", str(fluid), "--profile", "ramp:100:10,hold:10",
                              "--no-figure", "--format", "json", "--compare-models", "--stop-at-limit",
                              "--out", str(tmp_path / "c")])
    assert res.exit_code == 0, res.output
    long = pd.read_csv(tmp_path / "c" / "rig_models.csv")
    end = long.groupby("model")["time_s"].max()
    hottest = long.groupby("model")["core_temp_C"].max()
    # the heated levels stop where their core passes 60 C; the isothermal ones run to the end
    for level in ("adiabatic", "full"):
        assert end[level] < 20.0 and 60.0 < hottest[level] < 61.0
    assert end["newtonian"] == end["isothermal"] == pytest.approx(20.0)


def test_cli_adiabatic_drum_option(tmp_path):
    args = ["rig", "--model", "adiabatic", "--profile", "ramp:100:10", "--no-figure", "--format", "json"]
    core = {}
    for flag in (False, True):
        res = runner.invoke(app, [*args, *(["--adiabatic-drum"] if flag else []), "--out", str(tmp_path / str(flag))])
        assert res.exit_code == 0, res.output
        data = json.loads(res.stdout)
        assert data["adiabatic_drum"] is flag and abs(data["energy_balance_error"]) < 1e-9
        core[flag] = data["final_core_temp_C"] - 26.0
    # 1029.8 against 138.7 J/K (LSD II): the drum slows the heating several times
    assert 4.0 < core[False] / core[True] < 9.0
