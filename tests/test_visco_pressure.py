"""Bulk pressure: gas phase, liquid phase, volume conservation (eq. 5.64-5.72)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from awdcli.config import load_device, load_fluid
from awdcli.visco.params import from_config
from awdcli.visco.pressure import bulk_state, fill_temperature_K, liquid_pressure_rise


@pytest.fixture(scope="module", params=["vc", "lsd2"])
def unit(request):
    return from_config(load_device(request.param), load_fluid(request.param))


def test_fill_state_is_atmospheric_with_the_filling_ratio(unit):
    p, v_air, v_fl, v_h = bulk_state(unit.fill_temp_K, unit)
    assert p == pytest.approx(unit.fill_pressure_Pa, rel=1e-12)
    cf = unit.fluid_volume_m3 / unit.void_volume_m3
    assert v_fl / v_h == pytest.approx(cf, rel=1e-12)  # eq. 5.69
    assert v_air / v_h == pytest.approx(1.0 - cf, rel=1e-9)


def test_gas_phase_is_the_ideal_gas_law(unit):
    # 40 K above filling: air voids remain; p V_a = p0 V_a0 T / T0 (eq. 5.64)
    t = unit.fill_temp_K + 40.0
    p, v_air, _, _ = bulk_state(t, unit)
    v_a0 = unit.void_volume_m3 - unit.fluid_volume_m3
    assert p * v_air == pytest.approx(unit.fill_pressure_Pa * v_a0 * t / unit.fill_temp_K, rel=1e-9)
    assert p < 3.0 * unit.fill_pressure_Pa  # slow rise while voids remain


def test_volume_is_conserved_through_the_gas_liquid_transition(unit):
    t_fill = fill_temperature_K(unit)
    temps = np.linspace(unit.fill_temp_K, t_fill + 20.0, 400)
    beta = unit.fluid.expansion_1pK
    for t in temps:
        p, v_air, v_fl, v_h = bulk_state(t, unit)
        assert v_air > 0.0
        assert v_air + v_fl == pytest.approx(v_h, rel=1e-12)
        # fluid mass conserved: compressed volume = free volume (1 - p'/K)
        v_free = unit.fluid_volume_m3 * (1.0 + beta * (t - unit.fill_temp_K))  # eq. 5.70
        assert v_fl == pytest.approx(v_free * (1 - (p - unit.fill_pressure_Pa) / unit.fluid.bulk_modulus_Pa), rel=1e-12)


def test_pressure_rises_slowly_then_sharply(unit):
    t_fill = fill_temperature_K(unit)
    p_gas, *_ = bulk_state(unit.fill_temp_K + 10.0, unit)
    p_mid, *_ = bulk_state(unit.fill_temp_K + 15.0, unit)
    p_liq, *_ = bulk_state(t_fill + 5.0, unit)
    p_liq2, *_ = bulk_state(t_fill + 10.0, unit)
    slope_gas = (p_mid - p_gas) / 5.0
    slope_liq = (p_liq2 - p_liq) / 5.0
    assert slope_gas < 2000.0  # Pa/K: air is compressible
    assert slope_liq > 100.0 * slope_gas
    # well into the liquid phase the air is gone and eq. 5.72 holds
    t = t_fill + 40.0
    p, *_ = bulk_state(t, unit)
    assert p - unit.fill_pressure_Pa == pytest.approx(liquid_pressure_rise(t, unit), rel=0.05)


@settings(max_examples=40, deadline=None)
@given(dt=st.floats(0.0, 250.0), step=st.floats(0.1, 20.0))
def test_pressure_increases_with_temperature(unit, dt, step):
    t = unit.fill_temp_K + dt
    p1, a1, *_ = bulk_state(t, unit)
    p2, a2, *_ = bulk_state(t + step, unit)
    assert p2 > p1 and a2 < a1


def test_fluid_expansion_follows_eq_5_70_and_moves_the_fill_temperature():
    # eq. 5.70: V_ff = C_f V_h (1 + beta dT); the voids fill where C_f (1 + beta dT) =
    # 1 + beta_h dT, dT = (1 - C_f) / (C_f beta - beta_h): VC 0.14 / (0.86 x 0.00096 - 3 x 16.2e-6)
    vc = from_config(load_device("vc"), load_fluid("vc"))
    assert vc.linear_expansion
    dT = (1 - 0.86) / (0.86 * 0.00096 - 3 * 16.2e-6)
    assert fill_temperature_K(vc) - vc.fill_temp_K == pytest.approx(dT, rel=1e-6)
    # the integrated form exp(beta dT) fills the voids about 15 K earlier (190 against 205 C)
    expo = vc._replace(linear_expansion=False)
    assert 10.0 < fill_temperature_K(vc) - fill_temperature_K(expo) < 20.0
