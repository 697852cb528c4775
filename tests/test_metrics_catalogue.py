"""The metric catalogue (``awdcli list metrics``): generated from the registry, every metric
with its unit and description, and every metric the evaluation functions produce listed."""

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from awdcli.cli.app import app
from awdcli.metrics import MetricContext
from awdcli.metrics.registry import GROUPS, catalogue, unit_of

from test_study_runners import synthetic_drawbar, synthetic_ramp_steer

ROOT = Path(__file__).resolve().parents[1]


def test_every_registered_metric_has_a_unit_and_a_description():
    infos = [m for g in GROUPS.values() for m in g.metrics]
    assert len(infos) > 30
    for m in infos:
        assert m.description.strip() and len(m.description) > 10, m.name
        assert m.unit.strip(), m.name
        example = m.name.replace("{V}", "50").replace("{G}", "2").replace("{pos}", "centre") \
            .replace("{axle}", "front").replace("{wheel}", "FL").replace("{x}", "4") \
            .replace("{kind}", "motion").replace("{bound}", "min").replace("{cause}", "speed_loss")
        assert re.fullmatch(m.pattern, example), f"{m.name}: its pattern does not match its own name"
        assert unit_of(example) == m.unit, f"{m.name}: unit {m.unit!r} but the name says {unit_of(example)!r}"


def _acceleration() -> pd.DataFrame:
    t = np.linspace(0, 20, 401)
    v = np.minimum(3.0 * t, 55.0)
    return pd.DataFrame({"time_s": t, "speed_kmh": v, "ax_mps2": np.gradient(v / 3.6, t),
                         "gear": np.where(t < 8, 1, 2)})


def _devices() -> pd.DataFrame:
    from awdcli.metrics.devices import hump_mode_value

    t = np.linspace(0, 10, 201)
    return pd.DataFrame({"time_s": t, "device_torque_centre_Nm": 40 * t, "device_core_temp_centre_C": 25 + t,
                         "device_housing_temp_centre_C": 25 + 0.5 * t, "device_pressure_centre_Pa": 1e5 + 1e3 * t,
                         "device_mode_centre": np.where(t > 6, hump_mode_value(), 0.0),
                         "device_free_void_fraction_centre": 0.14 - 0.02 * t,
                         "shaft_torque_front_prop_Nm": 100 * np.sin(t), "shaft_torque_rear_prop_Nm": -50 * np.ones_like(t)})


@pytest.mark.parametrize("groups, channels", [
    (("traction", "efficiency"), lambda: synthetic_drawbar(1500.0, 15.0)),
    (("handling",), lambda: synthetic_ramp_steer(2.0, 40.0)),
    (("acceleration",), _acceleration),
    (("devices",), _devices),
])
def test_every_produced_metric_is_in_the_catalogue_with_its_unit(groups, channels):
    ch = channels()
    names = {e["name"]: e for e in catalogue()}
    ctx = MetricContext(wheelbase_m=2.794)
    for g in groups:
        produced = GROUPS[g].func(ch, ctx)
        assert produced
        for metric in produced:
            infos = [m for m in GROUPS[g].metrics if re.fullmatch(m.pattern, metric)]
            assert infos, f"{g} produces {metric}, which its registry entry does not list"
            assert infos[0].name in names and names[infos[0].name]["unit"] == unit_of(metric)


def test_list_metrics_json_and_text():
    res = CliRunner().invoke(app, ["list", "metrics", "--format", "json"])
    assert res.exit_code == 0, res.output
    entries = json.loads(res.stdout)
    assert [e["name"] for e in entries] == [e["name"] for e in catalogue()]
    registered = {m.name for g in GROUPS.values() for m in g.metrics}
    assert {e["name"] for e in entries} == registered
    by = {e["name"]: e for e in entries}
    assert by["max_drawbar_pull_N"]["unit"] == "N" and by["max_drawbar_pull_N"]["manoeuvres"] == ["drawbar_pull"]
    assert by["time_to_{V}kmh_s"]["manoeuvres"] == ["acceleration"]
    assert set(by["peak_yaw_rate_degps"]["manoeuvres"]) == {"step_steer", "lane_change"}
    assert "custom" in by["wind_up_torque_Nm"]["manoeuvres"]
    text = CliRunner().invoke(app, ["list", "metrics"])
    lines = text.stdout.splitlines()
    assert len(lines) == len(entries)
    assert re.match(r"max_drawbar_pull_N +\[N\] +largest drawbar pull", lines[0])


def test_readme_points_to_the_metric_list():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "awdcli list metrics" in readme


def test_a_metric_of_two_groups_comes_from_the_manoeuvres_own_group():
    """``peak_lateral_acceleration_mps2`` is computed by the step-steer group (signed, from its
    step response) and by the lane-change group (largest magnitude): a lane change rated on it
    must get the lane change's value, not a step response of a double triangle."""
    from awdcli.metrics.registry import compute_metrics, parse_request

    t = np.linspace(0.0, 18.0, 1801)
    steer = np.where(t < 4, 0.0, np.sin(2 * np.pi * (t - 4) / 4.0)) * (t < 8)
    ay = -1.2 * np.sin(2 * np.pi * (np.clip(t, 4.2, None) - 4.2) / 4.0) * ((t > 4.2) & (t < 8.2))
    ay[t > 10] = -0.2  # a small offset at the end: a step response would read it as the steady state
    ch = pd.DataFrame({"time_s": t, "steer_deg": steer, "yaw_rate_radps": 0.05 * steer, "ay_mps2": ay,
                       "speed_kmh": 60.0 + 0 * t})
    ctx = MetricContext(wheelbase_m=2.8, mass_kg=2950.0, drag_factor_N_per_mps2=1.0)
    for entries in (["lane_change", "peak_lateral_acceleration_mps2"], ["peak_lateral_acceleration_mps2"],
                    ["max_lateral_offset_m", "peak_lateral_acceleration_mps2"]):
        req = parse_request(entries, "lane_change")
        assert req.group_for("peak_lateral_acceleration_mps2") == "lane_change"
        values, _ = compute_metrics(ch, ctx, req)
        assert values["peak_lateral_acceleration_mps2"] > 1.0, entries
    # a step steer keeps its own
    assert parse_request(["peak_lateral_acceleration_mps2"], "step_steer").group_for(
        "peak_lateral_acceleration_mps2") == "step_steer"
