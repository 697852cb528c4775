"""Viscous shear torque of one shear surface and of a plate pack (thesis 5.3).

One shear surface is the annulus ``r_in <= r <= r_out`` of an inner plate facing an outer
plate across a gap ``S``, relative speed ``w``; shear rate ``gamma = w r / S`` (eq. 5.8),
torque ``T = 2 pi K_p int tau(gamma) r^2 dr`` (eq. 5.6, 5.11).

* Newtonian (eq. 5.9, 5.10): ``T = pi K_p mu w (r_out^4 - r_in^4) / (2 S)``.
* Power law, eq. 5.5 ``nu = nu_T (gamma / gc)^m`` (eq. 5.12-5.17)::

      T = 2 pi K_p rho nu_T gc^(-m) (w / S)^(1+m) (r_out^(4+m) - r_in^(4+m)) / (4+m)

  which is eq. 5.10 for m = 0.  Reading of the garbled 5.15-5.17: the constant
  ``K_s = 2 pi K_p rho nu_T gc^(-m) S^(-(1+m)) (r_out^(4+m) - r_in^(4+m)) / (4+m)`` and
  ``T = K_s w^(1+m)`` (eq. 5.16).
* Tung-Linden, eq. 5.4 ``nu = nu_T (1 + gamma / gc)^m``: the thesis integrates it
  numerically; it has a closed form.  With ``z = w / (S gc)`` and ``t = z r`` (``t`` is
  ``gamma / gc`` at radius r), ``int tau(gamma) r^2 dr = mu0 gc z^-3 [Phi_3(t)]`` with
  ``Phi_k(t) = int_0^t (1 + s)^m s^k ds``, and ``Phi_k`` is a sum of powers of ``1 + t``
  (binomial expansion of ``s^k = ((1 + s) - 1)^k``): :func:`tl_primitives`.  Below
  ``t = 0.25`` the binomial series of ``(1 + s)^m`` is summed instead (the closed form
  cancels there).  Relative error below 1e-11 against adaptive quadrature, with a
  logarithm and an exponential per radius instead of eight powers per face.
  Unlike eq. 5.5 it has a finite slope at w = 0, which the driveline integrators need.

A plate pack of ``N`` inner plates with an inner plate displaced axially by ``xi S``
(non-dimensional position ``xi`` in (-1, 1), fig. 5.9) has the gaps
``S1 = S (1 + xi)`` and ``S2 = S (1 - xi)`` on its two sides.

Signs: torques have the sign of ``w``.
"""

from __future__ import annotations

import math

import numpy as np

from awdcli.kernels import kernel, kernel_inline
from awdcli.visco.params import (
    MODEL_NEWTONIAN,
    SHEAR_LAW_POWER,
    UnitParams,
)
from awdcli.visco.rheology import critical_shear_rate, density, nu_zero_shear


@kernel
def torque_newtonian(w_radps, gap_m, mu_Pas, r_in_m, r_out_m, area_factor):
    """Newtonian torque of one shear surface, eq. 5.10 with K_p (5.11).

    Parameters
    ----------
    w_radps : float
        Relative speed [rad/s].
    gap_m : float
        Gap S [m].
    mu_Pas : float
        Dynamic viscosity [Pa s].
    r_in_m, r_out_m : float
        Annulus radii [m].
    area_factor : float
        K_p [-].

    Returns
    -------
    float
        Torque [N m], sign of ``w_radps``.
    """
    # eq. 5.10
    return math.pi * area_factor * mu_Pas * w_radps * (r_out_m**4 - r_in_m**4) / (2.0 * gap_m)


