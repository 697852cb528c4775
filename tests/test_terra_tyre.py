"""Elastic tyre on elastic/plastic soil (thesis 3.2.3-3.2.12): properties and consistency."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import awdcli.terra as T
from awdcli.config import load_soil, load_vehicle
from awdcli.terra import columns as C

VEH = load_vehicle("defender110")
TYRE_F = T.tyre_from_config(VEH.tyre, "front")   # 205R16 at 1.9 bar
TYRE_R = T.tyre_from_config(VEH.tyre, "rear")    # 3.3 bar
SOILS = {name: T.soil_from_config(load_soil(name)) for name in ("clay", "loam", "sand")}
OPTS = T.make_options()
OPTS_RIGID = T.make_options(rigid=True)


def at(load, slip, alpha_deg=0.0, soil="loam", tyre=TYRE_F, opts=OPTS, speed=3.0, rut=(0, 0, 0)):
    vx, vy, om = T.operating_point(slip, math.radians(alpha_deg), speed, tyre.rolling_radius)
    return T.evaluate_load(load, vx, vy, om, SOILS[soil] if isinstance(soil, str) else soil,
                           tyre, opts, *rut)


def test_tyre_parameters_from_library():
    assert TYRE_F.radius == pytest.approx(0.38)
    assert TYRE_F.width == pytest.approx(0.248)
    assert TYRE_F.inflation_pressure == pytest.approx(1.9e5)
    assert TYRE_R.inflation_pressure == pytest.approx(3.3e5)
    assert SOILS["sand"].kphi == pytest.approx(23.0 * 100 ** 2.55)


def test_load_and_position_entry_points_agree():
    for soil in SOILS:
        r = at(6000.0, 0.2, 3.0, soil)
        pen = r[C.SINKAGE_STATIC] + r[C.DEFLECTION]
        vx, vy, om = T.operating_point(0.2, math.radians(3.0), 3.0, TYRE_F.rolling_radius)
        p = T.evaluate_position(pen, 0.0, vx, vy, om, SOILS[soil], TYRE_F, OPTS)
        assert p[C.FZ] == pytest.approx(6000.0, rel=1e-5)
        for col in (C.FX, C.FY, C.MZ, C.DRIVE_TORQUE, C.SINKAGE, C.RR_TOTAL):
            assert p[col] == pytest.approx(r[col], rel=1e-4, abs=1e-3)


def test_soil_damping_adds_to_vertical_force():
    # eq. 4.20: F_d = b dz/dt, b = 4000 N s/m on loam
    p0 = T.evaluate_position(0.06, 0.0, 3.0, 0.0, 3.0 / 0.379, SOILS["loam"], TYRE_F, OPTS)
    p1 = T.evaluate_position(0.06, 0.1, 3.0, 0.0, 3.0 / 0.379, SOILS["loam"], TYRE_F, OPTS)
    assert p1[C.FZ] - p0[C.FZ] == pytest.approx(400.0, rel=1e-9)
    # a fast rebound cannot make the soil pull on the tyre
    p2 = T.evaluate_position(0.06, -100.0, 3.0, 0.0, 3.0 / 0.379, SOILS["loam"], TYRE_F, OPTS)
    assert p2[C.FZ] == 0.0


def test_vertical_force_grows_with_penetration():
    pen = np.linspace(0.001, 0.15, 60)
    fz = T.evaluate_position(pen, 0.0, 3.0, 0.0, 3.0 / 0.379, SOILS["sand"], TYRE_F, OPTS)[:, C.FZ]
    assert np.all(np.diff(fz) > 0.0)


def test_wheel_in_air_and_modes():
    r = T.evaluate_position(-0.01, 0.0, 3.0, 0.0, 8.0, SOILS["clay"], TYRE_F, OPTS)
    assert r[C.MODE] == C.MODE_AIR and r[C.FZ] == 0.0 and r[C.FX] == 0.0
    assert at(0.0, 0.1)[C.MODE] == C.MODE_AIR
    # firm clay and the dry sand (kphi 23) flatten the tyre (elastic mode), the soft wet
    # loam does not (rigid mode)
    assert at(6000.0, 0.1, soil="clay")[C.MODE] == C.MODE_ELASTIC
    assert at(6000.0, 0.1, soil="sand")[C.MODE] == C.MODE_ELASTIC
    assert at(6000.0, 0.1, soil="loam")[C.MODE] == C.MODE_RIGID


def test_slip_definition_eq_3_37():
    out = T.evaluate_load(6000.0, 2.0, 0.0, 2.5 / 0.379, SOILS["loam"], TYRE_F, OPTS)
    assert out[C.SLIP] == pytest.approx(0.2)        # driven: (2.5 - 2)/2.5
    out = T.evaluate_load(6000.0, 2.5, 0.0, 2.0 / 0.379, SOILS["loam"], TYRE_F, OPTS)
    assert out[C.SLIP] == pytest.approx(-0.2)       # braked: (2 - 2.5)/2.5
    assert at(6000.0, 1.0)[C.SLIP] == 1.0
    assert at(6000.0, -1.0)[C.SLIP] == -1.0


def test_lower_inflation_pressure_lowers_sinkage_and_compaction_resistance():
    # ch. 4.4.1.2 on the soft loam and sand: a larger contact at lower pressure
    for soil in ("loam", "sand"):
        lo = at(6000.0, 0.1, soil=soil, tyre=TYRE_F._replace(inflation_pressure=1.2e5))
        hi = at(6000.0, 0.1, soil=soil, tyre=TYRE_F._replace(inflation_pressure=3.3e5))
        assert lo[C.SINKAGE] < hi[C.SINKAGE]
        assert lo[C.RR_EXTERNAL] < hi[C.RR_EXTERNAL]
        assert lo[C.CONTACT_LENGTH] > hi[C.CONTACT_LENGTH]


def test_elastic_tyre_sinks_less_than_rigid_wheel():
    for soil in SOILS:
        assert at(6000.0, 0.1, soil=soil)[C.SINKAGE_STATIC] < \
            at(6000.0, 0.1, soil=soil, opts=OPTS_RIGID)[C.SINKAGE_STATIC]


@pytest.mark.parametrize("soil", ["clay", "loam", "sand"])
def test_net_tractive_force_versus_slip(soil):
    slips = np.array([0.0, 0.05, 0.1, 0.2, 0.3, 0.45, 0.6, 0.8])
    fx = np.array([at(6000.0, i, soil=soil)[C.FX] for i in slips])
    assert fx[0] < 0.0                          # rolling resistance at zero slip
    assert np.all(np.diff(fx) > 0.0)            # grows with slip ...
    slope = np.diff(fx) / np.diff(slips)
    assert slope[-1] < 0.25 * slope[0]          # ... towards a plateau


def test_excessive_slip_sinkage_costs_traction():
    # 3.2.9 / 4.4.1.2: slip sinkage adds sinkage and rolling resistance at high slip
    on = at(6000.0, 0.9, soil="sand")
    off = at(6000.0, 0.9, soil="sand", opts=T.make_options(slip_sinkage=False))
    assert on[C.SINKAGE_SLIP] > 0.0 and off[C.SINKAGE_SLIP] == 0.0
    assert on[C.FX] < off[C.FX]
    assert on[C.RR_EXTERNAL] > off[C.RR_EXTERNAL]


@pytest.mark.parametrize("soil", ["clay", "loam", "sand"])
def test_lateral_force_grows_with_slip_angle_and_falls_with_slip(soil):
    alphas = [1.0, 2.0, 5.0, 10.0, 20.0]
    fy = [at(6000.0, 0.05, a, soil)[C.FY] for a in alphas]
    assert fy[0] > 0.0 and np.all(np.diff(fy) > 0.0)
    fy_s = [at(6000.0, i, 5.0, soil)[C.FY] for i in (0.0, 0.1, 0.3, 0.6, 0.9)]
    assert np.all(np.diff(fy_s) < 0.0)
    # the lateral force opposes the lateral sliding of the hub
    assert at(6000.0, 0.05, -5.0, soil)[C.FY] == pytest.approx(-fy[2], rel=1e-9)


def test_bulldozing_component_eq_3_44():
    r = at(6000.0, 0.0, 10.0, "sand")
    assert r[C.FY_BULLDOZE] == pytest.approx(r[C.RR_EXTERNAL] * math.sin(math.radians(10.0)),
                                             rel=1e-3)
    assert r[C.FY] == pytest.approx(r[C.FY_SHEAR] + r[C.FY_BULLDOZE], rel=1e-12)


@pytest.mark.parametrize("soil", ["clay", "loam", "sand"])
@pytest.mark.parametrize("slip", [0.1, 0.8])
def test_second_pass_rolls_easier(soil, slip):
    # at slip 0.8 the slip sinkage (eq. 3.48) is costed on the shifted plastic branch of the
    # rut (eq. 3.31): the following wheel does not pay again for the compacted depth
    first = at(6000.0, slip, soil=soil)
    rut = (first[C.RUT_DEPTH_OUT], first[C.RUT_PRESSURE_OUT], first[C.RUT_PASSES_OUT])
    second = at(6000.0, slip, soil=soil, rut=rut)
    assert second[C.RR_EXTERNAL] < first[C.RR_EXTERNAL]
    assert second[C.RUT_PASSES_OUT] == 2.0
    assert second[C.SINKAGE] >= first[C.RUT_DEPTH_OUT]
    # multi-pass off: the rut is ignored
    ignored = at(6000.0, slip, soil=soil, rut=rut, opts=T.make_options(multipass=False))
    assert ignored[C.RR_EXTERNAL] == pytest.approx(first[C.RR_EXTERNAL], rel=1e-12)


def test_braked_and_reversing_wheels():
    fwd = at(6000.0, 0.3)
    brk = at(6000.0, -0.3)
    assert brk[C.FX] < 0.0 and brk[C.DRIVE_TORQUE] < 0.0 < fwd[C.DRIVE_TORQUE]
    rev = T.evaluate_load(6000.0, -3.0 * 0.7, 0.0, -3.0 / 0.379, SOILS["loam"], TYRE_F, OPTS)
    assert rev[C.FX] == pytest.approx(-fwd[C.FX], rel=1e-9)
    assert rev[C.DRIVE_TORQUE] == pytest.approx(-fwd[C.DRIVE_TORQUE], rel=1e-9)


def test_wheel_at_rest_feels_no_horizontal_force():
    r = T.evaluate_load(6000.0, 0.0, 0.0, 0.0, SOILS["loam"], TYRE_F, OPTS)
    assert r[C.FX] == 0.0 and r[C.FY] == 0.0 and r[C.DRIVE_TORQUE] == 0.0
    assert r[C.FZ] == pytest.approx(6000.0, rel=1e-6)


finite = st.floats(-50.0, 50.0)


@settings(max_examples=50, deadline=None)
@given(pen=st.floats(-0.2, 0.5), rate=finite, vx=finite, vy=finite,
       omega=st.floats(-150.0, 150.0), soil=st.sampled_from(["clay", "loam", "sand"]),
       rigid=st.booleans(), wr=st.booleans(), rut=st.floats(0.0, 0.2))
def test_position_outputs_finite(pen, rate, vx, vy, omega, soil, rigid, wr, rut):
    o = T.make_options(rigid=rigid, wong_reece=wr)
    r = T.evaluate_position(pen, rate, vx, vy, omega, SOILS[soil], TYRE_F, o, rut, 1e5, 1.0)
    assert np.all(np.isfinite(r))
    assert r[C.FZ] >= 0.0 and -1.0 <= r[C.SLIP] <= 1.0


@settings(max_examples=40, deadline=None)
@given(load=st.floats(-100.0, 1e5), slip=st.sampled_from([-1.0, -0.5, 0.0, 0.5, 1.0]),
       alpha=st.floats(-89.0, 89.0), speed=st.floats(0.0, 30.0),
       soil=st.sampled_from(["clay", "loam", "sand"]), rigid=st.booleans())
def test_load_outputs_finite(load, slip, alpha, speed, soil, rigid):
    o = T.make_options(rigid=rigid)
    r = at(load, slip, alpha, soil, opts=o, speed=speed)
    assert np.all(np.isfinite(r))
    # below v_eps of forward speed the slip is regularised towards 0
    if load > 0 and speed * math.cos(math.radians(alpha)) > 1.001 * o.v_eps:
        assert r[C.SLIP] == pytest.approx(slip, abs=1e-12)


@settings(max_examples=30, deadline=None)
@given(load=st.floats(500.0, 20000.0), factor=st.floats(1.05, 2.0),
       soil=st.sampled_from(["clay", "loam", "sand"]), rigid=st.booleans())
def test_sinkage_grows_with_load_and_falls_with_width(load, factor, soil, rigid):
    o = T.make_options(rigid=rigid, slip_sinkage=False)
    base_row = at(load, 0.1, soil=soil, opts=o)
    heavy = at(load * factor, 0.1, soil=soil, opts=o)
    # a wheel buried to 0.95 R cannot carry more load: outside the model's range
    assume(heavy[C.FZ] == pytest.approx(load * factor, rel=1e-4))
    base = base_row[C.SINKAGE]
    assert heavy[C.SINKAGE] > base
    wide = TYRE_F._replace(width=TYRE_F.width * factor)
    assert at(load, 0.1, soil=soil, opts=o, tyre=wide)[C.SINKAGE] < base


@settings(max_examples=30, deadline=None)
@given(load=st.floats(2000.0, 9000.0), p1=st.floats(1.0, 3.4), dp=st.floats(0.1, 1.5),
       soil=st.sampled_from(["loam", "sand"]))
def test_inflation_pressure_property(load, p1, dp, soil):
    # ch. 4.4.1.2: on soft soil a lower inflation pressure lowers sinkage and compaction
    # resistance and lengthens the contact
    lo = at(load, 0.1, soil=soil, tyre=TYRE_F._replace(inflation_pressure=p1 * 1e5))
    hi = at(load, 0.1, soil=soil, tyre=TYRE_F._replace(inflation_pressure=(p1 + dp) * 1e5))
    assert lo[C.SINKAGE] < hi[C.SINKAGE]
    assert lo[C.RR_EXTERNAL] < hi[C.RR_EXTERNAL]


@settings(max_examples=20, deadline=None)
@given(load=st.floats(1000.0, 9000.0), soil=st.sampled_from(["clay", "loam", "sand"]),
       pressure=st.floats(1.2, 3.5))
def test_net_tractive_force_property(load, soil, pressure):
    tyre = TYRE_F._replace(inflation_pressure=pressure * 1e5)
    slips = np.array([0.0, 0.1, 0.3, 0.6, 0.8])
    fx = np.array([at(load, i, soil=soil, tyre=tyre)[C.FX] for i in slips])
    assert fx[0] < 0.0 and np.all(np.diff(fx) > 0.0)
    slope = np.diff(fx) / np.diff(slips)
    assert slope[-1] < 0.25 * slope[0]          # towards a plateau


def test_rolling_resistance_correction_adds_coefficient_times_load():
    s = T.soil_from_config(load_soil("loam").model_copy(update={"rolling_resistance_correction_mode": "additive"}))
    assert SOILS["loam"].rolling_resistance_correction == 0.0  # not applied by default
    with_c = at(6000.0, 0.1, soil=s)
    without = at(6000.0, 0.1, soil=s._replace(rolling_resistance_correction=0.0))
    assert with_c[C.RR_EXTERNAL] - without[C.RR_EXTERNAL] == pytest.approx(0.144 * 6000.0, rel=1e-6)
    assert with_c[C.FX] == pytest.approx(without[C.FX] - 0.144 * 6000.0, rel=1e-3)


def test_compaction_capability_controls_the_second_pass():
    s = SOILS["loam"]
    sinks = []
    for kappa in (1.0, 0.6, 0.2):
        soil = s._replace(compaction_capability=kappa)
        first = at(6000.0, 0.1, soil=soil)
        assert first[C.RUT_PRESSURE_OUT] == pytest.approx(kappa * first[C.P_MAX])
        rut = (first[C.RUT_DEPTH_OUT], first[C.RUT_PRESSURE_OUT], 1.0)
        sinks.append(at(6000.0, 0.1, soil=soil, rut=rut)[C.SINKAGE_STATIC])
    assert sinks[0] < sinks[1] < sinks[2]


@settings(max_examples=30, deadline=None)
@given(load=st.floats(1000.0, 9000.0), soil=st.sampled_from(["clay", "loam", "sand"]),
       pressure=st.floats(1.2, 3.5), slip=st.floats(0.0, 0.6), a1=st.floats(0.5, 15.0),
       da=st.floats(0.5, 10.0))
def test_lateral_force_property(load, soil, pressure, slip, a1, da):
    # 3.2.8: the lateral force grows with the slip angle and falls as the longitudinal slip
    # takes up more of the friction circle (eq. 3.42-3.43)
    tyre = TYRE_F._replace(inflation_pressure=pressure * 1e5)
    small = at(load, slip, a1, soil, tyre=tyre)[C.FY]
    large = at(load, slip, a1 + da, soil, tyre=tyre)[C.FY]
    assert 0.0 < small < large
    assert at(load, min(slip + 0.3, 1.0), a1, soil, tyre=tyre)[C.FY] < small


@settings(max_examples=30, deadline=None)
@given(load=st.floats(1000.0, 9000.0), soil=st.sampled_from(["clay", "loam", "sand"]),
       pressure=st.floats(1.2, 3.5), slip=st.floats(-0.5, 0.8), rigid=st.booleans())
def test_second_pass_property(load, soil, pressure, slip, rigid):
    # 3.2.10: the following wheel in the rut of an identical wheel rolls easier
    tyre = TYRE_F._replace(inflation_pressure=pressure * 1e5)
    c_rr = SOILS[soil].rolling_resistance_correction

    def passes(opts):
        first = at(load, slip, soil=soil, tyre=tyre, opts=opts)
        rut = (first[C.RUT_DEPTH_OUT], first[C.RUT_PRESSURE_OUT], first[C.RUT_PASSES_OUT])
        return first, at(load, slip, soil=soil, tyre=tyre, opts=opts, rut=rut)

    def compaction(row):  # external rolling resistance less the soil's correction term
        return row[C.RR_EXTERNAL] - c_rr * row[C.FZ_STATIC]

    first, second = passes(T.make_options(rigid=rigid, slip_sinkage=False))
    if compaction(first) > 1.0:   # the first pass compacted the soil
        assert second[C.RR_EXTERNAL] <= first[C.RR_EXTERNAL] * (1.0 + 1e-12)
        assert compaction(second) < compaction(first)
        assert second[C.RR_TOTAL] < first[C.RR_TOTAL]
    else:  # hardly deforming clay under a light load: both passes roll alike
        assert abs(second[C.RR_EXTERNAL] - first[C.RR_EXTERNAL]) < 1.0


def test_tread_profile_factor_splits_shear_strength():
    # 3.2.12: eq. 3.52 (adhesion-limited) under the lugs, eq. 3.8 between them; the normal
    # pressure acts on the lug envelope, so the vertical equilibrium does not depend on eps_p
    rows = {}
    for mu in (0.3, 10.0):
        for eps in (0.5, 0.85, 1.0):
            tyre = TYRE_F._replace(mu=mu, profile_factor=eps)
            rows[mu, eps] = at(6000.0, 0.3, soil=SOILS["loam"]._replace(c=0.0), tyre=tyre,
                               opts=T.make_options(slip_sinkage=False))
    for key, r in rows.items():
        assert r[C.SINKAGE] == pytest.approx(rows[0.3, 0.5][C.SINKAGE], rel=1e-12)
    # without cohesion, mu = 10 > tan(phi) never limits: the profile factor has no effect
    assert rows[10.0, 0.5][C.FX] == pytest.approx(rows[10.0, 1.0][C.FX], rel=1e-12)
    # mu = 0.3 limits the lug share: a larger positive share gives less traction
    assert rows[0.3, 1.0][C.FX] < rows[0.3, 0.85][C.FX] < rows[0.3, 0.5][C.FX] < rows[10.0, 0.5][C.FX]


def test_declared_soil_coefficients_are_not_applied():
    # docs/soils.md: the slippery coefficient and the shearing offset of A.3 are declared data
    s = SOILS["sand"]
    for opts in (OPTS, OPTS_RIGID, T.make_options(rigid=True, wong_reece=True)):
        base = at(6000.0, 0.3, 5.0, s, opts=opts)
        other = at(6000.0, 0.3, 5.0, s._replace(slippery_coefficient=0.0, shearing_offset=0.0),
                   opts=opts)
        assert np.array_equal(base, other)


def test_wong_reece_option_ignores_as2tm_coefficients():
    # the Wong-Reece option is the classical rigid wheel on virgin soil (schema descriptions)
    wr = T.make_options(rigid=True, wong_reece=True)
    s = SOILS["loam"]._replace(rolling_resistance_correction=0.144)
    base = at(6000.0, 0.2, soil=s, opts=wr)
    other = at(6000.0, 0.2, soil=s._replace(rolling_resistance_correction=0.0,
                                           compaction_capability=0.2), opts=wr)
    assert np.array_equal(base, other)
    assert base[C.RUT_PRESSURE_OUT] == 0.0 and base[C.FY] == 0.0


@settings(max_examples=200, deadline=None)
@given(soil=st.sampled_from(["clay", "loam", "sand"]), pen0=st.floats(0.01, 0.06),
       dpen=st.floats(-2e-4, 2e-4), slip=st.floats(-0.3, 0.9), rigid_rut=st.booleans())
def test_warm_started_contact_equals_the_cold_one(soil, pen0, dpen, slip, rigid_rut):
    # the simulator's RK4 loop starts each wheel's equilibrium from its previous solution;
    # along a slowly changing path it must give the history-free result within the root
    # tolerance, also when the previous solution no longer brackets the root
    from awdcli.terra.contact import warm_start, wheel_position, wheel_position_warm

    opts = T.make_options()
    row = opts.warm[0]
    warm_start(opts.warm, True)
    rut = (0.01, 2e4, 1.0) if rigid_rut else (0.0, 0.0, 0.0)
    vx, vy, om = T.operating_point(slip, 0.02, 3.0, TYRE_F.rolling_radius)
    cold, warm = np.empty(C.N_OUT), np.empty(C.N_OUT)
    for k in range(40):
        pen = pen0 + k * dpen + (0.01 if k == 20 else 0.0)  # a jump the warm bracket misses
        wheel_position(pen, 0.0, vx, vy, om, *rut, SOILS[soil], TYRE_F, opts, cold)
        wheel_position_warm(pen, 0.0, vx, vy, om, *rut, SOILS[soil], TYRE_F, opts, row, warm)
        if cold[C.FZ] > 1.0:
            # forces within the root tolerance (|g| < 1e-7 of the full-deflection force: about
            # 0.03 N at 200 N on clay), and the other outputs within the same relative band
            f = [C.FX, C.FY, C.FZ, C.MZ]
            np.testing.assert_allclose(warm[f], cold[f], rtol=5e-4, atol=1e-5 * cold[C.FZ])
            g = [k for k in range(C.N_OUT) if k not in f]
            np.testing.assert_allclose(warm[g], cold[g], rtol=5e-4, atol=1e-5)
        else:  # a grazing contact: geometry (substitution radius, peak pressure) is
            # ill-conditioned at a few micrometres of sinkage, the forces are not
            np.testing.assert_allclose(warm[[C.FX, C.FY, C.FZ, C.MZ]], cold[[C.FX, C.FY, C.FZ, C.MZ]], atol=1e-3)
    assert row[T.params.WARM_VALID] == 1.0
