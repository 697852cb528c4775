"""Traction criteria against hand calculations on synthetic drawbar-pull time histories.

Synthetic test: constant 15 km/h, all four wheels at the same slip ``i`` ramping 0.05 -> 0.95,
net tractive force per wheel ``1000 sin(pi i)`` [N], constant wheel torque 1200 N m, rolling
radius 0.35 m (so ``w = V / (r (1 - i))``), engine power = wheel power / 0.9.
"""

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import brentq

from awdcli.metrics import MetricContext
from awdcli.metrics import traction
from awdcli.metrics.series import MissingChannel

V = 15 / 3.6
R = 0.35
M = 1200.0
WHEELS = ("FL", "FR", "RL", "RR")


def drawbar_history(n=901, torque=M, force_scale=1000.0, eta_tr=0.9, slips=None):
    t = np.linspace(0.0, 9.0, n)
    i = np.linspace(0.05, 0.95, n)
    data = {"time_s": t, "vx_mps": np.full(n, V), "speed_kmh": np.full(n, V * 3.6)}
    pw = 0.0
    for k, w in enumerate(WHEELS):
        iw = i if slips is None else slips[k]
        om = V / (R * (1 - iw))
        data[f"slip_{w}"] = iw
        data[f"Fx_{w}_N"] = force_scale * np.sin(np.pi * iw)
        data[f"drive_torque_{w}_Nm"] = np.full(n, torque)
        data[f"omega_{w}_radps"] = om
        pw = pw + torque * om
    data["input_power_W"] = pw / eta_tr
    return pd.DataFrame(data)


CTX = MetricContext(smooth_s=0.0)


def test_drawbar_pull_eq_6_28_sums_wheels_minus_drag():
    ch = drawbar_history()
    ctx = MetricContext(drag_factor_N_per_mps2=2.0, smooth_s=0.0)
    fd = traction.drawbar_pull(ch, ctx)
    # sample 150: i = 0.05 + 0.9 * 150/900 = 0.2 -> 4 * 1000 sin(0.2 pi) - 2 V^2
    assert fd[150] == pytest.approx(4 * 587.7852523 - 2.0 * V**2, rel=1e-9)


def test_grade_resistance_in_drawbar_pull():
    ch = drawbar_history()
    ctx = MetricContext(mass_kg=2950.0, grade_rad=0.1, smooth_s=0.0)
    fd = traction.drawbar_pull(ch, ctx)
    assert fd[150] == pytest.approx(4 * 587.7852523 - 2950 * 9.80665 * math.sin(0.1), rel=1e-9)


def test_max_drawbar_pull_and_slip_at_it():
    m = traction.traction_metrics(drawbar_history(), CTX)
    assert m["max_drawbar_pull_N"] == pytest.approx(4000.0, rel=1e-9)
    assert m["slip_at_max_drawbar_pull"] == pytest.approx(0.5, abs=1e-9)
    assert m["slip_front_at_max_drawbar_pull"] == pytest.approx(0.5, abs=1e-9)
    assert m["speed_at_max_drawbar_pull_kmh"] == pytest.approx(15.0)
    assert m["max_drawbar_power_W"] == pytest.approx(4000.0 * V, rel=1e-9)
    assert m["max_net_tractive_force_front_N"] == pytest.approx(2000.0, rel=1e-9)


def test_efficiency_factors_hand_values_at_slip_0_2():
    eff = traction.efficiencies(drawbar_history(), MetricContext(rolling_radius_m=(R,) * 4, smooth_s=0))
    row = eff.iloc[150]
    # hand: eta_tr = 0.9; eta_s = 1 - 0.2; eta_m = 2351.141 / (4 * 1200 / 0.35)
    assert row["transmission_efficiency"] == pytest.approx(0.9, rel=1e-12)
    assert row["slip_efficiency"] == pytest.approx(0.8, rel=1e-12)
    assert row["motion_efficiency"] == pytest.approx(2351.1410 / 13714.2857, rel=1e-6)
    assert row["tractive_efficiency"] == pytest.approx(0.123430, rel=1e-4)