@kernel
def torque_power_law(w_radps, gap_m, rho, nu_T, gc, m, r_in_m, r_out_m, area_factor):
    """Isothermal non-Newtonian torque of one shear surface, eq. 5.15-5.17.

    ``w_radps``, ``gap_m``, ``r_in_m``, ``r_out_m`` and ``area_factor`` as in
    :func:`torque_newtonian`; ``rho`` density [kg/m^3], ``nu_T`` zero-shear kinematic
    viscosity at the fluid temperature [m^2/s], ``gc`` critical shear rate [1/s], ``m``
    slope of eq. 5.5 [-].  Returns the torque [N m] with the sign of ``w_radps``.
    """
    if w_radps == 0.0:
        return 0.0
    # eq. 5.17: K_s
    k_s = (
        2.0 * math.pi * area_factor * rho * nu_T * gc ** (-m) * gap_m ** (-(1.0 + m))
        * (r_out_m ** (4.0 + m) - r_in_m ** (4.0 + m)) / (4.0 + m)
    )
    # eq. 5.16: T = K_s w^(1+m)
    return math.copysign(k_s * abs(w_radps) ** (1.0 + m), w_radps)


@kernel
def fluid_state(temp_K, f):
    """Zero-shear dynamic viscosity [Pa s] and critical shear rate [1/s] at ``temp_K`` [K].

    ``f`` is the :class:`~awdcli.visco.rheology.FluidParams`; ``mu0 = rho nu_T``
    (eq. 5.1/5.2), ``gc`` of eq. 5.4.
    """
    return density(temp_K, f) * nu_zero_shear(temp_K, f), critical_shear_rate(temp_K, f)


T_SERIES = 0.25
"""Below this ``t = gamma / gc`` the Tung-Linden integrals are summed as a series [-]."""
N_SERIES = 28
"""Terms of that series (``0.25^28``: below the double precision)."""


@kernel
def tl_primitives(t, m):
    """``Phi_1, Phi_2, Phi_3`` of ``t`` and ``(1 + t)^m``, with
    ``Phi_k(t) = int_0^t (1 + s)^m s^k ds`` (the Tung-Linden integrals, eq. 5.4).

    ``t`` >= 0 [-] (``gamma / gc``), ``m`` the slope, -1 < m <= 0 [-].  With ``u = 1 + t``
    and ``E_i = (u^(m+1+i) - 1) / (m + 1 + i)``: ``Phi_1 = E_1 - E_0``,
    ``Phi_2 = E_2 - 2 E_1 + E_0``, ``Phi_3 = E_3 - 3 E_2 + 3 E_1 - E_0``; below
    :data:`T_SERIES` the series ``Phi_k = sum_j c_j t^(j+k+1) / (j+k+1)`` with the binomial
    coefficients ``c_j`` of ``(1 + s)^m``.
    """
    if t < T_SERIES:
        c = 1.0
        tj = 1.0  # t^j
        f = 0.0
        p1 = 0.0
        p2 = 0.0
        p3 = 0.0
        for j in range(N_SERIES):
            a = c * tj
            f += a
            p1 += a / (j + 2.0)
            p2 += a / (j + 3.0)
            p3 += a / (j + 4.0)
            c *= (m - j) / (j + 1.0)
            tj *= t
        t2 = t * t
        return p1 * t2, p2 * t2 * t, p3 * t2 * t2, f
    u = 1.0 + t
    m1 = m + 1.0
    e0 = math.expm1(m1 * math.log1p(t)) / m1
    a = 1.0 + m1 * e0  # u^(m+1)
    au = a * u
    e1 = (au - 1.0) / (m1 + 1.0)
    e2 = (au * u - 1.0) / (m1 + 2.0)
    e3 = (au * u * u - 1.0) / (m1 + 3.0)
    return e1 - e0, e2 - 2.0 * e1 + e0, e3 - 3.0 * e2 + 3.0 * e1 - e0, a / u


