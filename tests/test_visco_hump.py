"""Hump sub-models: slider bearing (5.52-5.56), K_c (5.58), twist (5.78-5.88), Coulomb (5.73-5.77)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from awdcli.config import load_device, load_fluid
from awdcli.visco.hump import (
    axial_force,
    coulomb_torque,
    coulomb_twist,
    shear_twist,
    slider_load,
    torsional_rigidity,
    wedge_factor,
    xi_stop,
)
from awdcli.visco.params import from_config


@pytest.fixture(scope="module")
def vc():
    return from_config(load_device("vc"), load_fluid("vc"))


def _reynolds_load(mu, u, l, h_in, h_out):
    """Load of a linear-wedge film from the 1-D Reynolds equation, integrated numerically."""
    h = lambda x: h_in + (h_out - h_in) * x / l  # noqa: E731
    i2 = quad(lambda x: h(x) ** -2, 0, l, epsrel=1e-13)[0]
    i3 = quad(lambda x: h(x) ** -3, 0, l, epsrel=1e-13)[0]
    hm = i2 / i3  # p(0) = p(l) = 0
    p = lambda x: quad(lambda s: 6 * mu * u * (h(s) - hm) / h(s) ** 3, 0, x, epsrel=1e-10)[0]  # noqa: E731
    return quad(p, 0, l, epsrel=1e-10)[0]


@pytest.mark.parametrize("h_in,h_out", [(60e-6, 20e-6), (200e-6, 190e-6), (20e-6, 60e-6), (35e-6, 1e-6)])
def test_slider_load_is_the_reynolds_solution(h_in, h_out):
    w = slider_load(10.0, 0.6, 0.0108, h_in, h_out)
    ref = _reynolds_load(10.0, 0.6, 0.0108, h_in, h_out)
    assert w == pytest.approx(ref, rel=1e-6)
    assert (w > 0) == (h_in > h_out)  # converging film carries load, diverging film sucks


def test_slider_textbook_closed_form():
    # Hamrock: W = 6 mu U l^2/(h1-h2)^2 [ln(h1/h2) - 2 (h1-h2)/(h1+h2)], h1 = 2 h2:
    # = 6 mu U l^2 / h2^2 * (ln 2 - 2/3)
    mu, u, l, h2 = 2.0, 1.5, 0.01, 1e-4
    assert slider_load(mu, u, l, 2 * h2, h2) == pytest.approx(6 * mu * u * l**2 / h2**2 * (math.log(2) - 2 / 3), rel=1e-12)
    assert slider_load(mu, u, l, h2, h2) == 0.0


def test_wedge_factor_series_is_continuous():
    for k in (-0.0099, 0.0099, 0.0101, -0.0101):
        exact = math.log1p(k) - 2 * k / (2 + k)
        assert wedge_factor(k) == pytest.approx(exact, rel=1e-9)


@settings(max_examples=40, deadline=None)
@given(h=st.floats(5e-6, 3e-4), r=st.floats(1.001, 5.0), u=st.floats(0.01, 2.0))
def test_slider_antisymmetric_and_grows_as_the_film_thins(h, r, u):
    w = slider_load(5.0, u, 0.01, r * h, h)
    assert slider_load(5.0, u, 0.01, h, r * h) == pytest.approx(-w, rel=1e-9)
    assert slider_load(5.0, u, 0.01, 0.5 * r * h, 0.5 * h) > w


def test_coulomb_torque_eq_5_76_hand_calculation(vc):
    # 24 tabs x 10 N on the tab annulus 45.47..58.53 mm, eta = 0.1, 27 plates:
    # P_c = 240 / (pi (0.05853^2 - 0.04547^2)); T = 27 * 2/3 * 0.1 * P_c * pi * (0.05853^3 - 0.04547^3)
    pc = 240.0 / (math.pi * (0.05853**2 - 0.04547**2))
    expect = 27 * 2 / 3 * 0.1 * pc * math.pi * (0.05853**3 - 0.04547**3)
    assert coulomb_torque(10.0, vc) == pytest.approx(expect, rel=1e-12)
    assert expect == pytest.approx(33.87, rel=1e-3)  # = 27 * 0.1 * 240 N * 52.27 mm (effective radius)


def test_tab_twist_signs_and_coulomb_twist(vc):
    s = vc.gap_m
    assert shear_twist(10.0, s, s, 350.0, vc) == 0.0
    narrow2 = shear_twist(10.0, 1.3 * s, 0.7 * s, 350.0, vc)
    assert narrow2 > 0.0
    assert shear_twist(10.0, 0.7 * s, 1.3 * s, 350.0, vc) == pytest.approx(-narrow2, rel=1e-12)
    assert shear_twist(20.0, 1.3 * s, 0.7 * s, 350.0, vc) > narrow2
    # eq. 5.86: eta F t L / (4 K G), K G = G l t^3 / 3
    kg = 1e11 * vc.tab_width_m * 0.0005588**3 / 3
    assert torsional_rigidity(vc) == pytest.approx(kg, rel=1e-12)
    assert coulomb_twist(50.0, vc) == pytest.approx(0.1 * 50.0 * 0.0005588 * (0.05853 - 0.04547) / (4 * kg), rel=1e-12)


def test_axial_force_is_eq_5_58_alone_by_default(vc):
    # 5.4.1: "the net axial force exerted on the tab is the sum of the integrated pressures on
    # its side-1 and side-2", P = P1 + K_c P2; no centring term unless asked for
    assert not vc.centring_lift
    for p_bulk in (1.2e5, 5e6, 5e8):
        for xi in (0.0, 0.4, 0.8):
            f, _, wedge = axial_force(10.0, xi, 0.0, 400.0, p_bulk, vc)
            assert f == wedge and f > 0.0
    lifted = vc._replace(centring_lift=True)
    f_lift, _, wedge = axial_force(10.0, 0.8, 0.0, 400.0, 1.2e5, lifted)
    assert f_lift < wedge


def test_vapour_pressure_default_lets_side_2_drop_below_ambient(vc):
    # 5.4.1: side 2 "experiences a corresponding drop in pressure below the ambient pressure
    # such that it is limited by the effective vapour pressure": at the filling pressure the
    # suction still acts (the fluid's own vapour pressure, about 0 Pa, is the limit)
    assert vc.vapour_pressure_Pa == 0.0
    _, _, wedge_fill = axial_force(10.0, 0.0, 0.0, 400.0, vc.fill_pressure_Pa, vc)
    _, _, wedge_p1 = axial_force(10.0, 0.0, 0.0, 400.0, vc.fill_pressure_Pa, vc._replace(vapour_pressure_Pa=vc.fill_pressure_Pa))
    assert wedge_fill > wedge_p1 > 0.0


def test_centring_option_holds_at_low_bulk_pressure_and_vanishes_at_high(vc):
    vc = vc._replace(centring_lift=True, vapour_pressure_Pa=101325.0)
    temp = 400.0
    # gas phase (bulk pressure near the vapour pressure): a restoring equilibrium exists
    f_mid, _, _ = axial_force(10.0, 0.0, 0.0, temp, 1.2e5, vc)
    f_far, _, _ = axial_force(10.0, 0.8, 0.0, temp, 1.2e5, vc)
    assert f_mid > 0.0 > f_far
    # liquid phase (bulk pressure far above): the net force pushes to contact everywhere
    for xi in (0.0, 0.4, 0.8, 0.95 * xi_stop(vc)):
        f, damping, wedge = axial_force(10.0, xi, 0.0, temp, 5e8, vc)
        assert f > 0.0 and damping > 0.0 and f == pytest.approx(wedge, rel=1e-12)


def test_kc_limits_side_2_suction_to_the_vapour_margin(vc):
    # wedge part b (P1 + K_c P2): at p_bulk = p_v the suction side contributes nothing
    b = vc.r_out_m - vc.r_slot_m
    _, _, wedge0 = axial_force(10.0, 0.0, 0.0, 400.0, vc.vapour_pressure_Pa, vc)
    s = vc.gap_m
    he = 0.5 * vc.edge_height_m
    from awdcli.visco.rheology import critical_shear_rate, density, nu_zero_shear

    f = vc.fluid
    mu = density(400.0, f) * nu_zero_shear(400.0, f) * (1 + 10.0 * vc.r_out_m / (s * critical_shear_rate(400.0, f))) ** f.slope_m
    p1 = slider_load(mu, 10.0 * vc.r_out_m, vc.tab_width_m, s + he, s - he)
    assert wedge0 == pytest.approx(b * p1, rel=1e-12)
    _, _, wedge_hi = axial_force(10.0, 0.0, 0.0, 400.0, 1e9, vc)
    assert wedge_hi == pytest.approx(2 * b * p1, rel=1e-9)  # full suction: K_c = 1


@pytest.mark.parametrize("device", ["lsd2", "vc"])
def test_plate_drift_at_the_centre_is_geometric_and_independent_of_viscosity(device):
    # with eq. 5.58 alone the centred plates drift at omega r_out h_e / (2 l): the wedge load
    # and the squeeze-film damping both scale with the film viscosity, so it cancels (LSD II
    # 0.0988 mm/s per rad/s by hand, 0.0995 in the code; VC 0.0892 / 0.0896): the plates
    # reach the stop after a given slip angle whatever the temperature (docs/visco.md)
    import numpy as np

    from awdcli.visco.unit import X_PLATE, evaluate, initial_state

    p = from_config(load_device(device), load_fluid(device))
    hand = p.r_out_m * p.edge_height_m / (2.0 * p.tab_width_m)  # [m/s per rad/s]
    speeds = []
    for temp_K in (300.0, 400.0, 450.0):
        for dw in (0.5, 2.0, 5.0):
            _, dx, _ = evaluate(dw, initial_state(p, temp_K), p)
            speeds.append(dx[X_PLATE] * p.gap_m / dw)
    speeds = np.asarray(speeds)
    assert speeds == pytest.approx(speeds[0], rel=1e-6)
    assert speeds[0] == pytest.approx(hand, rel=0.01)
