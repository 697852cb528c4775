"""Handling criteria against closed forms on synthetic time histories."""

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings, strategies as st

from awdcli.metrics import MetricContext
from awdcli.metrics import handling

L = 2.794  # wheelbase of the library vehicle [m]
G = 9.80665
DEG = 180 / math.pi


def ramp_history(K_deg_per_g=2.0, v_kmh=75.0, n=2001, sign=1.0):
    v = v_kmh / 3.6
    t = np.linspace(0, 20, n)
    ay = np.linspace(0, 4.0, n)
    steer = DEG * L * ay / v**2 + K_deg_per_g * ay / G
    return pd.DataFrame({
        "time_s": t, "steer_deg": sign * steer, "ay_mps2": sign * ay,
        "speed_kmh": np.full(n, v_kmh), "yaw_rate_radps": sign * ay / v,
    })


def test_neutral_steer_line_hand_value():
    # 57.2958 * 2.794 m * 3 m/s^2 / (20.8333 m/s)^2 = 1.10650 deg
    assert handling.neutral_steer_deg(3.0, 75 / 3.6, L) == pytest.approx(1.10650, rel=1e-5)


@pytest.mark.parametrize("K", [-1.5, 0.0, 2.0, 6.0])
def test_understeer_gradient_recovered(K):
    ctx = MetricContext(wheelbase_m=L, smooth_s=0.0)
    assert handling.understeer_gradient(ramp_history(K), ctx) == pytest.approx(K, abs=1e-9)


def test_right_turn_gives_same_gradient_and_max_ay():
    ctx = MetricContext(wheelbase_m=L, smooth_s=0.0)
    m = handling.ramp_steer_metrics(ramp_history(3.0, sign=-1.0), ctx)
    assert m["understeer_gradient_deg_per_g"] == pytest.approx(3.0, abs=1e-9)
    assert m["max_lateral_acceleration_mps2"] == pytest.approx(4.0)


def test_gradient_needs_wheelbase():
    assert math.isnan(handling.understeer_gradient(ramp_history(), MetricContext()))


def test_handling_curve_columns():
    hc = handling.handling_curve(ramp_history(), MetricContext(wheelbase_m=L, smooth_s=0))
    row = hc.iloc[1500]  # ay = 3 m/s^2
    assert row["ay_mps2"] == pytest.approx(3.0)
    assert row["neutral_steer_deg"] == pytest.approx(1.10650, rel=1e-5)
    assert row["steer_deg"] - row["neutral_steer_deg"] == pytest.approx(2.0 * 3 / G)


def first_order_step(tau=0.3, gain=10.0, t0=1.0, n=10001, T=10.0):
    t = np.linspace(0, T, n)
    steer = np.where(t >= t0, 2.0, 0.0)
    yaw_degps = np.where(t >= t0, gain * 2.0 * (1 - np.exp(-(t - t0) / tau)), 0.0)
    return pd.DataFrame({"time_s": t, "steer_deg": steer, "yaw_rate_radps": yaw_degps / DEG,
                         "ay_mps2": yaw_degps / DEG * 60 / 3.6})


def test_step_steer_first_order_closed_forms():
    m = handling.step_steer_metrics(first_order_step(), MetricContext(smooth_s=0.0))
    tau = 0.3
    assert m["yaw_rate_response_time_s"] == pytest.approx(tau * math.log(10), abs=2e-3)
    assert m["yaw_rate_rise_time_s"] == pytest.approx(tau * math.log(9), abs=2e-3)
    assert m["yaw_rate_settling_time_s"] == pytest.approx(tau * math.log(20), abs=2e-3)
    assert m["yaw_rate_overshoot_pct"] == pytest.approx(0.0, abs=1e-6)
    assert m["steady_yaw_rate_degps"] == pytest.approx(20.0, rel=1e-9)
    assert m["yaw_rate_gain_1ps"] == pytest.approx(10.0, rel=1e-9)
    # a_y = r V: 20 deg/s * (60/3.6 m/s) / 57.2958 = 5.8178 m/s^2
    assert m["steady_lateral_acceleration_mps2"] == pytest.approx(5.81776, rel=1e-5)


def test_step_response_second_order_overshoot_and_peak_time():
    zeta, wn = 0.5, 5.0
    t = np.linspace(0, 12, 24001)
    wd = wn * math.sqrt(1 - zeta**2)
    y = 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))
    u = np.ones_like(t)
    r = handling.step_response(t, u, y)
    # overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 16.303 %, peak at pi / wd = 0.72552 s
    assert r["overshoot_pct"] == pytest.approx(16.303, abs=0.01)
    assert r["peak_time_s"] == pytest.approx(math.pi / wd, abs=1e-3)