@kernel
def _torque_series(z, m, r_a, r_b):
    """``sum_j c_j z^j (r_b^(j+4) - r_a^(j+4)) / (j+4)`` and the same with the factor
    ``(j + 1)``: the torque moment over ``mu0 gc z`` and its slope over ``mu0 / S`` for
    ``z r_b`` < :data:`T_SERIES` (no division by a small ``z``)."""
    c = 1.0
    zj = 1.0
    pa = r_a ** 4
    pb = r_b ** 4
    acc = 0.0
    dacc = 0.0
    for j in range(N_SERIES):
        term = c * zj * (pb - pa) / (j + 4.0)
        acc += term
        dacc += (j + 1.0) * term
        c *= (m - j) / (j + 1.0)
        zj *= z
        pa *= r_a
        pb *= r_b
    return acc, dacc


@kernel
def _twist_series(z, m, r_s, r_o):
    """``sum_j c_j z^j int_{r_s}^{r_o} r^(j+1) (r - r_s) dr``: the twist moment over
    ``mu0 gc z`` for ``z r_o`` < :data:`T_SERIES`."""
    c = 1.0
    zj = 1.0
    so2 = r_o * r_o
    ss2 = r_s * r_s
    acc = 0.0
    for j in range(N_SERIES):
        acc += c * zj * ((so2 * r_o - ss2 * r_s) / (j + 3.0) - r_s * (so2 - ss2) / (j + 2.0))
        c *= (m - j) / (j + 1.0)
        zj *= z
        so2 *= r_o
        ss2 *= r_s
    return acc


@kernel
def face_moments(aw_radps, gap_m, mu0_Pas, gc, m, r_in_m, r_slot_m, r_out_m, with_twist):
    """The Tung-Linden integrals of one face (eq. 5.4, 5.6-5.8, 5.83-5.85).

    ``aw_radps`` relative speed magnitude [rad/s], ``gap_m`` S [m], ``mu0_Pas`` zero-shear
    dynamic viscosity [Pa s], ``gc`` critical shear rate [1/s], ``m`` slope [-], radii [m];
    the twist integral only ``with_twist`` (0 otherwise).

    Returns
    -------
    torque : float
        ``int_{r_in}^{r_out} tau r^2 dr`` [Pa m^3] (eq. 5.6 over ``2 pi K_p``).
    slope : float
        Its derivative d/d|w| [Pa m^3 s].
    twist : float
        ``int_{r_slot}^{r_out} tau (r - r_slot) dr`` [Pa m^2] (eq. 5.83-5.85).
    factor_out : float
        The shear factor ``(1 + gamma/gc)^m`` at ``r_out`` [-] (the film of eq. 5.56).
    """
    if aw_radps == 0.0:
        return 0.0, mu0_Pas * (r_out_m**4 - r_in_m**4) / (4.0 * gap_m), 0.0, 1.0
    z = aw_radps / (gap_m * gc)  # t = z r = gamma / gc, eq. 5.8
    t_out = z * r_out_m
    if t_out < T_SERIES:
        acc, dacc = _torque_series(z, m, r_in_m, r_out_m)
        tw = _twist_series(z, m, r_slot_m, r_out_m) if with_twist else 0.0
        f_out = tl_primitives(t_out, m)[3]
        return mu0_Pas * gc * z * acc, mu0_Pas / gap_m * dacc, mu0_Pas * gc * z * tw, f_out
    t_in = z * r_in_m
    o1, o2, o3, f_out = tl_primitives(t_out, m)
    _, _, i3, f_in = tl_primitives(t_in, m)
    z2 = z * z
    d3 = o3 - i3
    torque = mu0_Pas * gc * d3 / (z2 * z)
    bracket = t_out**4 * f_out - t_in**4 * f_in - 3.0 * d3
    slope = mu0_Pas / gap_m * bracket / (z2 * z2)
    twist = 0.0
    if with_twist:
        s1, s2, _, _ = tl_primitives(z * r_slot_m, m)
        twist = mu0_Pas * gc * ((o2 - s2) / z2 - r_slot_m * (o1 - s1) / z)
    return torque, slope, twist, f_out


