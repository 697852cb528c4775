"""Acceleration and device criteria, ratings, registry: hand calculations."""

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings, strategies as st

from awdcli.metrics import MetricContext, compute_metrics, parse_request, rate
from awdcli.metrics import acceleration, devices


def accel_history(a1=3.0, a2=1.5, t_shift=3.0, n=1001, T=10.0):
    t = np.linspace(0, T, n)
    v = np.where(t < t_shift, a1 * t, a1 * t_shift + a2 * (t - t_shift))
    ax = np.where(t < t_shift, a1, a2)
    gear = np.where(t < t_shift, 1, 2)
    return pd.DataFrame({"time_s": t, "speed_kmh": v * 3.6, "ax_mps2": ax, "gear": gear})


def test_time_and_distance_to_speed_closed_form():
    m = acceleration.acceleration_metrics(accel_history(), MetricContext(smooth_s=0.0))
    # 20 km/h = 5.556 m/s reached in gear 1 at 5.556/3 = 1.8519 s, distance a t^2 / 2 = 5.144 m
    assert m["time_to_20kmh_s"] == pytest.approx(20 / 3.6 / 3.0, rel=1e-6)
    assert m["distance_to_20kmh_m"] == pytest.approx(0.5 * 3.0 * (20 / 3.6 / 3.0) ** 2, rel=1e-3)
    # 40 km/h = 11.111 m/s: gear 2 from 9 m/s at 3 s -> t = 3 + 2.111/1.5 = 4.4074 s
    t40 = 3 + (40 / 3.6 - 9.0) / 1.5
    assert m["time_to_40kmh_s"] == pytest.approx(t40, rel=1e-6)
    d40 = 0.5 * 3 * 9 + 9 * (t40 - 3) + 0.5 * 1.5 * (t40 - 3) ** 2
    assert m["distance_to_40kmh_m"] == pytest.approx(d40, rel=1e-4)
    # never reached: 60 km/h (max 19.5 m/s = 70.2 km/h reached, so 80 is the unreached one)
    assert m["max_speed_kmh"] == pytest.approx((9 + 1.5 * 7) * 3.6)
    assert m["max_acceleration_mps2"] == 3.0
    assert m["max_acceleration_gear2_mps2"] == 1.5
    assert m["max_speed_gear1_kmh"] == pytest.approx(3.0 * 2.99 * 3.6)


def test_unreached_speed_is_nan():
    m = acceleration.acceleration_metrics(accel_history(), MetricContext(speeds_kmh=(80.0,)))
    assert math.isnan(m["time_to_80kmh_s"]) and math.isnan(m["distance_to_80kmh_m"])


@settings(max_examples=30, deadline=None)
@given(a=st.floats(0.5, 5.0), f=st.floats(1.05, 2.0))
def test_stronger_acceleration_sooner(a, f):
    ctx = MetricContext(speeds_kmh=(30.0,), smooth_s=0.0)
    slow = acceleration.acceleration_metrics(accel_history(a, a, n=401, T=30), ctx)
    fast = acceleration.acceleration_metrics(accel_history(a * f, a * f, n=401, T=30), ctx)
    assert fast["time_to_30kmh_s"] < slow["time_to_30kmh_s"]


def test_wind_up_torque_circulating_part():
    ch = pd.DataFrame({"time_s": [0.0, 1.0, 2.0],
                       "shaft_torque_front_prop_Nm": [100.0, -50.0, 200.0],
                       "shaft_torque_rear_prop_Nm": [-80.0, 60.0, 100.0]})
    np.testing.assert_allclose(devices.wind_up_torque(ch), [80.0, 50.0, 0.0])
    assert devices.device_metrics(ch, MetricContext())["wind_up_torque_Nm"] == 80.0


def test_device_maxima():
    ch = pd.DataFrame({"time_s": [0.0, 1.0, 2.0],
                       "device_torque_centre_Nm": [10.0, -300.0, 50.0],
                       "device_core_temp_centre_C": [25.0, 80.0, 60.0]})
    m = devices.device_metrics(ch, MetricContext())
    assert m == {"max_device_torque_centre_Nm": 300.0, "max_device_core_temp_centre_C": 80.0}


def test_rating_against_reference_per_group():
    s = pd.DataFrame({
        "case_id": ["c1", "c2", "c3", "l1", "l2"],
        "soil": ["clay", "clay", "clay", "loam", "loam"],
        "layout": ["O-L-O", "O-O-O", "FWD", "O-L-O", "O-O-O"],
        "max_drawbar_pull_N": [16000.0, 12000.0, 8000.0, 8000.0, 6000.0],
    })
    r = rate(s, "max_drawbar_pull_N", {"layout": "O-L-O"}, ["soil"])
    pct = dict(zip(r["case_id"], r["rating_pct"]))
    assert pct == {"c1": 100.0, "c2": 75.0, "c3": 50.0, "l1": 100.0, "l2": 75.0}
    assert set(r["reference_case_id"]) == {"c1", "l1"}
    r2 = rate(s, "max_drawbar_pull_N", "c1")
    assert dict(zip(r2["case_id"], r2["rating_pct"]))["l2"] == pytest.approx(37.5)