def test_product_of_factors_is_drawbar_power_over_engine_power():
    ch = drawbar_history()
    eff = traction.efficiencies(ch, CTX)  # rolling radius estimated from the channels
    direct = traction.drawbar_pull(ch, CTX) * ch["vx_mps"] / ch["input_power_W"]
    ok = eff["valid"].to_numpy()
    np.testing.assert_allclose(eff["tractive_efficiency"][ok], direct[ok], rtol=1e-9)


def test_rolling_radius_estimated_from_slip_definition():
    np.testing.assert_allclose(traction.rolling_radii(drawbar_history(), CTX), [R] * 4, rtol=1e-12)


def test_max_tractive_efficiency_at_closed_form_slip():
    # eta_t(i) = 0.9 (1 - i) 4000 sin(pi i) / (4 M / r): maximum where tan(pi i) = pi (1 - i)
    i_opt = brentq(lambda i: math.tan(math.pi * i) - math.pi * (1 - i), 0.05, 0.49)
    expected = 0.9 * (1 - i_opt) * 4000 * math.sin(math.pi * i_opt) / (4 * M / R)
    m = traction.efficiency_metrics(drawbar_history(n=9001), CTX)
    assert m["max_tractive_efficiency"] == pytest.approx(expected, rel=1e-5)
    assert m["slip_efficiency"] == pytest.approx(1 - i_opt, abs=1e-3)
    assert m["transmission_efficiency"] == pytest.approx(0.9)
    assert m["motion_efficiency"] == pytest.approx(4000 * math.sin(math.pi * i_opt) / (4 * M / R), rel=1e-4)


def test_slip_efficiency_four_wheels_unequal_slip():
    n = 11
    slips = [np.full(n, s) for s in (0.1, 0.1, 0.3, 0.3)]
    ch = drawbar_history(n=n, slips=slips)
    eff = traction.efficiencies(ch, MetricContext(rolling_radius_m=(R,) * 4, smooth_s=0))
    # power per wheel M V / (r (1 - i)): front 1/0.9, rear 1/0.7 (times M V / r)
    pf, pr = 1 / 0.9, 1 / 0.7
    expected = 1 - (2 * pf * 0.1 + 2 * pr * 0.3) / (2 * pf + 2 * pr)
    assert eff["slip_efficiency"].iloc[5] == pytest.approx(expected, rel=1e-12)
    assert traction.vehicle_slip(ch)[5] == pytest.approx(1 - expected, rel=1e-12)


def test_smoothing_reduces_noise_before_max():
    ch = drawbar_history()
    rng = np.random.default_rng(1)
    for w in WHEELS:
        ch[f"Fx_{w}_N"] += rng.normal(0, 50, len(ch))
    raw = traction.traction_metrics(ch, CTX)["max_drawbar_pull_N"]
    smooth = traction.traction_metrics(ch, MetricContext(smooth_s=0.5))["max_drawbar_pull_N"]
    assert abs(smooth - 4000) < abs(raw - 4000)
    assert smooth == pytest.approx(4000, rel=0.02)


def test_missing_channel_is_named():
    ch = drawbar_history().drop(columns=["Fx_RL_N"])
    with pytest.raises(MissingChannel, match="Fx_RL_N"):
        traction.traction_metrics(ch, CTX)


def test_curves_drop_standstill_and_hold_axles():
    ch = drawbar_history()
    ch.loc[:99, "vx_mps"] = 0.0
    cur = traction.traction_curves(ch, CTX)
    assert len(cur) == len(ch) - 100
    assert {"slip_front", "force_rear_N", "Fx_FL_N", "tractive_efficiency"} <= set(cur.columns)


@settings(max_examples=30, deadline=None)
@given(scale=st.floats(0.1, 10.0), extra=st.floats(1.01, 3.0))
def test_more_tractive_force_more_drawbar_pull(scale, extra):
    a = traction.traction_metrics(drawbar_history(n=181, force_scale=1000 * scale), CTX)
    b = traction.traction_metrics(drawbar_history(n=181, force_scale=1000 * scale * extra), CTX)
    assert b["max_drawbar_pull_N"] > a["max_drawbar_pull_N"]
    assert b["max_drawbar_pull_N"] == pytest.approx(extra * a["max_drawbar_pull_N"], rel=1e-9)