@kernel
def torque_tung_linden(w_radps, gap_m, rho, nu_T, gc, m, r_in_m, r_out_m, area_factor):
    """Non-Newtonian torque of one shear surface with eq. 5.4, eq. 5.13 in closed form.

    Parameters as :func:`torque_power_law`.  Returns the torque [N m], sign of ``w_radps``.
    """
    moment = face_moments(abs(w_radps), gap_m, rho * nu_T, gc, m, r_in_m, r_in_m, r_out_m, False)[0]
    return math.copysign(2.0 * math.pi * area_factor * moment, w_radps)  # eq. 5.6, 5.11


@kernel
def face_torque(w_radps, gap_m, temp_K, p: UnitParams):
    """Torque of one shear surface at the unit's model level.

    Parameters
    ----------
    w_radps : float
        Relative speed [rad/s].
    gap_m : float
        Gap of this surface [m].
    temp_K : float
        Fluid temperature [K].
    p : UnitParams

    Returns
    -------
    float
        Torque [N m] (Newtonian level: zero-shear viscosity, eq. 5.10; other levels:
        eq. 5.4 by quadrature, or eq. 5.15 with ``SHEAR_LAW_POWER``).
    """
    rho, nu_T, gc = fluid_props(temp_K, p)
    return face_torque_props(w_radps, gap_m, rho, nu_T, gc, p)


@kernel
def fluid_props(temp_K, p: UnitParams):
    """Density [kg/m^3], zero-shear kinematic viscosity [m^2/s] and critical shear rate
    [1/s] (0 at the Newtonian level, which does not use it) of the unit's fluid at
    ``temp_K`` [K]: the temperature-dependent inputs of :func:`face_torque_props`."""
    f = p.fluid
    rho = density(temp_K, f)
    nu_T = nu_zero_shear(temp_K, f)
    gc = 0.0
    if p.model != MODEL_NEWTONIAN:
        gc = critical_shear_rate(temp_K, f)
    return rho, nu_T, gc


@kernel
def face_torque_props(w_radps, gap_m, rho, nu_T, gc, p: UnitParams):
    """:func:`face_torque` [N m] with the fluid properties of :func:`fluid_props` given
    (``rho`` [kg/m^3], ``nu_T`` [m^2/s], ``gc`` [1/s])."""
    f = p.fluid
    if p.model == MODEL_NEWTONIAN:
        return torque_newtonian(w_radps, gap_m, rho * nu_T, p.r_in_m, p.r_out_m, p.area_factor)
    if p.shear_law == SHEAR_LAW_POWER:
        return torque_power_law(w_radps, gap_m, rho, nu_T, gc, f.slope_m, p.r_in_m, p.r_out_m, p.area_factor)
    return torque_tung_linden(w_radps, gap_m, rho, nu_T, gc, f.slope_m, p.r_in_m, p.r_out_m, p.area_factor)


@kernel
def pack_torque(w_radps, xi, temp_K, p: UnitParams):
    """Viscous torque ``N_inner (T(S (1 + xi)) + T(S (1 - xi)))`` of the whole pack [N m].

    ``w_radps`` relative speed [rad/s], ``xi`` non-dimensional axial position of the inner
    plates, -1 < xi < 1 [-] (fig. 5.9), ``temp_K`` fluid temperature [K]; ``T`` is
    :func:`face_torque`.
    """
    rho, nu_T, gc = fluid_props(temp_K, p)
    return pack_torque_props(w_radps, xi, rho, nu_T, gc, p)


@kernel
def pack_torque_props(w_radps, xi, rho, nu_T, gc, p: UnitParams):
    """:func:`pack_torque` [N m] with the fluid properties of :func:`fluid_props` given
    (the two faces share them; with the plates centred they carry the same torque)."""
    s1 = p.gap_m * (1.0 + xi)
    s2 = p.gap_m * (1.0 - xi)
    t1 = face_torque_props(w_radps, s1, rho, nu_T, gc, p)
    t2 = t1 if s2 == s1 else face_torque_props(w_radps, s2, rho, nu_T, gc, p)
    return p.n_inner * (t1 + t2)


