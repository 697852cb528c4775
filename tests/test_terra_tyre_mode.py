"""The rigid/elastic switch of thesis 3.2.3 and the curved-contact correction
(:mod:`awdcli.terra.tyre_mode`), against hand calculations and the plain models."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import awdcli.terra as T
from awdcli.config import load_soil, load_vehicle
from awdcli.terra import columns as C
from awdcli.terra.params import soil_modulus
from awdcli.terra.tyre_law import tyre_deflection
from awdcli.terra.tyre_mode import (
    _segment_area,
    elastic_weight,
    flat_equivalent_deflection,
    rigid_ground_pressure,
    tyre_ground_pressure,
)

TYRE = T.tyre_from_config(load_vehicle("defender110").tyre, "front")
SOILS = {n: T.soil_from_config(load_soil(n)) for n in ("clay", "loam", "sand")}
ELASTIC = T.make_options()
SWITCH = T.make_options(mode_switch=True)
RIGID = T.make_options(rigid=True)
CURVED = T.make_options(curved_contact=True)
BOTH = T.make_options(mode_switch=True, curved_contact=True)


def row(load, soil, opts, slip=0.2, tyre=TYRE):
    vx, vy, om = T.operating_point(slip, 0.0, 3.0, tyre.rolling_radius)
    return T.evaluate_load(load, vx, vy, om, SOILS[soil], tyre, opts)


def test_inflation_plus_carcass_pressure_hand_value():
    # c_z = 10 + 250 (1.9/4)^0.23 = 220.68 kN/m; p_i + p_c = p_i c_z / (c_z - a1)
    cz = 10.0 + 250.0 * (1.9 / 4.0) ** 0.23
    assert tyre_ground_pressure(TYRE) == pytest.approx(1.9e5 * cz / (cz - 10.0), rel=1e-9)
    assert tyre_ground_pressure(TYRE._replace(inflation_pressure=0.0)) == 0.0


def test_rigid_ground_pressure_is_eq_3_12_with_eq_3_1():
    s = SOILS["loam"]
    k = soil_modulus(s, 0.248)
    # loam, D = 0.76 m, b = 0.248 m, 6 kN: z = 4.952 cm (eq. 3.12), p = k z^0.5
    assert rigid_ground_pressure(6000.0, 0.248, k, s.n, 0.38) == pytest.approx(
        k * 0.04952 ** 0.5, rel=2e-3)


def test_elastic_weight_band():
    s = SOILS["loam"]
    k = soil_modulus(s, TYRE.width)
    p_gcr = tyre_ground_pressure(TYRE)
    # load at which p_rig = p_gcr: p_rig ~ F^(2n/(2n+1)) = F^0.5 for n = 0.5
    f_mid = 6000.0 * (p_gcr / rigid_ground_pressure(6000.0, TYRE.width, k, s.n, TYRE.radius)) ** 2
    w = lambda f: elastic_weight(f, TYRE.width, k, s.n, TYRE.radius, p_gcr, 0.1)
    assert w(f_mid) == pytest.approx(0.5, abs=1e-9)
    # ln(p_rig/p_gcr) = +-0.05 at the band's ends: F = f_mid exp(+-0.1)
    assert w(f_mid * math.exp(-0.1) * 0.999) == 0.0
    assert w(f_mid * math.exp(0.1) * 1.001) == 1.0
    assert 0.0 < w(f_mid * math.exp(-0.05)) < 0.5 < w(f_mid * math.exp(0.05)) < 1.0


@settings(max_examples=40, deadline=None)
@given(st.floats(100.0, 40000.0), st.floats(1.001, 1.2))
def test_elastic_weight_grows_with_the_load(load, factor):
    s = SOILS["loam"]
    k = soil_modulus(s, TYRE.width)
    p_gcr = tyre_ground_pressure(TYRE)
    w = lambda f: elastic_weight(f, TYRE.width, k, s.n, TYRE.radius, p_gcr, 0.1)
    assert w(load * factor) >= w(load)


def test_segment_area_series_matches_the_closed_form():
    r = 0.38
    for th in (0.0499, 0.0501, 0.02):
        half, sag = r * math.sin(th), r * (1.0 - math.cos(th))
        exact = r * r * (th - math.sin(th) * math.cos(th))
        assert _segment_area(r, half, sag) == pytest.approx(exact, rel=1e-9)


def test_flat_equivalent_deflection_limits():
    R = 0.38
    hr = 0.05
    assert flat_equivalent_deflection(0.0, hr, R, R) == pytest.approx(hr, rel=1e-9)
    assert flat_equivalent_deflection(hr, hr, R, R) == 0.0
    # parabolic contact: f_eq = f (hr / f)^(1/3) for a small deflection f
    s = 0.045
    f = hr - s
    xe2 = 2 * R * hr - hr * hr
    rs = (xe2 + s * s) / (2 * s)  # eq. 3.24-3.25
    assert flat_equivalent_deflection(s, hr, rs, R) == pytest.approx(f * (hr / f) ** (1 / 3), rel=0.02)
    assert flat_equivalent_deflection(s, hr, rs, R) > f


def test_switch_is_the_rigid_wheel_below_the_band_and_the_elastic_tyre_above():
    # loam (p_rig 150 kPa < 199 kPa): rigid; clay (309 kPa) and sand (287 kPa): elastic
    loam_sw, loam_rigid = row(6000.0, "loam", SWITCH), row(6000.0, "loam", RIGID)
    assert loam_sw[C.DEFLECTION] == 0.0 and loam_sw[C.MODE] == C.MODE_RIGID
    for col in (C.FX, C.SINKAGE, C.DRIVE_TORQUE):
        assert loam_sw[col] == pytest.approx(loam_rigid[col], rel=1e-6)
    for soil in ("clay", "sand"):
        sw, el = row(6000.0, soil, SWITCH), row(6000.0, soil, ELASTIC)
        assert sw[C.MODE] == C.MODE_ELASTIC
        np.testing.assert_allclose(sw, el, rtol=1e-9, atol=1e-9)
    assert row(6000.0, "loam", ELASTIC)[C.FX] > row(6000.0, "loam", SWITCH)[C.FX] + 300.0


def test_switch_is_continuous_across_the_band():
    s = SOILS["loam"]
    k = soil_modulus(s, TYRE.width)
    f_mid = 6000.0 * (tyre_ground_pressure(TYRE) / rigid_ground_pressure(
        6000.0, TYRE.width, k, s.n, TYRE.radius)) ** 2
    loads = f_mid * np.exp(np.linspace(-0.15, 0.15, 31))
    rows = np.array([row(f, "loam", SWITCH) for f in loads])
    defl = rows[:, C.DEFLECTION]
    assert defl[0] == 0.0 and defl[-1] > 0.02
    assert np.all(np.diff(defl) >= 0.0)
    hard = [tyre_deflection(f, TYRE.inflation_pressure, TYRE.a1, TYRE.a2, TYRE.b1,
                            TYRE.b2, TYRE.b3, TYRE.max_pressure) for f in loads]
    assert np.max(np.diff(defl)) < 0.25 * hard[-1]  # no jump: the blend spreads over 11 steps
    assert np.max(np.abs(np.diff(rows[:, C.FX]))) < 0.05 * abs(rows[:, C.FX]).max()


@pytest.mark.parametrize("opts", [SWITCH, CURVED, BOTH], ids=["switch", "curved", "both"])
@pytest.mark.parametrize("soil,load", [("loam", 6000.0), ("sand", 6000.0), ("loam", 14000.0),
                                       ("clay", 3000.0)])
def test_position_driven_matches_load_driven(opts, soil, load):
    r = row(load, soil, opts)
    h = r[C.SINKAGE_STATIC] + r[C.DEFLECTION]
    vx, vy, om = T.operating_point(0.2, 0.0, 3.0, TYRE.rolling_radius)
    p = T.evaluate_position(h, 0.0, vx, vy, om, SOILS[soil], TYRE, opts)
    assert p[C.FZ] == pytest.approx(load, rel=1e-5)
    assert p[C.DEFLECTION] == pytest.approx(r[C.DEFLECTION], rel=1e-4, abs=1e-7)


def test_curved_contact_carries_the_load_at_the_flat_equivalent_deflection():
    from awdcli.terra.tyre_law import tyre_force

    for soil in ("loam", "sand"):
        r = row(6000.0, soil, CURVED)
        flat = row(6000.0, soil, ELASTIC)
        s = r[C.SINKAGE_STATIC]
        f = r[C.DEFLECTION]
        f_eq = flat_equivalent_deflection(s, s + f, r[C.SUBST_RADIUS], TYRE.radius)
        assert tyre_force(f_eq, TYRE.inflation_pressure, TYRE.a1, TYRE.a2, TYRE.b1, TYRE.b2,
                          TYRE.b3, TYRE.max_pressure) == pytest.approx(6000.0, rel=1e-6)
        assert f < flat[C.DEFLECTION]  # the curved contact deflects the carcass less at the bottom
        assert r[C.SINKAGE_STATIC] > flat[C.SINKAGE_STATIC]


def test_vehicle_tyre_fields_select_the_options():
    from awdcli.config import load_case
    from awdcli.manoeuvres.plan import plan_manoeuvre
    from awdcli.sim.build import build_model

    case = load_case({"vehicle": "defender110", "soil": "loam", "layout": "O-O-O",
                      "manoeuvre": {"type": "acceleration", "duration_s": 1.0},
                      "overrides": {"vehicle.tyre.soft_soil_mode": "switch",
                                    "vehicle.tyre.curved_contact_correction": True,
                                    "vehicle.tyre.slip_sinkage_delta": 0.1}})
    stage = plan_manoeuvre(case.manoeuvre, case.vehicle)[0]
    topt = build_model(case, stage).P.topt
    assert topt.mode_switch and topt.curved_contact and topt.slip_sinkage_delta == 0.1
    plain = load_case({"vehicle": "defender110", "soil": "loam", "layout": "O-O-O",
                       "manoeuvre": {"type": "acceleration", "duration_s": 1.0}})
    topt = build_model(plain, plan_manoeuvre(plain.manoeuvre, plain.vehicle)[0]).P.topt
    assert not topt.mode_switch and not topt.curved_contact and topt.slip_sinkage_delta == 0.25


def test_bad_mode_band_is_rejected():
    with pytest.raises(ValueError, match="mode_band"):
        T.make_options(mode_switch=True, mode_band=0.0)


def test_mode_diagnostic_compares_with_inflation_plus_carcass_pressure():
    # loam: a load whose rigid-wheel pressure lies between p_i (190 kPa) and p_i + p_c
    # (199 kPa) is rigid; 3 % above p_i + p_c it is elastic (default options: diagnostic only)
    s = SOILS["loam"]
    k = soil_modulus(s, TYRE.width)
    p_gcr = tyre_ground_pressure(TYRE)
    p6 = rigid_ground_pressure(6000.0, TYRE.width, k, s.n, TYRE.radius)
    between = 6000.0 * (0.5 * (TYRE.inflation_pressure + p_gcr) / p6) ** 2  # p_rig ~ F^0.5
    above = 6000.0 * (1.03 * p_gcr / p6) ** 2
    assert row(between, "loam", ELASTIC)[C.MODE] == C.MODE_RIGID
    assert row(above, "loam", ELASTIC)[C.MODE] == C.MODE_ELASTIC


def test_static_sinkage_falls_inside_the_blend_band_while_the_hub_drop_grows():
    """docs/soils.md: front tyre on loam, band between about 9.6 and 11.7 kN (p_rig against
    p_i + p_c = 199 kPa): the tyre flattens faster than the load grows, so the static
    sinkage falls (7.64 cm at 10.0 kN, 7.43 cm at 10.9 kN) while the hub drop, sinkage plus
    deflection, rises with the load; below and above the band the sinkage grows."""
    loads = (9000.0, 10000.0, 10500.0, 10900.0, 12000.0)
    r = [row(f, "loam", SWITCH, slip=0.0) for f in loads]
    z = [x[C.SINKAGE_STATIC] for x in r]
    drop = [x[C.SINKAGE_STATIC] + x[C.DEFLECTION] for x in r]
    assert r[0][C.DEFLECTION] == 0.0 and z[0] < z[1]  # rigid rim below the band
    assert z[1] > z[2] > z[3]  # inside it
    assert z[4] > z[3]  # the elastic tyre above it
    assert all(b > a for a, b in zip(drop, drop[1:]))
    assert z[1] == pytest.approx(0.0764, abs=5e-4) and z[3] == pytest.approx(0.0743, abs=5e-4)
