"""Viscous shear torque: closed forms 5.10 and 5.15-5.17, the closed form of eq. 5.4 against quadrature, fig. 5.9."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from awdcli.config import load_device, load_fluid
from awdcli.visco.params import SHEAR_LAW_POWER, from_config
from awdcli.visco.rheology import density, nu_zero_shear
from awdcli.visco.shear import (
    face_torque,
    pack_torque,
    pack_torque_array,
    torque_newtonian,
    torque_power_law,
    torque_tung_linden,
)

RPM = math.pi / 30.0


@pytest.fixture(scope="module")
def lsd2():
    return from_config(load_device("lsd2"), load_fluid("lsd2"), model="isothermal")


def test_newtonian_eq_5_10_hand_calculation():
    # LSD II (A.2): mu = 976 kg/m^3 * 0.08 m^2/s = 78.08 Pa s, S = 0.15 mm, K_p = 0.85,
    # r = 27.25 .. 39.8 mm, w = 100 rpm = 10.471976 rad/s:
    # T = pi * 0.85 * 78.08 * 10.471976 * (0.0398^4 - 0.02725^4) / (2 * 0.00015)
    #   = pi * 0.85 * 78.08 * 10.471976 * 1.9579e-6 / 3e-4 = 14.245 N m per surface
    t = torque_newtonian(100 * RPM, 0.00015, 78.08, 0.02725, 0.0398, 0.85)
    assert t == pytest.approx(14.245, rel=1e-3)
    assert torque_newtonian(-100 * RPM, 0.00015, 78.08, 0.02725, 0.0398, 0.85) == pytest.approx(-t)


def test_newtonian_pack_is_26_surfaces_of_eq_5_10(lsd2):
    p = lsd2._replace(model=0)
    mu = density(298.15, p.fluid) * nu_zero_shear(298.15, p.fluid)
    one = math.pi * p.area_factor * mu * 5.0 * (p.r_out_m**4 - p.r_in_m**4) / (2 * p.gap_m)
    assert pack_torque(5.0, 0.0, 298.15, p) == pytest.approx(26 * one, rel=1e-12)


def test_power_law_matches_eq_5_15_and_reduces_to_5_10_for_m_zero():
    args = dict(gap_m=1.5e-4, rho=976.0, nu_T=0.08, gc=80.0, r_in_m=0.02725, r_out_m=0.0398, area_factor=0.85)
    w = 7.0
    # m = 0: eq. 5.15 is eq. 5.10
    t0 = torque_power_law(w, args["gap_m"], args["rho"], args["nu_T"], args["gc"], 0.0,
                          args["r_in_m"], args["r_out_m"], args["area_factor"])
    tn = torque_newtonian(w, args["gap_m"], 976.0 * 0.08, args["r_in_m"], args["r_out_m"], args["area_factor"])
    assert t0 == pytest.approx(tn, rel=1e-12)
    # m = -0.85: eq. 5.15 against direct quadrature of eq. 5.13 with the power law 5.5
    m = -0.85

    def integrand(r):
        gamma = w * r / args["gap_m"]
        return 976.0 * 0.08 * (gamma / 80.0) ** m * gamma * r * r

    ref = 2 * math.pi * 0.85 * quad(integrand, 0.02725, 0.0398, epsabs=0, epsrel=1e-12)[0]
    t = torque_power_law(w, args["gap_m"], 976.0, 0.08, 80.0, m, 0.02725, 0.0398, 0.85)
    assert t == pytest.approx(ref, rel=1e-9)
    # T = K_s w^(1+m), eq. 5.16
    assert torque_power_law(2 * w, 1.5e-4, 976.0, 0.08, 80.0, m, 0.02725, 0.0398, 0.85) / t == pytest.approx(2 ** (1 + m))


def test_tung_linden_quadrature_and_high_rate_limit():
    m = -0.3586

    def integrand(r, w):
        gamma = w * r / 1.905e-4
        return 976.0 * 0.03 * (1 + gamma / 100.0) ** m * gamma * r * r

    for w in (0.01, 1.0, 10.0, 100.0):
        ref = 2 * math.pi * 0.73 * quad(integrand, 0.035584, 0.05853, args=(w,), epsrel=1e-12)[0]
        t = torque_tung_linden(w, 1.905e-4, 976.0, 0.03, 100.0, m, 0.035584, 0.05853, 0.73)
        assert t == pytest.approx(ref, rel=1e-8)
    # gamma >> gc: eq. 5.4 -> eq. 5.5 (relative difference about |m| gc / gamma)
    w = 5000.0
    tl = torque_tung_linden(w, 1.905e-4, 976.0, 0.03, 100.0, m, 0.035584, 0.05853, 0.73)
    pl = torque_power_law(w, 1.905e-4, 976.0, 0.03, 100.0, m, 0.035584, 0.05853, 0.73)
    assert tl == pytest.approx(pl, rel=2e-4)
    # low shear: Newtonian slope (finite, unlike the power law)
    t_small = torque_tung_linden(1e-6, 1.905e-4, 976.0, 0.03, 100.0, m, 0.035584, 0.05853, 0.73)
    assert t_small == pytest.approx(torque_newtonian(1e-6, 1.905e-4, 29.28, 0.035584, 0.05853, 0.73), rel=1e-5)


def test_shear_law_switch_uses_power_law(lsd2):
    p = lsd2._replace(shear_law=SHEAR_LAW_POWER)
    f = p.fluid
    expect = torque_power_law(3.0, p.gap_m, density(310.0, f), nu_zero_shear(310.0, f), f.shear_rate_crit_1ps,
                              f.slope_m, p.r_in_m, p.r_out_m, p.area_factor)
    assert face_torque(3.0, p.gap_m, 310.0, p) == pytest.approx(expect, rel=1e-12)


def test_fig_5_9_torque_rises_as_the_plate_leaves_the_middle(lsd2):
    xi = [-0.8, -0.4, 0.0, 0.4, 0.8]
    t = pack_torque_array(10.0, xi, 300.0, lsd2)
    assert t[0] == pytest.approx(t[4], rel=1e-12) and t[1] == pytest.approx(t[3], rel=1e-12)
    assert t[2] < t[3] < t[4]


@settings(max_examples=40, deadline=None)
@given(
    w=st.floats(0.01, 50.0),
    k=st.floats(1.01, 3.0),
    temp=st.floats(280.0, 450.0),
    xi=st.floats(-0.9, 0.9),
)
def test_torque_monotone_in_speed_and_temperature(lsd2, w, k, temp, xi):
    t = pack_torque(w, xi, temp, lsd2)
    assert t > 0.0
    assert pack_torque(k * w, xi, temp, lsd2) > t
    assert pack_torque(w, xi, temp + 10.0, lsd2) < t
    assert pack_torque(-w, xi, temp, lsd2) == pytest.approx(-t)


def test_tung_linden_with_m_zero_is_eq_5_10():
    t = torque_tung_linden(7.0, 1.5e-4, 976.0, 0.08, 80.0, 0.0, 0.02725, 0.0398, 0.85)
    assert t == pytest.approx(torque_newtonian(7.0, 1.5e-4, 976.0 * 0.08, 0.02725, 0.0398, 0.85), rel=1e-12)


@settings(max_examples=60, deadline=None)
@given(w=st.floats(0.05, 60.0), temp=st.floats(280.0, 450.0), xi=st.floats(-0.9, 0.9),
       law=st.sampled_from(["newtonian", "tung_linden", "power"]), sign=st.sampled_from([-1.0, 1.0]))
def test_pack_torque_slope_is_its_derivative(lsd2, w, temp, xi, law, sign):
    # the driveline's massless solve takes Newton steps with this slope (awdcli.drivetrain.kernel)
    from awdcli.visco.params import MODEL_NEWTONIAN
    from awdcli.visco.shear import fluid_props, pack_torque_props, pack_torque_slope_props

    p = {"newtonian": lsd2._replace(model=MODEL_NEWTONIAN), "tung_linden": lsd2,
         "power": lsd2._replace(shear_law=SHEAR_LAW_POWER)}[law]
    rho, nu, gc = fluid_props(temp, p)
    w = sign * w
    t, slope = pack_torque_slope_props(w, xi, rho, nu, gc, p)
    assert t == pytest.approx(pack_torque_props(w, xi, rho, nu, gc, p), rel=1e-12)
    h = 1e-6 * abs(w)
    fd = (pack_torque_props(w + h, xi, rho, nu, gc, p) - pack_torque_props(w - h, xi, rho, nu, gc, p)) / (2 * h)
    assert slope > 0.0
    assert slope == pytest.approx(fd, rel=1e-5)


# the closed form of the Tung-Linden integrals (awdcli.visco.shear.face_moments)
_S, _MU0, _GC = 1.9e-4, 30.0, 100.0
_RI, _RS, _RO = 0.0356, 0.050, 0.0585
_T_SWITCH_W = 0.25 * _S * _GC / _RO  # the speed at which t(r_out) = T_SERIES


def _reference_moments(w, m):
    def tau(r):
        g = w * r / _S
        return _MU0 * (1.0 + g / _GC) ** m * g

    def dtau(r):
        g = w * r / _S
        return _MU0 * (1.0 + g / _GC) ** m * (1.0 + m * g / (_GC + g)) * r / _S

    kw = {"epsabs": 0.0, "epsrel": 1e-13, "limit": 200}
    return (quad(lambda r: tau(r) * r * r, _RI, _RO, **kw)[0],
            quad(lambda r: dtau(r) * r * r, _RI, _RO, **kw)[0],
            quad(lambda r: tau(r) * (r - _RS), _RS, _RO, **kw)[0])


@pytest.mark.parametrize("m", [0.0, -0.3586, -0.85, -0.999])
@pytest.mark.parametrize("w", [1e-7, 1e-3, 0.03, _T_SWITCH_W * (1 - 1e-12), _T_SWITCH_W * (1 + 1e-12),
                               0.2, 1.0, 10.0, 300.0, 1e4])
def test_tung_linden_closed_form_against_adaptive_quadrature(w, m):
    """Torque moment, its slope and the tab twist moment against scipy's adaptive quadrature
    of eq. 5.4/5.6/5.83, on both sides of the switch from the series to the closed form
    (``t(r_out) = 0.25``), from the Newtonian range to far above ``gc``."""
    from awdcli.visco.shear import face_moments

    torque, slope, twist, f_out = face_moments(w, _S, _MU0, _GC, m, _RI, _RS, _RO, True)
    ref = _reference_moments(w, m)
    assert torque == pytest.approx(ref[0], rel=1e-10)
    assert slope == pytest.approx(ref[1], rel=1e-10)
    assert twist == pytest.approx(ref[2], rel=1e-10)
    assert f_out == pytest.approx((1.0 + w * _RO / (_S * _GC)) ** m, rel=1e-14)


def test_tung_linden_primitives_hand_values_and_continuity():
    """``Phi_k(t) = int_0^t (1+s)^m s^k ds``: with m = 0 it is ``t^(k+1) / (k+1)``; with
    m = -0.5 and t = 3, ``Phi_1 = int_1^4 (u^0.5 - u^-0.5) du = 8/3``; the series and the
    closed form meet at t = 0.25."""
    from awdcli.visco.shear import T_SERIES, tl_primitives

    for t in (0.05, 0.25, 2.0):
        p1, p2, p3, f = tl_primitives(t, 0.0)
        assert (p1, p2, p3, f) == pytest.approx((t**2 / 2, t**3 / 3, t**4 / 4, 1.0), rel=1e-13)
    p1, _, _, f = tl_primitives(3.0, -0.5)
    assert p1 == pytest.approx(8.0 / 3.0, rel=1e-14) and f == pytest.approx(0.5, rel=1e-15)
    for m in (-0.2, -0.6, -0.95):
        below = tl_primitives(T_SERIES * (1 - 1e-13), m)
        above = tl_primitives(T_SERIES, m)
        for a, b in zip(below, above):
            assert a == pytest.approx(b, rel=1e-10)


def test_tung_linden_at_rest_is_the_newtonian_slope():
    from awdcli.visco.shear import face_moments

    torque, slope, twist, f_out = face_moments(0.0, _S, _MU0, _GC, -0.5, _RI, _RS, _RO, True)
    assert (torque, twist, f_out) == (0.0, 0.0, 1.0)
    assert slope == pytest.approx(_MU0 * (_RO**4 - _RI**4) / (4 * _S), rel=1e-14)
