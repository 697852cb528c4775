"""Vehicle runs: visco-lock limit events from the output channels, and the summary column."""

from __future__ import annotations

import pandas as pd
import pytest

from awdcli.config import load_device, load_fluid
from awdcli.sim.limits import describe_limit_events, unit_limit_events
from awdcli.visco.params import from_config


def test_first_sample_above_each_limit_is_an_event():
    up = from_config(load_device("vc"), load_fluid("vc"), max_temp_K=150.0 + 273.15, max_pressure_Pa=20e5)
    ch = pd.DataFrame({
        "time_s": [0.0, 1.0, 2.0, 3.0],
        "device_core_temp_centre_C": [100.0, 149.0, 151.0, 170.0],
        "device_pressure_centre_Pa": [1e5, 1e5, 1e5, 1e5],
        "device_core_temp_rear_C": [20.0, 20.0, 20.0, 20.0],
        "device_pressure_rear_Pa": [1e5, 25e5, 30e5, 1e5],
    })
    ev = unit_limit_events(ch, ("centre", "rear"), (up, up))
    assert ev == [
        {"time_s": 1.0, "quantity": "device_pressure_rear_Pa", "value": 25e5, "limit": 20e5},
        {"time_s": 2.0, "quantity": "device_core_temp_centre_C", "value": 151.0, "limit": pytest.approx(150.0)},
    ]
    assert unit_limit_events(ch, ("centre",), None) == []
    text = describe_limit_events(ev)
    assert "device_pressure_rear_Pa" in text and "2.00 s" in text
    assert describe_limit_events([]) == ""


def test_summary_table_has_a_limit_events_column():
    from types import SimpleNamespace

    from awdcli.study.runner import CaseOutcome
    from awdcli.study.tables import summary_table

    ev = [{"time_s": 4.0, "quantity": "device_core_temp_centre_C", "value": 260.0, "limit": 250.0}]
    study = SimpleNamespace(spec=SimpleNamespace(matrix={}),
                            cases=[SimpleNamespace(case_id="a", varied={}, descriptors={}, case_hash="0" * 16),
                                   SimpleNamespace(case_id="b", varied={}, descriptors={}, case_hash="1" * 16)])
    outs = [CaseOutcome("a", "0" * 16, "ok", meta={"limit_events": ev}), CaseOutcome("b", "1" * 16, "ok")]
    df = summary_table(study, outs)
    assert "device_core_temp_centre_C 260 above 250 at 4.00 s" == df.loc[0, "limit_events"]
    assert df.loc[1, "limit_events"] == ""


def test_vehicle_run_records_limit_events_and_can_stop(tmp_path):
    from awdcli.config import load_case
    from awdcli.manoeuvres.simulate import run_case

    fluid = tmp_path / "touchy.yaml"
    fluid.write_text("kind: fluid\nbase: vc\nname: touchy\nmax_service_temp_C: 20.001\n")
    doc = {
        "vehicle": "defender110", "soil": "clay", "layout": "O-VC-O", "fluids": {"centre": str(fluid)},
        "manoeuvre": {"type": "acceleration", "duration_s": 0.6, "initial_speed_kmh": 20.0},
        "solver": {"method": "rk4", "output_step_s": 0.05},
    }
    r = run_case(load_case(doc))
    ev = r.meta["limit_events"]
    assert [e["quantity"] for e in ev] == ["device_core_temp_centre_C"]
    assert ev[0]["value"] > 20.001 and ev[0]["limit"] == pytest.approx(20.001)
    first = r.channels.loc[r.channels["device_core_temp_centre_C"] > 20.001, "time_s"].iloc[0]
    assert ev[0]["time_s"] == first < 0.6
    # the void channel that tells the hump onset from edge contact: the unit's free void at
    # its core temperature (VC: 14 % of the housing at filling, positive until 205 C)
    from awdcli.metrics import MetricContext
    from awdcli.metrics.devices import device_metrics
    from awdcli.visco.pressure import free_void_fraction

    up = from_config(load_device("vc"), load_fluid("vc"))
    ch = r.channels
    core_K = ch["device_core_temp_centre_C"].to_numpy() + 273.15
    expect = [free_void_fraction(float(t), up) for t in core_K]
    assert ch["device_free_void_fraction_centre"].to_numpy() == pytest.approx(expect, rel=1e-9)
    m = device_metrics(ch, MetricContext())
    assert "edge_contact_time_centre_s" in m and m["hump_onset_time_centre_s"] != m["hump_onset_time_centre_s"]
    doc["solver"]["stop_at_limit"] = True
    s = run_case(load_case(doc))
    assert s.meta["terminated"] == "device limit reached"
    assert s.channels["time_s"].iloc[-1] == pytest.approx(first)


def limit_run_case(case):
    """The toy case runner of the study tests, with a limit event at 16 km/h."""
    from test_study_runners import _get, toy_run_case

    res = toy_run_case(case)
    if float(_get(case, "manoeuvre", "speed_kmh") or 15.0) == 16.0:
        res.meta["limit_events"] = [{"time_s": 2.5, "quantity": "device_pressure_centre_Pa", "value": 1.2e7,
                                     "limit": 1.0e7}]
    return res


def test_study_marks_the_case_and_warns(tmp_path, capsys):
    import shutil
    from pathlib import Path

    from awdcli.study.engine import run_study
    from awdcli.study.executors import SerialExecutor
    from awdcli.study.load import prepare_study_file

    root = Path(__file__).resolve().parents[1]
    shutil.copy(root / "soils" / "clay.yaml", tmp_path / "mysoil.yaml")
    p = tmp_path / "study.yaml"
    p.write_text("kind: study\nname: toy\nbase:\n  vehicle: defender110\n  soil: mysoil.yaml\n  layout: O-L-O\n"
                 "  manoeuvre: {type: drawbar_pull}\nmatrix:\n  manoeuvre.speed_kmh: [15, 16]\n")
    st = prepare_study_file(p, runner="test_sim_limits:limit_run_case")
    res = run_study(st, tmp_path / "out", SerialExecutor(), progress=False, figures=False)
    s = res.summary.set_index("case_id")
    marked = s["limit_events"]
    assert marked.str.contains("device_pressure_centre_Pa").sum() == 1 and (marked == "").sum() == 1
    err = capsys.readouterr().err
    assert "warning: case" in err and "device_pressure_centre_Pa 1.2e+07 above 1e+07 at 2.50 s" in err
