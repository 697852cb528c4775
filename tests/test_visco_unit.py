"""The unit kernel: interface, energy balance, model levels, hump mode switching."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from awdcli.config import load_device, load_fluid
from awdcli.sim.rig import run_rig
from awdcli.visco.hump import xi_stop
from awdcli.visco.params import MODEL_LEVELS, from_config, make_unit, with_model
from awdcli.visco.unit import (
    CHANNEL_NAMES,
    CH_COULOMB,
    CH_MODE,
    CH_TORQUE,
    CH_VISCOUS,
    MODE_HUMP,
    MODE_SHEAR,
    N_UNIT_CHANNELS,
    N_UNIT_STATE,
    X_CORE_K,
    X_HEAT_OUT_J,
    X_HOUSING_K,
    X_MODE,
    X_PLATE,
    evaluate,
    initial_state,
    unit_rhs,
    update_mode,
)

RPM = np.pi / 30.0
RAMP = ([0.0, 10.0], [0.0, 100 * RPM])


@pytest.fixture(scope="module")
def lsd2():
    return from_config(load_device("lsd2"), load_fluid("lsd2"))


@pytest.fixture(scope="module")
def vc():
    return from_config(load_device("vc"), load_fluid("vc"))


def test_interface_sizes_and_channels(lsd2):
    x = initial_state(lsd2, 300.0)
    assert x.shape == (N_UNIT_STATE,)
    assert len(CHANNEL_NAMES) == N_UNIT_CHANNELS
    dx = np.zeros(N_UNIT_STATE)
    ch = np.zeros(N_UNIT_CHANNELS)
    t = unit_rhs(3.0, x, lsd2, dx, ch)
    assert t > 0 and ch[CH_TORQUE] == t == ch[CH_VISCOUS] and ch[CH_COULOMB] == 0.0
    assert dx[X_CORE_K] > 0.0 and dx[X_MODE] == 0.0
    t_neg, _, chans = evaluate(-3.0, x, lsd2)
    assert t_neg == pytest.approx(-t) and chans["core_temp_C"] == pytest.approx(300.0 - 273.15)
    with pytest.raises(ValueError, match="temp_K"):
        initial_state(lsd2, -5.0)


@pytest.mark.parametrize("model", ["adiabatic", "full"])
@pytest.mark.parametrize("name", ["lsd2", "vc"])
def test_energy_balance_within_one_percent(name, model):
    p = from_config(load_device(name), load_fluid(name), model=model)
    r = run_rig(p, [0, 10, 35, 45], [0, 100 * RPM, 100 * RPM, 0], 299.15)
    assert r.work_J > 1000.0
    assert abs(r.stored_J + r.heat_out_J - r.work_J) < 0.01 * r.work_J


@pytest.mark.parametrize("name", ["lsd2", "vc"])
def test_fig_5_7_model_ordering_over_the_ramp(name):
    dev, flu = load_device(name), load_fluid(name)
    torque = {}
    for level in ("newtonian", "isothermal", "adiabatic"):
        r = run_rig(from_config(dev, flu, model=level), *RAMP, 299.15)
        torque[level] = r.table.set_index("time_s")["torque_Nm"]
    later = torque["newtonian"].index > 0.5
    n, i, a = (torque[k][later].to_numpy() for k in ("newtonian", "isothermal", "adiabatic"))
    assert np.all(n > i) and np.all(i > a)


def test_model_level_validation(lsd2):
    with pytest.raises(ValueError, match="model"):
        with_model(lsd2, "viscous")
    assert with_model(lsd2, "newtonian").model == MODEL_LEVELS["newtonian"]


def test_make_unit_rejects_bad_geometry(lsd2):
    base = dict(
        inner_plate_thickness_m=0.0004, inner_plate_outer_radius_m=0.0398, inner_plate_slot_radius_m=0.0275,
        inner_plate_slot_width_m=0.00216, tab_angle_deg=15.0, edge_height_m=3.3e-5, n_tabs=24,
        inner_plate_mass_kg=0.0085, coulomb_friction=0.1, n_inner=13, outer_plate_inner_radius_m=0.02725,
        outer_plate_mass_kg=0.0106, n_outer=14, spacer_thickness_m=0.0007, spacer_mass_kg=0.0005, n_spacers=13,
        fluid_mass_kg=0.0163, housing_length_m=0.033, housing_outer_diameter_m=0.10224,
        housing_inner_diameter_m=0.0545, area_factor=0.85, hub_outer_diameter_m=0.0325, filling_ratio=0.85,
        housing_mass_kg=2.0532, conduction_coefficient_Wpm2K=400.0, convection_coefficient_Wpm2K=10.0,
    )
    assert make_unit(lsd2.fluid, **base).gap_m == pytest.approx(0.00015)
    for field, value in [("spacer_thickness_m", 0.0003), ("filling_ratio", 85.0), ("outer_plate_inner_radius_m", 0.05),
                         ("edge_height_m", 0.001), ("n_inner", 0)]:
        with pytest.raises(ValueError, match=field.split("_m")[0]):
            make_unit(lsd2.fluid, **{**base, field: value})


def test_hump_mode_switch_and_hysteresis(vc):
    x = initial_state(vc, 500.0)  # liquid phase: bulk pressure far above the vapour pressure
    x[X_PLATE] = xi_stop(vc)
    assert update_mode(10.0, x, vc)  # contact under a positive axial force -> hump
    assert x[X_MODE] == MODE_HUMP
    dx = np.zeros(N_UNIT_STATE)
    ch = np.zeros(N_UNIT_CHANNELS)
    unit_rhs(10.0, x, vc, dx, ch)
    assert ch[CH_MODE] == MODE_HUMP and ch[CH_COULOMB] > 0.0 and dx[X_PLATE] == 0.0
    # the slip falls, the pressure stays high: the contact force holds the plates (eq. 5.88)
    assert not update_mode(0.2, x, vc)
    assert x[X_MODE] == MODE_HUMP
    # cold fluid, low bulk pressure, slow slip: still pressed onto the stop
    x[X_CORE_K] = 300.0
    assert not update_mode(0.2, x, vc)
    assert x[X_MODE] == MODE_HUMP
    # no slip, no film force: the plates separate, back to shear
    assert update_mode(0.0, x, vc)
    assert x[X_MODE] == MODE_SHEAR
    # lower model levels never hump
    y = initial_state(with_model(vc, "adiabatic"), 500.0)
    y[X_PLATE] = xi_stop(vc)
    assert not update_mode(10.0, y, with_model(vc, "adiabatic"))


@settings(max_examples=30, deadline=None)
@given(w=st.floats(0.05, 30.0), temp=st.floats(280.0, 420.0))
def test_torque_dissipates_and_opposes_slip(lsd2, w, temp):
    x = initial_state(lsd2, temp)
    for sign in (1.0, -1.0):
        t, dx, ch = evaluate(sign * w, x, lsd2)
        assert t * sign > 0.0 and ch["heat_rate_W"] > 0.0


@pytest.mark.parametrize("device", ["vc", "lsd1", "lsd2"])
@pytest.mark.parametrize("fluid", ["vc", "lsd1", "lsd2", "A", "B", "C", "D"])
def test_every_library_device_and_fluid_builds_a_working_unit(device, fluid):
    p = from_config(load_device(device), load_fluid(fluid))
    assert p.n_inner == load_device(device).inner_plate.count
    assert p.gap_m == pytest.approx(load_device(device).gap_per_surface_m)
    t, dx, ch = evaluate(5.0, initial_state(p, 300.0), p)
    assert t > 0.0 and np.all(np.isfinite(dx)) and ch["pressure_Pa"] > 0.0


def test_lsd2_thermal_masses_and_conductances_hand_calculation(lsd2):
    # A.2 LSD II, steel c = 434 J/(kg K) (printed "4340"), fluid c = 1444 J/(kg K):
    # core = 434 (13 x 0.0085 + 14 x 0.0106 + 13 x 0.0005) + 0.0163 x 1444 = 138.72 J/K
    assert lsd2.core_heat_capacity_JpK == pytest.approx(138.72, rel=1e-4)
    # housing = 434 x 2.0532 = 891.09 J/K
    assert lsd2.housing_heat_capacity_JpK == pytest.approx(891.09, rel=1e-4)
    # adiabatic level (eq. 5.20): the core of the prose (lines 5468-5471: plates, spacers,
    # fluid), 138.72 J/K; the symbol list's reading (line 5478, "... and the drum") as the
    # option: core and drum (housing) together, 138.72 + 891.09 = 1029.81 J/K
    assert lsd2.adiabatic_heat_capacity_JpK == pytest.approx(138.72, rel=1e-4)
    drum = from_config(load_device("lsd2"), load_fluid("lsd2"), adiabatic_drum=True)
    assert drum.adiabatic_heat_capacity_JpK == pytest.approx(1029.81, rel=1e-4)
    # core -> housing: 400 W/(m^2 K) x (pi 0.0545 x 0.033 + 2 pi/4 (0.0545^2 - 0.0325^2)) = 3.4627 W/K
    assert lsd2.conductance_core_housing_WpK == pytest.approx(3.4627, rel=1e-4)
    # housing -> air: 10 W/(m^2 K) x (pi 0.10224 x 0.033 + 2 pi/4 0.10224^2) = 0.27019 W/K
    assert lsd2.conductance_housing_air_WpK == pytest.approx(0.27019, rel=1e-4)


def test_full_thermal_model_rates_eq_5_60_to_5_63(lsd2):
    x = initial_state(lsd2, 300.0)
    x[X_CORE_K] = 350.0
    dx = np.zeros(N_UNIT_STATE)
    ch = np.zeros(N_UNIT_CHANNELS)
    # at rest: conduction core -> housing (5.60) and convection housing -> air (5.61) only
    unit_rhs(0.0, x, lsd2, dx, ch)
    q_ch = 3.4627 * (350.0 - 300.0)
    q_ha = 0.27019 * (300.0 - 298.15)
    assert dx[X_CORE_K] == pytest.approx(-q_ch / 138.72, rel=1e-3)  # eq. 5.62
    assert dx[X_HOUSING_K] == pytest.approx((q_ch - q_ha) / 891.09, rel=1e-3)  # eq. 5.63
    assert dx[X_HEAT_OUT_J] == pytest.approx(q_ha, rel=1e-3)
    # slipping: the shear heat T dw goes into the core (eq. 5.59)
    t = unit_rhs(4.0, x, lsd2, dx, ch)
    assert dx[X_CORE_K] == pytest.approx((4.0 * t - q_ch) / 138.72, rel=1e-3)
    # adiabatic level: all of it into the core, nothing leaves (eq. 5.18-5.20)
    adi = with_model(lsd2, "adiabatic")
    t = unit_rhs(4.0, x, adi, dx, ch)
    assert dx[X_CORE_K] == pytest.approx(4.0 * t / 138.72, rel=1e-4)
    assert dx[X_HOUSING_K] == 0.0 and dx[X_HEAT_OUT_J] == 0.0
    # isothermal levels: temperatures constant, the heat leaves at once
    iso = with_model(lsd2, "isothermal")
    t = unit_rhs(4.0, x, iso, dx, ch)
    assert dx[X_CORE_K] == 0.0 and dx[X_HEAT_OUT_J] == pytest.approx(4.0 * t, rel=1e-12)
