"""`awdcli rig`: outputs, options, error contract, subprocess run."""

from __future__ import annotations

import json
import subprocess
import sys

import pandas as pd
import pytest
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.sim.rig import RIG_COLUMNS

runner = CliRunner()


def test_default_run_writes_table_and_figure(tmp_path):
    res = runner.invoke(app, ["rig", "--device", "lsd2", "--fluid", "lsd2", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    tb = pd.read_csv(tmp_path / "rig.csv")
    assert list(tb.columns) == list(RIG_COLUMNS) == [
        "time_s", "speed_diff_rpm", "torque_Nm", "viscous_torque_Nm", "coulomb_torque_Nm", "core_temp_C",
        "housing_temp_C", "pressure_Pa", "air_volume_fraction", "free_void_fraction", "plate_position",
        "tab_twist_rad", "mode",
    ]
    assert tb["core_temp_C"].iloc[0] == pytest.approx(26.0)  # default --temperature
    assert tb["time_s"].iloc[-1] == pytest.approx(45.0)
    assert tb["speed_diff_rpm"].max() == pytest.approx(100.0)
    assert tb["speed_diff_rpm"].iloc[-1] == pytest.approx(0.0, abs=1e-9)
    assert (tmp_path / "rig.png").stat().st_size > 10_000
    # eq. 5.58 alone: the plates reach the stop (edge contact), but the voids do not fill (no hump)
    assert "peak torque" in res.stdout and "edge contact from" in res.stdout and "no hump" in res.stdout
    res = runner.invoke(app, ["rig", "--centring-lift", "--no-figure", "--out", str(tmp_path / "lift")])
    assert res.exit_code == 0, res.output
    assert "no edge contact" in res.stdout and "no hump" in res.stdout


def test_json_compare_models_profile_and_temperature(tmp_path):
    res = runner.invoke(
        app,
        ["rig", "--device", "lsd2", "--profile", "ramp:100:10", "--temperature", "80", "--compare-models",
         "--format", "json", "--out", str(tmp_path), "--no-figure"],
    )
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["initial_temp_C"] == 80.0 and data["duration_s"] == 10.0
    peaks = data["peak_torque_by_model_Nm"]
    assert peaks["newtonian"] > peaks["isothermal"] > peaks["adiabatic"]
    assert abs(data["energy_balance_error"]) < 0.01
    tb = pd.read_csv(tmp_path / "rig.csv")
    assert tb["core_temp_C"].iloc[0] == pytest.approx(80.0) and tb["housing_temp_C"].iloc[0] == pytest.approx(80.0)
    assert data["peak_torque_Nm"] == pytest.approx(tb["torque_Nm"].max())
    # eq. 5.58 alone: the plates touch within the ramp, the voids (220 C) do not fill
    touching = tb.loc[tb["mode"] == 1, "time_s"]
    assert data["edge_contact_s"] == pytest.approx(touching.iloc[0]) and data["hump_onset_s"] is None
    models = pd.read_csv(tmp_path / "rig_models.csv")
    assert sorted(models["model"].unique()) == ["adiabatic", "full", "isothermal", "newtonian"]
    assert not (tmp_path / "rig.png").exists()


def test_csv_profile_and_model_option(tmp_path):
    prof = tmp_path / "prof.csv"
    prof.write_text("time_s,speed_rpm\n0,0\n2,50\n4,50\n")
    res = runner.invoke(app, ["rig", "--profile", str(prof), "--model", "isothermal", "--out", str(tmp_path / "o"),
                              "--no-figure", "--format", "json"])
    assert res.exit_code == 0, res.output
    tb = pd.read_csv(tmp_path / "o" / "rig.csv")
    assert tb["time_s"].iloc[-1] == pytest.approx(4.0)
    assert tb["core_temp_C"].nunique() == 1  # isothermal level


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--device", "nosuch"], "nosuch"),
        (["--profile", "ramp:100"], "profile"),
        (["--profile", "hold:-3"], "duration"),
        (["--temperature", "-300"], "temperature"),
        (["--dt", "0.5"], "dt"),
        (["--profile", "missing_file.csv"], "missing_file.csv"),
    ],
)
def test_error_contract(tmp_path, args, needle):
    res = runner.invoke(app, ["rig", "--out", str(tmp_path), *args])
    assert res.exit_code == 2
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: ") and needle in lines[0]
    assert "Traceback" not in res.output


def test_bad_csv_profile_columns(tmp_path):
    prof = tmp_path / "p.csv"
    prof.write_text("t,rpm\n0,0\n1,10\n")
    res = runner.invoke(app, ["rig", "--profile", str(prof), "--out", str(tmp_path)])
    assert res.exit_code == 2 and "time_s" in res.stderr


def test_subprocess_run(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "awdcli", "rig", "--profile", "ramp:60:3", "--out", str(tmp_path), "--no-figure",
         "--format", "json"],
        capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["duration_s"] == 3.0
    assert (tmp_path / "rig.csv").exists()
    bad = subprocess.run([sys.executable, "-m", "awdcli", "rig", "--model", "bogus"], capture_output=True, text=True)
    assert bad.returncode == 2
