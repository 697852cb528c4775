"""Torque locked into the driveline: bias torque, circulating power, opposite-sign wind-up
(docs/model.md, section 9), against hand calculations on constructed channel tables."""

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings, strategies as st

from awdcli.metrics import MetricContext
from awdcli.metrics import devices
from awdcli.metrics.registry import group_of

WHEELS = ("FL", "FR", "RL", "RR")


def shafts(tf, tr, steer=None, wheel_torque=None, omega=None):
    tf = np.atleast_1d(np.asarray(tf, dtype=float))
    tr = np.atleast_1d(np.asarray(tr, dtype=float))
    n = len(tf)
    d = {"time_s": np.arange(n) * 0.1, "shaft_torque_front_prop_Nm": tf, "shaft_torque_rear_prop_Nm": tr}
    if steer is not None:
        d["steer_deg"] = np.asarray(steer, dtype=float)
    if wheel_torque is not None:
        for k, w in enumerate(WHEELS):
            d[f"drive_torque_{w}_Nm"] = np.asarray(wheel_torque[k], dtype=float) * np.ones(n)
            d[f"omega_{w}_radps"] = np.asarray(omega[k], dtype=float) * np.ones(n)
    return pd.DataFrame(d)


def test_locked_centre_50_front_298_rear_has_124_Nm_bias():
    # same-sign shaft torques: no opposite-sign wind-up, yet (298 - 50) / 2 = 124 N m are held
    # by the lock against the 174/174 split of an open centre
    ch = shafts([50.0], [298.0])
    m = devices.device_metrics(ch, MetricContext())
    assert m["bias_torque_Nm"] == pytest.approx(124.0)
    assert m["wind_up_torque_Nm"] == 0.0


def test_bias_torque_keeps_its_sign_and_largest_magnitude():
    ch = shafts([100.0, 400.0, 300.0], [120.0, -100.0, 310.0])
    b = devices.bias_torque(ch)
    assert b == pytest.approx([10.0, -250.0, 5.0])
    assert devices.device_metrics(ch, MetricContext())["bias_torque_Nm"] == pytest.approx(-250.0)


def test_circulating_power_is_the_power_flowing_back_through_one_axle():
    # front wheels 2 x 300 N m at 10 rad/s deliver 6 kW; rear wheels -100 N m at 9 rad/s
    # feed 1.8 kW back into the driveline: 1.8 kW circulates
    ch = shafts([600.0], [-200.0], wheel_torque=[300.0, 300.0, -100.0, -100.0], omega=[10.0, 10.0, 9.0, 9.0])
    m = devices.device_metrics(ch, MetricContext())
    assert m["max_circulating_power_W"] == pytest.approx(1800.0)
    assert m["wind_up_torque_Nm"] == pytest.approx(200.0)
    same = shafts([600.0], [200.0], wheel_torque=[300.0, 300.0, 100.0, 100.0], omega=[10.0, 10.0, 9.0, 9.0])
    assert devices.device_metrics(same, MetricContext())["max_circulating_power_W"] == 0.0


def test_torque_reversal_steer_is_where_the_rear_shaft_changes_sign():
    steer = np.linspace(10.0, 30.0, 201)
    tf = 300.0 + 20.0 * (steer - 10.0)
    tr = 200.0 - 25.0 * (steer - 10.0)  # zero at 18 deg
    m = devices.device_metrics(shafts(tf, tr, steer=-steer), MetricContext())
    assert m["torque_reversal_steer_deg"] == pytest.approx(18.0, abs=0.11)
    assert math.isnan(devices.device_metrics(shafts([1.0, 2.0], [3.0, 4.0], steer=[10, 20]),
                                             MetricContext())["torque_reversal_steer_deg"])


def test_new_device_metrics_are_registered():
    for name in ("bias_torque_Nm", "max_circulating_power_W", "torque_reversal_steer_deg", "wind_up_torque_Nm"):
        assert group_of(name) == "devices"


@settings(max_examples=40, deadline=None)
@given(tf=st.floats(-2000, 2000), tr=st.floats(-2000, 2000))
def test_wind_up_never_exceeds_the_bias(tf, tr):
    # min(|a|, |b|) <= |b - a| / 2 whenever a and b have opposite signs
    ch = shafts([tf], [tr])
    assert devices.wind_up_torque(ch)[0] <= abs(devices.bias_torque(ch)[0]) + 1e-9


def test_no_torque_reversal_steer_in_a_straight_line():
    # a locked centre accelerating in a straight line may carry opposite-sign torques (rear
    # axle pushing, front braked by a smaller rolling radius): that is no turn
    ch = shafts([-20.0, -30.0], [300.0, 320.0], steer=[0.0, 0.0])
    m = devices.device_metrics(ch, MetricContext())
    assert m["wind_up_torque_Nm"] == pytest.approx(30.0)
    assert math.isnan(m["torque_reversal_steer_deg"])