@kernel_inline
def face_torque_from_moments(w_radps, moment, slope, p: UnitParams):
    """One face's torque [N m] (sign of ``w_radps``) and its slope d/dw [N m s/rad] from the
    torque integral and its slope of :func:`face_moments`: ``2 pi K_p`` times them."""
    k = 2.0 * math.pi * p.area_factor
    return math.copysign(k * moment, w_radps), k * slope  # eq. 5.6, 5.11


@kernel
def face_torque_slope_props(w_radps, gap_m, rho, nu_T, gc, p: UnitParams):
    """:func:`face_torque_props` [N m] and its derivative d/dw [N m s/rad] (>= 0; for the
    power law of eq. 5.15 infinite at w = 0 when m < 0)."""
    f = p.fluid
    if p.model == MODEL_NEWTONIAN:
        t = torque_newtonian(w_radps, gap_m, rho * nu_T, p.r_in_m, p.r_out_m, p.area_factor)
        return t, math.pi * p.area_factor * rho * nu_T * (p.r_out_m**4 - p.r_in_m**4) / (2.0 * gap_m)
    if p.shear_law == SHEAR_LAW_POWER:
        t = torque_power_law(w_radps, gap_m, rho, nu_T, gc, f.slope_m, p.r_in_m, p.r_out_m, p.area_factor)
        aw = abs(w_radps)
        if aw == 0.0:
            if f.slope_m < 0.0:
                return t, math.inf
            if f.slope_m > 0.0:
                return t, 0.0
            return t, torque_power_law(1.0, gap_m, rho, nu_T, gc, f.slope_m, p.r_in_m, p.r_out_m,
                                       p.area_factor)
        return t, (1.0 + f.slope_m) * abs(t) / aw
    moment, slope, _, _ = face_moments(abs(w_radps), gap_m, rho * nu_T, gc, f.slope_m, p.r_in_m,
                                       p.r_slot_m, p.r_out_m, False)
    return face_torque_from_moments(w_radps, moment, slope, p)


@kernel
def pack_torque_slope_props(w_radps, xi, rho, nu_T, gc, p: UnitParams):
    """:func:`pack_torque_props` [N m] and its derivative d/dw [N m s/rad]."""
    s1 = p.gap_m * (1.0 + xi)
    s2 = p.gap_m * (1.0 - xi)
    t1, d1 = face_torque_slope_props(w_radps, s1, rho, nu_T, gc, p)
    if s2 == s1:
        t2, d2 = t1, d1
    else:
        t2, d2 = face_torque_slope_props(w_radps, s2, rho, nu_T, gc, p)
    return p.n_inner * (t1 + t2), p.n_inner * (d1 + d2)


@kernel
def _pack_torque_loop(w, xi, temp, p, out):
    for i in range(w.size):
        out[i] = pack_torque(w[i], xi[i], temp[i], p)


def pack_torque_array(w_radps, xi, temp_K, p: UnitParams) -> np.ndarray:
    """Vectorised :func:`pack_torque` (arguments broadcast) [N m].

    Parameters
    ----------
    w_radps : array_like
        Relative speed [rad/s].
    xi : array_like
        Inner plate position [-].
    temp_K : array_like
        Fluid temperature [K].
    p : UnitParams
    """
    b = np.broadcast_arrays(*[np.asarray(a, dtype=np.float64) for a in (w_radps, xi, temp_K)])
    flat = [np.ascontiguousarray(x).ravel() for x in b]
    out = np.empty(flat[0].size)
    _pack_torque_loop(flat[0], flat[1], flat[2], p, out)
    return out.reshape(b[0].shape)