def test_steady_state_gains_per_speed_plateau():
    t = np.linspace(0, 20, 4001)
    v_kmh = np.where(t < 10, 40.0, 60.0)
    steer = np.full_like(t, 2.0)
    v = v_kmh / 3.6
    yaw = 0.1 * v * (steer / DEG)  # yaw-rate gain 0.1 v [1/s]
    ch = pd.DataFrame({"time_s": t, "steer_deg": steer, "speed_kmh": v_kmh,
                       "yaw_rate_radps": yaw, "ay_mps2": yaw * v})
    m = handling.steady_state_metrics(ch, MetricContext(smooth_s=0.0))
    assert m["yaw_rate_gain_40kmh_1ps"] == pytest.approx(0.1 * 40 / 3.6, rel=1e-6)
    assert m["yaw_rate_gain_60kmh_1ps"] == pytest.approx(0.1 * 60 / 3.6, rel=1e-6)
    assert m["yaw_rate_gain_1ps"] == pytest.approx(0.1 * 60 / 3.6, rel=1e-6)
    # a_y / delta = 0.1 v^2 / 57.2958 per deg at 40 km/h
    assert m["lateral_acceleration_gain_40kmh_mps2_per_deg"] == pytest.approx(0.1 * (40 / 3.6) ** 2 / DEG, rel=1e-6)


def test_lane_change_lag_and_peaks():
    t = np.linspace(0, 18, 3601)
    steer = np.where((t > 2) & (t < 4), 1.0, 0.0) - np.where((t > 4) & (t < 6), 1.0, 0.0)
    yaw_deg = 8.0 * np.interp(t - 0.3, t, steer)
    ch = pd.DataFrame({"time_s": t, "steer_deg": steer, "yaw_rate_radps": yaw_deg / DEG,
                       "ay_mps2": yaw_deg / DEG * 60 / 3.6, "y_m": np.cumsum(yaw_deg) * 0.0,
                       "vx_mps": np.full_like(t, 60 / 3.6), "vy_mps": np.full_like(t, 0.5)})
    m = handling.lane_change_metrics(ch, MetricContext(smooth_s=0.0))
    assert m["yaw_rate_lag_s"] == pytest.approx(0.3, abs=0.006)
    assert m["peak_yaw_rate_degps"] == pytest.approx(8.0)
    assert m["max_sideslip_deg"] == pytest.approx(math.degrees(math.atan(0.5 / (60 / 3.6))))


@settings(max_examples=30, deadline=None)
@given(k1=st.floats(-3, 8), dk=st.floats(0.1, 5))
def test_more_understeer_larger_gradient(k1, dk):
    ctx = MetricContext(wheelbase_m=L, smooth_s=0.0)
    a = handling.understeer_gradient(ramp_history(k1, n=201), ctx)
    b = handling.understeer_gradient(ramp_history(k1 + dk, n=201), ctx)
    assert b > a


@settings(max_examples=25, deadline=None)
@given(tau=st.floats(0.05, 1.0))
def test_slower_vehicle_longer_response(tau):
    ctx = MetricContext(smooth_s=0.0)
    a = handling.step_steer_metrics(first_order_step(tau=tau, n=4001), ctx)
    b = handling.step_steer_metrics(first_order_step(tau=tau * 1.5, n=4001), ctx)
    assert b["yaw_rate_response_time_s"] > a["yaw_rate_response_time_s"]


def test_gradient_ignores_samples_past_the_limit():
    ch = ramp_history(2.0)
    # past the limit the vehicle spins: lateral acceleration falls back while the steer grows
    tail = ch.iloc[-400:].copy()
    tail["time_s"] = tail["time_s"] + 20.0
    tail["ay_mps2"] = np.linspace(4.0, 0.0, 400)
    tail["steer_deg"] = np.linspace(ch["steer_deg"].iloc[-1], 8.0, 400)
    spun = pd.concat([ch, tail], ignore_index=True)
    ctx = MetricContext(wheelbase_m=L, smooth_s=0.0)
    assert handling.understeer_gradient(spun, ctx) == pytest.approx(2.0, abs=1e-9)


def test_plateaus_named_by_target_speed():
    t = np.linspace(0, 20, 4001)
    target = np.where(t < 10, 40.0, 60.0)
    v_kmh = target - 1.4  # the speed controller settles a little below the target
    steer = np.full_like(t, 2.0)
    yaw = 0.1 * (v_kmh / 3.6) * (steer / DEG)
    ch = pd.DataFrame({"time_s": t, "steer_deg": steer, "speed_kmh": v_kmh, "target_speed_kmh": target,
                       "yaw_rate_radps": yaw, "ay_mps2": yaw * v_kmh / 3.6})
    m = handling.steady_state_metrics(ch, MetricContext(smooth_s=0.0))
    assert m["yaw_rate_gain_40kmh_1ps"] == pytest.approx(0.1 * 38.6 / 3.6, rel=1e-6)
    assert "yaw_rate_gain_39kmh_1ps" not in m