@settings(max_examples=200, deadline=None)
@given(st.floats(1e-300, 1e300) | st.floats(-1e300, -1e-300))
def test_reference_rates_exactly_100(value):
    # the reference case (and any case equal to it) is rated exactly 100 %, not 99.999...
    s = pd.DataFrame({"case_id": ["ref", "same"], "layout": ["O-L-O", "O-O-O"], "m_N": [value, value]})
    assert set(rate(s, "m_N", {"layout": "O-L-O"})["rating_pct"]) == {100.0}


def test_rating_without_reference_in_group_is_nan():
    s = pd.DataFrame({"case_id": ["a", "b"], "soil": ["clay", "sand"],
                      "layout": ["O-L-O", "O-O-O"], "m_N": [10.0, 5.0]})
    r = rate(s, "m_N", {"layout": "O-L-O"}, ["soil"])
    assert math.isnan(r.loc[r.case_id == "b", "rating_pct"].item())
    with pytest.raises(KeyError):
        rate(s, "nope", {"layout": "O-L-O"})


def test_registry_defaults_and_single_metrics():
    req = parse_request(None, "drawbar_pull")
    assert req.groups == ("traction", "efficiency", "devices")
    req = parse_request(["time_to_35kmh_s", "max_speed_kmh"], "acceleration")
    vals, notes = compute_metrics(accel_history(), MetricContext(smooth_s=0), req)
    assert set(vals) == {"time_to_35kmh_s", "max_speed_kmh"}
    assert vals["time_to_35kmh_s"] == pytest.approx(3 + (35 / 3.6 - 9) / 1.5, rel=1e-6)
    with pytest.raises(ValueError, match="unknown metric"):
        parse_request(["max_fun_N"], "acceleration")


def test_registry_notes_missing_channels():
    req = parse_request(["traction", "acceleration"], "acceleration")
    vals, notes = compute_metrics(accel_history(), MetricContext(), req)
    assert "max_speed_kmh" in vals and "max_drawbar_pull_N" not in vals
    assert any("traction" in n and "missing" in n for n in notes)


def test_edge_contact_and_hump_onset_are_separate_events():
    from awdcli.visco.unit import MODE_HUMP, MODE_SHEAR

    # contact at 1.0 s while air voids remain (edge contact); the voids fill at 2.0 s (hump)
    ch = pd.DataFrame({"time_s": [0.0, 0.5, 1.0, 1.5, 2.0, 2.5],
                       "device_torque_centre_Nm": [1.0, 2.0, 50.0, 60.0, 900.0, 5000.0],
                       "device_mode_centre": [MODE_SHEAR, MODE_SHEAR, MODE_HUMP, MODE_HUMP, MODE_HUMP, MODE_HUMP],
                       "device_free_void_fraction_centre": [0.14, 0.13, 0.1, 0.02, 0.0, -0.01]})
    m = devices.device_metrics(ch, MetricContext())
    assert m["edge_contact_time_centre_s"] == 1.0 and m["hump_onset_time_centre_s"] == 2.0
    # voids filled without contact: no hump
    ch2 = ch.assign(device_mode_centre=[MODE_SHEAR] * 6)
    m = devices.device_metrics(ch2, MetricContext())
    assert math.isnan(m["edge_contact_time_centre_s"]) and math.isnan(m["hump_onset_time_centre_s"])
    # contact only after the voids filled: both events on the same sample
    ch3 = ch.assign(device_mode_centre=[MODE_SHEAR] * 5 + [MODE_HUMP])
    m = devices.device_metrics(ch3, MetricContext())
    assert m["edge_contact_time_centre_s"] == m["hump_onset_time_centre_s"] == 2.5
    # without the void channel the hump onset cannot be told from edge contact: none
    m = devices.device_metrics(ch.drop(columns="device_free_void_fraction_centre"), MetricContext())
    assert m["edge_contact_time_centre_s"] == 1.0 and math.isnan(m["hump_onset_time_centre_s"])


def test_degenerate_history_gives_notes_not_errors():
    ch = accel_history().iloc[:0]
    vals, notes = compute_metrics(ch, MetricContext(), parse_request(["acceleration"], "acceleration"))
    assert vals == {} and notes and "not computable" in notes[0]


CHANNELS = ["time_s", "vx_mps", "vy_mps", "speed_kmh", "ax_mps2", "ay_mps2", "steer_deg", "yaw_rate_radps",
            "gear", "input_power_W", "y_m",
            *[f"{q}_{w}{u}" for w in ("FL", "FR", "RL", "RR")
              for q, u in (("Fx", "_N"), ("slip", ""), ("drive_torque", "_Nm"), ("omega", "_radps"))]]


@settings(max_examples=30, deadline=None)
@given(n=st.integers(0, 40), seed=st.integers(0, 10_000), nan_frac=st.floats(0, 0.5))
def test_any_time_history_gives_numbers_or_notes_never_an_exception(n, seed, nan_frac):
    rng = np.random.default_rng(seed)
    data = {c: rng.normal(0, 10, n) for c in CHANNELS}
    data["time_s"] = np.arange(n) * 0.01
    data["gear"] = rng.integers(1, 5, n).astype(float)
    for c in CHANNELS[1:]:
        data[c][rng.random(n) < nan_frac] = np.nan
    req = parse_request(["traction", "efficiency", "acceleration", "handling", "steady_state", "step_steer",
                         "lane_change", "devices"], "custom")
    vals, notes = compute_metrics(pd.DataFrame(data), MetricContext(wheelbase_m=2.794), req)
    assert all(isinstance(v, float) for v in vals.values())
    assert all(isinstance(x, str) for x in notes)
