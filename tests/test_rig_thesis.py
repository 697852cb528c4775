"""The rig reproduces the qualitative results of thesis section 5.6 (fig. 5.26-5.30)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from awdcli.config import load_device, load_fluid
from awdcli.manoeuvres.rig_profile import load_profile, parse_segments
from awdcli.sim.rig import RIG_COLUMNS, run_rig
from awdcli.visco.params import from_config
from awdcli.visco.pressure import fill_temperature_K


def _lsd2(model="full", **kw):
    return from_config(load_device("lsd2"), load_fluid("lsd2"), model=model, **kw)


def test_lsd2_edge_contact_in_the_ramp_under_eq_5_58_alone_but_no_hump():
    # without a restoring term the wedge force b (P1 + K_c P2) > 0 drives the plates to the
    # stop within seconds, and the Coulomb torque adds to the viscous one; the voids do not
    # fill (the core stays far below 220 C), so this is edge contact, not the thesis's hump
    t, w = load_profile(None)
    r = run_rig(_lsd2(), t, w, 26.0 + 273.15)
    assert r.meta["edge_contact_s"] is not None and r.meta["edge_contact_s"] < 10.0
    assert r.meta["hump_onset_s"] is None
    assert r.table["coulomb_torque_Nm"].max() > 0.0
    assert (r.table["free_void_fraction"] > 0.0).all()
    with_lift = run_rig(_lsd2(centring_lift=True), t, w, 26.0 + 273.15)
    assert with_lift.meta["edge_contact_s"] is None and with_lift.meta["hump_onset_s"] is None


def test_lsd2_rises_fast_levels_off_and_does_not_hump_with_the_centring_lift():
    t, w = load_profile(None)
    r = run_rig(_lsd2(centring_lift=True), t, w, 26.0 + 273.15)
    tb = r.table.set_index("time_s")
    assert list(r.table.columns) == list(RIG_COLUMNS)
    peak = tb["torque_Nm"].loc[:10.0].max()
    assert tb["torque_Nm"].loc[3.0] > 0.75 * peak  # 30 % of the ramp gives > 75 % of the torque
    rise_first = tb["torque_Nm"].loc[3.0] - tb["torque_Nm"].loc[0.0]
    rise_last = tb["torque_Nm"].loc[10.0] - tb["torque_Nm"].loc[7.0]
    assert rise_first > 5 * rise_last  # levels off
    assert (r.table["mode"] == 0).all() and (r.table["coulomb_torque_Nm"] == 0).all()
    assert r.meta["hump_onset_s"] is None
    # fig. 5.27: the housing barely warms during the ramp (adiabatic assumption of 5.3.3)
    assert tb["housing_temp_C"].loc[10.0] - 26.0 < 0.5 < tb["core_temp_C"].loc[10.0] - 26.0


def test_adiabatic_core_matches_the_full_model_over_the_10_s_test():
    # 5.3.3: over the 10 s ramp the heat "is absorbed by the core ... consisting of the inner
    # and outer plates, spacers, and the fluid" (lines 5468-5471); the housing barely warms
    # (lines 6561-6564): the core-to-housing time constant is 138.7 J/K / 3.46 W/K = 40 s
    full = _lsd2()
    assert full.core_heat_capacity_JpK / full.conductance_core_housing_WpK > 30.0
    t, w = parse_segments("ramp:100:10")
    # the full level keeps over 90 % of the work in the core (with or without edge contact)
    for p in (full, _lsd2(centring_lift=True)):
        r = run_rig(p, t, w, 26.0 + 273.15)
        d_core = r.table["core_temp_C"].iloc[-1] - 26.0
        assert p.core_heat_capacity_JpK * d_core > 0.9 * r.work_J

    def at_10s(p):
        return run_rig(p, t, w, 26.0 + 273.15).table.set_index("time_s").loc[10.0]

    # like with like: the adiabatic level keeps the plates centred (no Coulomb torque), so
    # compare with the full level whose plates are held off the stop
    ref = at_10s(_lsd2(centring_lift=True))
    rise_full = ref["core_temp_C"] - 26.0
    assert ref["housing_temp_C"] - 26.0 < 0.02 * rise_full
    rise_adi = at_10s(_lsd2("adiabatic"))["core_temp_C"] - 26.0
    assert rise_adi == pytest.approx(rise_full, rel=0.1)
    # the symbol list's reading (drum included, 1029.8 J/K) heats the core 7 times too slowly
    rise_drum = at_10s(_lsd2("adiabatic", adiabatic_drum=True))["core_temp_C"] - 26.0
    assert rise_drum < 0.25 * rise_full


def test_higher_start_temperature_lowers_the_torque_capacity():
    t, w = parse_segments("ramp:100:10")
    # viscous capacity: plates held off the stop (centring lift), no Coulomb torque
    peaks = [run_rig(_lsd2(centring_lift=True), t, w, c + 273.15).table["torque_Nm"].max() for c in (25.0, 80.0, 150.0)]
    assert peaks[0] > peaks[1] > peaks[2] > 0.0
    # appendix A geometry and fluid: about 18 N m at 25 C and 4 N m at 150 C (the thesis
    # reports 65 and 50 N m); the drop follows the fluid's viscosity ratio (about 0.19)
    assert 12.0 < peaks[0] < 25.0
    assert 0.1 < peaks[2] / peaks[0] < 0.4


def test_vc_edge_contact_in_the_ramp_and_hump_when_the_voids_fill():
    # eq. 5.58 alone: the plates reach the stop during the ramp, far below the void-filling
    # temperature (205.2 C), with a small Coulomb torque; the thesis's hump, the sudden torque
    # rise when the expanded fluid fills the voids (lines 6616-6626), follows in the hold
    p = from_config(load_device("vc"), load_fluid("vc"))
    t, w = parse_segments("ramp:100:10,hold:47")
    r = run_rig(p, t, w, 26.0 + 273.15)
    tb = r.table.set_index("time_s")
    edge, onset = r.meta["edge_contact_s"], r.meta["hump_onset_s"]
    assert edge is not None and edge < 10.0
    assert tb["core_temp_C"].loc[edge] < 100.0 and tb["air_volume_fraction"].loc[edge] > 0.05
    assert onset is not None and 40.0 < onset < 57.0
    t_fill = fill_temperature_K(p) - 273.15
    assert 200.0 < t_fill < 210.0
    before = tb.loc[:onset].iloc[-2]
    assert before["core_temp_C"] < t_fill <= tb["core_temp_C"].loc[onset]
    assert before["free_void_fraction"] > 0.0 >= tb["free_void_fraction"].loc[onset]
    # the sudden rise: the torque more than doubles within a second of the onset, while at
    # edge contact it changes by less than a fifth
    def rise(t0):
        return tb["torque_Nm"].loc[t0 + 1.0] / tb["torque_Nm"].loc[t0 - 1.0]

    assert rise(onset) > 2.0 and abs(rise(edge) - 1.0) < 0.2
    assert tb["torque_Nm"].loc[onset + 1.0] > 10.0 * tb["torque_Nm"].loc[edge + 1.0:onset - 5.0].min()


@pytest.mark.slow
def test_vc_three_phases_and_bulk_pressure_like_fig_5_30_and_5_11_with_the_centring_lift():
    p = from_config(load_device("vc"), load_fluid("vc"), centring_lift=True)
    t, w = parse_segments("ramp:100:10,hold:560,ramp:0:5")
    r = run_rig(p, t, w, 26.0 + 273.15, output_dt_s=0.25)
    tb = r.table.set_index("time_s")
    onset = r.meta["hump_onset_s"]
    assert onset is not None and 60.0 < onset < 570.0
    pre = tb.loc[:onset - 1.0]
    # phase 1: rise over the ramp; phase 2: fall while the fluid heats, plates move axially
    t_peak = pre["torque_Nm"].idxmax()
    assert 5.0 <= t_peak <= 11.0
    assert pre["torque_Nm"].loc[t_peak:].min() < 0.5 * pre["torque_Nm"].max()
    assert pre["plate_position"].iloc[-1] > 0.5 > pre["plate_position"].loc[10.0]
    # phase 3: sharp hump with Coulomb torque, far above the viscous torque before it
    hump = tb.loc[onset:onset + 3.0]
    assert hump["coulomb_torque_Nm"].max() > 0.0
    assert hump["torque_Nm"].max() > 10.0 * pre["torque_Nm"].iloc[-1]
    # bulk pressure: slow in the gas phase, sharp in the liquid phase (fig. 5.11)
    pr = tb["pressure_Pa"]
    assert pr.loc[100.0] - pr.loc[10.0] < 3e5
    assert pr.loc[onset] > 20 * pr.loc[100.0]
    assert tb["air_volume_fraction"].loc[onset] < 0.1 * tb["air_volume_fraction"].loc[0.0]
    assert abs(r.stored_J + r.heat_out_J - r.work_J) < 0.01 * r.work_J


def test_rig_rejects_bad_profiles():
    with pytest.raises(ValueError, match="profile"):
        run_rig(_lsd2(), [1.0, 2.0], [0.0, 1.0], 300.0)
    with pytest.raises(ValueError, match="profile"):
        run_rig(_lsd2(), [0.0], [0.0], 300.0)


def test_drive_torque_limit_slows_the_drive():
    t, w = parse_segments("ramp:100:4,hold:2")
    free = run_rig(_lsd2(), t, w, 299.15)
    lim = run_rig(_lsd2(), t, w, 299.15, drive_torque_limit_Nm=10.0)
    assert free.table["torque_Nm"].max() > 12.0
    assert lim.table["torque_Nm"].max() == pytest.approx(10.0, rel=1e-5)
    assert lim.table["speed_diff_rpm"].iloc[-1] < 0.5 * free.table["speed_diff_rpm"].iloc[-1]
    below = lim.table["torque_Nm"] < 9.9
    assert np.allclose(lim.table.loc[below, "speed_diff_rpm"], free.table.loc[below, "speed_diff_rpm"])
    assert abs(lim.stored_J + lim.heat_out_J - lim.work_J) < 0.01 * lim.work_J
    with pytest.raises(ValueError, match="drive_torque_limit"):
        run_rig(_lsd2(), t, w, 299.15, drive_torque_limit_Nm=-1.0)


def test_time_temperature_shift_weakens_the_temperature_effect():
    # with gc_T = gc nu0/nu_T the torque at 150 C keeps about 0.7 of the 25 C value, close to
    # the thesis's 50/65 = 0.77 (fig. 5.29); without the shift it keeps about 0.2
    t, w = parse_segments("ramp:100:10")
    p = from_config(load_device("lsd2"), load_fluid("lsd2"), shift_critical_rate=True, centring_lift=True)
    peaks = [run_rig(p, t, w, c + 273.15).table["torque_Nm"].max() for c in (25.0, 150.0)]
    assert 0.6 < peaks[1] / peaks[0] < 0.85


@settings(max_examples=12, deadline=None)
@given(
    rpm=st.floats(5.0, 300.0),
    ramp=st.floats(0.2, 3.0),
    hold=st.floats(0.1, 3.0),
    start_C=st.floats(0.0, 150.0),
)
def test_energy_balance_holds_for_any_profile(rpm, ramp, hold, start_C):
    t, w = parse_segments(f"ramp:{rpm}:{ramp},hold:{hold},ramp:0:{ramp}")
    r = run_rig(_lsd2(), t, w, start_C + 273.15)
    assert r.work_J > 0.0
    assert abs(r.stored_J + r.heat_out_J - r.work_J) < 0.01 * r.work_J
    assert (r.table["torque_Nm"] >= 0.0).all()


def test_work_is_the_integral_of_torque_times_speed_and_balances_the_heat():
    # independent of the kernel's work state: trapezoid of torque x speed over the table
    t, w = parse_segments("ramp:100:4,hold:3,ramp:0:3")
    r = run_rig(_lsd2(), t, w, 299.15, output_dt_s=0.005)
    tb = r.table
    power = tb["torque_Nm"].to_numpy() * tb["speed_diff_rpm"].to_numpy() * np.pi / 30.0
    work = np.trapezoid(power, tb["time_s"].to_numpy())
    assert work == pytest.approx(r.work_J, rel=1e-3)
    assert abs(r.stored_J + r.heat_out_J - work) < 0.01 * work