@settings(max_examples=30, deadline=None)
@given(eta=st.floats(0.5, 0.99))
def test_transmission_efficiency_recovered(eta):
    m = traction.efficiency_metrics(drawbar_history(n=181, eta_tr=eta), CTX)
    assert m["transmission_efficiency"] == pytest.approx(eta, rel=1e-9)
    assert 0 < m["max_tractive_efficiency"] < eta


def test_per_wheel_force_and_slip_at_its_maximum():
    n = 901
    slips = [np.linspace(0.05, 0.95, n), np.linspace(0.05, 0.95, n),
             np.linspace(0.05, 0.95, n) ** 2, np.linspace(0.05, 0.95, n) ** 2]
    m = traction.traction_metrics(drawbar_history(n=n, slips=slips), CTX)
    # every wheel peaks at 1000 N where its own slip is 0.5
    assert m["max_net_tractive_force_RL_N"] == pytest.approx(1000.0, rel=1e-5)
    assert m["slip_RL_at_max_net_tractive_force"] == pytest.approx(0.5, abs=2e-3)
    assert m["slip_FL_at_max_net_tractive_force"] == pytest.approx(0.5, abs=1e-9)


def test_no_positive_drawbar_pull_no_efficiency():
    ctx = MetricContext(drag_factor_N_per_mps2=1000.0, smooth_s=0.0)  # drag 17.4 kN > 4 kN of thrust
    m = traction.efficiency_metrics(drawbar_history(), ctx)
    assert math.isnan(m["max_tractive_efficiency"]) and math.isnan(m["motion_efficiency"])
    assert traction.traction_metrics(drawbar_history(), ctx)["max_drawbar_pull_N"] < 0


def test_run_without_towing_force_is_read_over_every_moving_sample():
    # an acceleration: no load, the vehicle accelerates (never quasi-steady in the drawbar
    # sense), yet its peak tractive forces are the traction criteria of the run
    ch = drawbar_history()
    ch["towing_force_N"] = 0.0
    ch["ax_mps2"] = 2.0
    m = traction.traction_metrics(ch, MetricContext(mass_kg=2950.0, smooth_s=0.0))
    assert m["max_net_tractive_force_front_N"] == pytest.approx(2000.0, rel=1e-4)
    assert math.isnan(m["peak_towing_force_N"]) or m["peak_towing_force_N"] == 0.0


def test_drawbar_maximum_only_at_quasi_steady_samples():
    # the load exceeds the pull by m a_x: 2950 kg decelerating at 0.1 m/s^2 past i = 0.5, so
    # the samples past the peak of 1000 sin(pi i) per wheel are not quasi-steady, and
    # neither is the peak itself; the reported maximum is the last quasi-steady sample
    ch = drawbar_history()
    i = ch["slip_FL"].to_numpy()
    fd = 4000.0 * np.sin(np.pi * i)
    ax = np.where(i > 0.4, -0.1 * (i - 0.4) / 0.1, 0.0)  # decelerating ever faster
    ch["ax_mps2"] = ax
    ch["towing_force_N"] = fd - 2950.0 * ax
    ctx = MetricContext(mass_kg=2950.0, smooth_s=0.0)
    steady = traction.quasi_steady(ch, ctx)
    assert steady[i < 0.35].all() and not steady[i > 0.6].any()  # 1 s window: 0.05 of slip
    m = traction.traction_metrics(ch, ctx)
    k = int(np.argmin(np.abs(fd - m["max_drawbar_pull_N"])))
    assert abs(2950.0 * ax[k]) < 0.02 * fd[k] and m["inertia_ratio_at_max_drawbar_pull"] < 0.02
    assert m["max_drawbar_pull_N"] < 0.99 * fd.max()
    assert m["peak_towing_force_N"] == pytest.approx(np.max(fd - 2950.0 * ax))