def sliding_history(K_deg_per_g=2.0, v_kmh=40.0, n_lin=1201, n_tail=800):
    """A ramp steer with a clean linear part (a_y 0 -> 3 m/s^2, constant speed, steady turn)
    followed by a sliding tail: the rear slip angle runs past 10 deg, the speed falls from 40
    to 35 km/h, the lateral acceleration dips back into the fitted range and then reaches its
    maximum of 3.5 m/s^2, while the steer grows fast and the vehicle is no longer in a steady
    turn (sideslip growing)."""
    v = v_kmh / 3.6
    t1 = np.linspace(0.0, 12.0, n_lin)
    ay1 = np.linspace(0.0, 3.0, n_lin)
    st1 = DEG * L * ay1 / v**2 + K_deg_per_g * ay1 / G
    t2 = 12.0 + np.linspace(0.01, 8.0, n_tail)
    s2 = np.linspace(0.0, 1.0, n_tail)
    ay2 = 3.0 - 1.0 * np.sin(np.pi * s2) + 0.5 * s2  # dips to about 2.2 m/s^2, then 3.5
    v2 = np.linspace(v, 35 / 3.6, n_tail)
    st2 = np.linspace(st1[-1], st1[-1] + 12.0, n_tail)
    t = np.concatenate([t1, t2])
    ay = np.concatenate([ay1, ay2])
    speed = np.concatenate([np.full(n_lin, v), v2])
    steer = np.concatenate([st1, st2])
    beta = np.concatenate([np.full(n_lin, -0.5), np.linspace(-0.5, -60.0, n_tail)]) / DEG  # [rad]
    rear = np.concatenate([np.linspace(0.0, 3.0, n_lin), np.linspace(3.0, 40.0, n_tail)])
    front = np.concatenate([np.linspace(0.0, 4.0, n_lin), np.linspace(4.0, 8.0, n_tail)])
    # in the tail part of a_y is the sideslip change, not the steady turn: r V < a_y
    r = np.concatenate([ay1 / v, 0.5 * ay2 / v2])
    return pd.DataFrame({
        "time_s": t, "steer_deg": steer, "ay_mps2": ay, "speed_kmh": speed * 3.6,
        "target_speed_kmh": np.full(len(t), v_kmh), "yaw_rate_radps": r,
        "vx_mps": speed * np.cos(beta), "vy_mps": speed * np.sin(beta),
        "slip_angle_FL_deg": front, "slip_angle_FR_deg": front,
        "slip_angle_RL_deg": rear, "slip_angle_RR_deg": rear,
    })


@pytest.mark.parametrize("K", [-1.0, 2.0, 5.0])
def test_gradient_from_the_linear_part_ignores_the_sliding_tail(K):
    ch = sliding_history(K)
    ctx = MetricContext(wheelbase_m=L, smooth_s=0.0)
    m = handling.ramp_steer_metrics(ch, ctx)
    assert m["understeer_gradient_deg_per_g"] == pytest.approx(K, abs=1e-6)
    # the declared range 0.5-3 m/s^2 is fitted and reported, the tail (a_y 3-3.5) is not
    assert m["understeer_fit_min_lateral_acc_mps2"] == pytest.approx(0.5, abs=0.01)
    assert m["understeer_fit_max_lateral_acc_mps2"] == pytest.approx(3.0, abs=0.01)
    assert m["max_steady_lateral_acc_mps2"] == pytest.approx(3.0, abs=0.01)
    assert m["max_lateral_acceleration_mps2"] == pytest.approx(3.5)
    # the speed leaves the 5 % band at 38 km/h, after the rear slip angle passes 10 deg
    onset = handling.sliding_onset(ch, ctx)
    assert onset["slip_angle"] < onset["speed_loss"]
    assert m["sliding_onset_lateral_acc_mps2"] == m["slip_angle_limit_lateral_acc_mps2"]
    assert 2.0 < m["sliding_onset_lateral_acc_mps2"] < 3.0
    hc = handling.handling_curve(ch, ctx)
    assert hc["quasi_steady"].iloc[1100] and not hc["quasi_steady"].iloc[1400:].any()


def test_speed_loss_ends_the_quasi_steady_part():
    ch = sliding_history(2.0)
    for w in ("FL", "FR", "RL", "RR"):
        ch[f"slip_angle_{w}_deg"] = 1.0  # no slip-angle limit: only the speed loss tells
    ctx = MetricContext(wheelbase_m=L, smooth_s=0.0)
    m = handling.ramp_steer_metrics(ch, ctx)
    assert math.isnan(m["slip_angle_limit_lateral_acc_mps2"])
    assert m["sliding_onset_lateral_acc_mps2"] == m["speed_loss_lateral_acc_mps2"]
    assert m["understeer_gradient_deg_per_g"] == pytest.approx(2.0, abs=1e-6)
