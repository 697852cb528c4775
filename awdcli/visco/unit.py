"""One visco-lock unit between two shafts: the compiled kernel the driveline integrates.

Interface (stable)
------------------
``unit_rhs(dw_radps, x_unit, params, out_dx, out_channels) -> torque_Nm``
    numba kernel.  ``dw_radps`` is the relative speed across the plate pack
    ``w_a - w_b`` [rad/s] (inner minus outer plates); ``x_unit`` the unit's state
    (``N_UNIT_STATE`` floats, indices ``X_*``); ``params`` a
    :class:`awdcli.visco.params.UnitParams`; ``out_dx`` receives d(x_unit)/dt;
    ``out_channels`` (``N_UNIT_CHANNELS`` floats, indices ``CH_*``) receives the channel
    values.  Returns the transmitted torque [N m] with the sign of ``dw``: the unit exerts
    ``-torque`` on shaft a and ``+torque`` on shaft b.
``unit_props(x_unit, params)`` and ``unit_torque_slope_state(dw, core_K, plate, mode, params, *props)``
    numba kernels: the fluid properties at the unit's state, and from them the torque of
    ``unit_rhs`` alone with its slope d(torque)/d(dw) (for repeated torque balances).
``update_mode(dw_radps, x_unit, params) -> bool``
    numba kernel to call after every accepted step (fixed-step loops) or at events: it
    switches the discrete hump mode ``x_unit[X_MODE]`` (shear -> hump when the inner
    plates touch the outer plates under an axial force towards the stop; hump -> shear when
    the contact force, solved with the Coulomb twist it causes (eq. 5.88), is no longer
    positive, i.e. the plates separate: section 5.4.4, "once Coulomb friction comes into
    effect, the plates are irrevocably in the STA mode, even if the twisting moment due to
    viscous shear torque reduces").  Returns True when the mode changed.
    ``d x[X_MODE]/dt`` is always 0.
``initial_state(params, temp_K) -> ndarray``
    State at rest with core and housing at ``temp_K`` [K].
Model levels (``params.model``): ``MODEL_NEWTONIAN``, ``MODEL_ISOTHERMAL``,
``MODEL_ADIABATIC``, ``MODEL_FULL`` (see :mod:`awdcli.visco.params`).

State ``x_unit``
----------------
The tab twist is quasi-static (elastic, eq. 5.85-5.88) and therefore a channel, not a
state.  ``X_CORE_K`` core temperature [K]; ``X_HOUSING_K`` housing temperature [K];
``X_PLATE`` inner plate position xi [-] (the explicit axial degree of freedom, see
:mod:`awdcli.visco.hump`); ``X_MODE`` 0 shear / 1 hump; ``X_WORK_J`` work done on the
fluid and contacts ``int T dw dt`` [J]; ``X_HEAT_OUT_J`` heat that left the unit [J]
(to air; at the isothermal levels all the work).  The last two make the energy balance
``work = C_core dT_core + C_housing dT_housing + heat_out`` checkable.

Thermal model by level
----------------------
* newtonian, isothermal: temperatures constant (the heat leaves at once);
* adiabatic: all heat into the core, eq. 5.18-5.20;
* full: core and housing, eq. 5.59-5.63:
  ``C_c dTc/dt = (T_v + T_c) dw - G_ch (Tc - Th)``,
  ``C_h dTh/dt = G_ch (Tc - Th) - G_ha (Th - T_air)``.

Step size: the plate position relaxes with a rate that grows with the slip, about
``9 |dw|`` [1/s] per [rad/s] for the appendix A units (LSD II, near contact).  An explicit
fixed-step scheme (RK4) is stable while ``dt * 9 |dw| < 2.5``, i.e. up to about 280 rad/s of
slip at 1 ms for the LSD II (the VC relaxes faster); the thermal states are far slower.  The
rig (:mod:`awdcli.sim.rig`) therefore splits its steps by the measured relaxation rate.

Bulk pressure (:mod:`awdcli.visco.pressure`), tab twist, axial plate motion and Coulomb
torque (:mod:`awdcli.visco.hump`) are active at the full level only; at the other
levels the plates stay centred.  The Coulomb torque uses ``tanh(dw / w_s)`` for its sign
(``coulomb_smoothing_radps``) so that the right-hand side stays continuous at dw = 0.
"""

from __future__ import annotations

import math

import numpy as np

from awdcli.kernels import kernel
from awdcli.visco.hump import (
    axial_force_films,
    coulomb_torque,
    coulomb_twist,
    twist_from_moments,
    xi_stop,
)
from awdcli.visco.params import (
    MODEL_ADIABATIC,
    MODEL_FULL,
    SHEAR_LAW_POWER,
    UnitParams,
)
from awdcli.visco.pressure import bulk_state, free_void_fraction
from awdcli.visco.shear import (
    face_moments,
    face_torque_from_moments,
    fluid_props,
    pack_torque_props,
    pack_torque_slope_props,
)

X_CORE_K = 0
X_HOUSING_K = 1
X_PLATE = 2
X_MODE = 3
X_WORK_J = 4
X_HEAT_OUT_J = 5
N_UNIT_STATE = 6

CH_TORQUE = 0
CH_VISCOUS = 1
CH_COULOMB = 2
CH_CORE_C = 3
CH_HOUSING_C = 4
CH_PRESSURE = 5
CH_AIR_FRACTION = 6
CH_PLATE_POSITION = 7
CH_TAB_TWIST = 8
CH_MODE = 9
CH_AXIAL_FORCE = 10
CH_HEAT_W = 11
CH_FREE_VOID = 12
N_UNIT_CHANNELS = 13

CHANNEL_NAMES = (
    "torque_Nm",
    "viscous_torque_Nm",
    "coulomb_torque_Nm",
    "core_temp_C",
    "housing_temp_C",
    "pressure_Pa",
    "air_volume_fraction",
    "plate_position",
    "tab_twist_rad",
    "mode",
    "axial_force_N",
    "heat_rate_W",
    "free_void_fraction",
)
"""Channel names, in ``CH_*`` order (units in the names; plate position is xi [-])."""

MODE_SHEAR = 0
MODE_HUMP = 1

KELVIN = 273.15
"""0 C in kelvin [K]."""


@kernel
def _hump_forces(dw, xi, temp_K, p_bulk, mode, p):
    """Tab twist [rad], contact force per tab [N], net axial force per tab [N] and its
    squeeze-film damping [N s/m] at slip ``dw`` [rad/s], position ``xi`` [-], core
    temperature ``temp_K`` [K] and bulk pressure ``p_bulk`` [Pa]."""
    rho, nu_T, gc = fluid_props(temp_K, p)
    _, _, twist_s, f1, f2 = _full_faces(dw, xi, rho, nu_T, gc, p)
    return _hump_forces_faces(dw, xi, rho * nu_T, gc, p_bulk, mode, twist_s, f1, f2, p)


@kernel
def _full_faces(dw, xi, rho, nu_T, gc, p):
    """What the full level needs of the two faces' Tung-Linden integrals, each face's
    integrals computed once (:func:`awdcli.visco.shear.face_moments`): the viscous pack torque
    [N m] with its slope d/d(dw) [N m s/rad] (as :func:`awdcli.visco.shear.pack_torque_slope_props`),
    the tab twist from the differential shear [rad] (eq. 5.82-5.85) and the shear factors of
    the side-1 and side-2 films at ``r_out`` [-] (eq. 5.4 at ``U / h``)."""
    mu0 = rho * nu_T
    aw = abs(dw)
    m = p.fluid.slope_m
    s1 = p.gap_m * (1.0 + xi)
    s2 = p.gap_m * (1.0 - xi)
    m1, d1, w1, f1 = face_moments(aw, s1, mu0, gc, m, p.r_in_m, p.r_slot_m, p.r_out_m, True)
    if s2 == s1:
        m2, d2, w2, f2 = m1, d1, w1, f1
    else:
        m2, d2, w2, f2 = face_moments(aw, s2, mu0, gc, m, p.r_in_m, p.r_slot_m, p.r_out_m, True)
    twist_s = twist_from_moments(w2 - w1, p)  # eq. 5.83-5.85
    if p.shear_law == SHEAR_LAW_POWER:
        t_visc, slope = pack_torque_slope_props(dw, xi, rho, nu_T, gc, p)
    else:
        # as pack_torque_slope_props: the two faces' torques, N_inner times their sum
        t1, sl1 = face_torque_from_moments(dw, m1, d1, p)
        t2, sl2 = face_torque_from_moments(dw, m2, d2, p)
        t_visc = p.n_inner * (t1 + t2)
        slope = p.n_inner * (sl1 + sl2)
    return t_visc, slope, twist_s, f1, f2


@kernel
def _hump_forces_faces(dw, xi, mu0, gc, p_bulk, mode, twist_s, f1, f2, p):
    """:func:`_hump_forces` with the zero-shear dynamic viscosity ``mu0`` [Pa s], the
    critical shear rate ``gc`` [1/s], the shear twist [rad] and the films' shear factors of
    :func:`_full_faces` given."""
    mu1 = mu0 * f1
    mu2 = mu0 * f2
    twist = twist_s
    force, damping, _ = axial_force_films(dw, xi, twist, mu1, mu2, p_bulk, p)
    contact = 0.0
    if mode == MODE_HUMP:
        # contact force and Coulomb twist reinforce each other: fixed point (eq. 5.88), four
        # iterations at most; once an iteration returns the contact force it started from,
        # the later ones would repeat it (on the stop the leading edge rests on the contact
        # film, the wedge no longer depends on the twist, and this is the first iteration);
        # either way ``contact`` ends as max(force, 0) of the last force
        contact = max(force, 0.0)
        for _ in range(4):
            twist = twist_s + coulomb_twist(contact, p)
            force, damping, _ = axial_force_films(dw, xi, twist, mu1, mu2, p_bulk, p)
            c_new = max(force, 0.0)
            if c_new == contact:
                break
            contact = c_new
    return twist, contact, force, damping


@kernel
def unit_props(x_unit, params: UnitParams):
    """Fluid properties of the unit at its core temperature, as :func:`awdcli.visco.shear.fluid_props`
    (density [kg/m^3], zero-shear kinematic viscosity [m^2/s], critical shear rate [1/s]):
    the temperature-dependent part of :func:`unit_torque_slope_state` and :func:`unit_rhs_props`,
    computed once for several evaluations at the same state."""
    return fluid_props(x_unit[X_CORE_K], params)


@kernel
def unit_torque_slope_state(dw_radps, core_K, plate, mode, params: UnitParams, rho, nu_T, gc):
    """Torque [N m] of :func:`unit_rhs` (its return value alone) and the slope
    d(torque)/d(dw) of its viscous part [N m s/rad], from the unit's core temperature [K],
    plate position [-] and mode (``x_unit[X_CORE_K]``, ``x_unit[X_PLATE]``,
    ``x_unit[X_MODE]``) and the fluid properties of :func:`unit_props`.  In the hump mode the slope leaves the Coulomb part out (an
    estimate for Newton steps that a bracket safeguards)."""
    p = params
    imode = int(mode + 0.5)
    xi = 0.0
    t_coul = 0.0
    if p.model == MODEL_FULL:
        stop = xi_stop(p)
        xi = min(max(plate, -stop), stop)
        if imode == MODE_HUMP:
            xi = stop if xi >= 0.0 else -stop
            p_bulk, _, _, _ = bulk_state(core_K, p)
            t_visc, slope, twist_s, f1, f2 = _full_faces(dw_radps, xi, rho, nu_T, gc, p)
            _, contact, _, _ = _hump_forces_faces(dw_radps, xi, rho * nu_T, gc, p_bulk, imode,
                                                  twist_s, f1, f2, p)
            t_coul = coulomb_torque(contact, p) * math.tanh(dw_radps / p.coulomb_smoothing_radps)
            return t_visc + t_coul, slope
    t_visc, slope = pack_torque_slope_props(dw_radps, xi, rho, nu_T, gc, p)
    return t_visc + t_coul, slope


@kernel
def unit_rhs(dw_radps, x_unit, params: UnitParams, out_dx, out_channels):
    """State derivatives, channels and torque of one unit (see the module docstring).

    Parameters
    ----------
    dw_radps : float
        Relative speed across the plate pack [rad/s].
    x_unit : ndarray
        Unit state (``N_UNIT_STATE``).
    params : UnitParams
    out_dx : ndarray
        Output: state derivatives (``N_UNIT_STATE``) [per s].
    out_channels : ndarray
        Output: channels (``N_UNIT_CHANNELS``).

    Returns
    -------
    float
        Transmitted torque [N m], sign of ``dw_radps``.
    """
    rho, nu_T, gc = unit_props(x_unit, params)
    return unit_rhs_props(dw_radps, x_unit, params, rho, nu_T, gc, out_dx, out_channels)


@kernel
def unit_rhs_props(dw_radps, x_unit, params: UnitParams, rho, nu_T, gc, out_dx, out_channels):
    """:func:`unit_rhs` with the fluid properties of :func:`unit_props` given."""
    p = params
    tc = x_unit[X_CORE_K]
    th = x_unit[X_HOUSING_K]
    mode = int(x_unit[X_MODE] + 0.5)
    for i in range(N_UNIT_STATE):
        out_dx[i] = 0.0
    xi = 0.0
    twist = 0.0
    t_coul = 0.0
    force_plate = 0.0
    p_bulk, v_air, _, v_h = bulk_state(tc, p)
    if p.model == MODEL_FULL:
        stop = xi_stop(p)
        xi = min(max(x_unit[X_PLATE], -stop), stop)
        if mode == MODE_HUMP:
            xi = stop if xi >= 0.0 else -stop
        t_visc, _, twist_s, f1, f2 = _full_faces(dw_radps, xi, rho, nu_T, gc, p)
        twist, contact, force, damping = _hump_forces_faces(dw_radps, xi, rho * nu_T, gc, p_bulk,
                                                            mode, twist_s, f1, f2, p)
        force_plate = p.n_tabs * force
        if mode == MODE_HUMP:
            t_coul = coulomb_torque(contact, p) * math.tanh(dw_radps / p.coulomb_smoothing_radps)
        else:
            v = force / (damping * p.gap_m)  # quasi-static squeeze-film balance [1/s]
            if (xi >= stop and v > 0.0) or (xi <= -stop and v < 0.0):
                v = 0.0
            out_dx[X_PLATE] = v
    else:
        t_visc = pack_torque_props(dw_radps, xi, rho, nu_T, gc, p)
    torque = t_visc + t_coul
    heat = torque * dw_radps  # eq. 5.18, 5.59
    out_dx[X_WORK_J] = heat
    if p.model == MODEL_FULL:
        q_ch = p.conductance_core_housing_WpK * (tc - th)  # eq. 5.60
        q_ha = p.conductance_housing_air_WpK * (th - p.ambient_K)  # eq. 5.61
        out_dx[X_CORE_K] = (heat - q_ch) / p.core_heat_capacity_JpK  # eq. 5.62
        out_dx[X_HOUSING_K] = (q_ch - q_ha) / p.housing_heat_capacity_JpK  # eq. 5.63
        out_dx[X_HEAT_OUT_J] = q_ha
    elif p.model == MODEL_ADIABATIC:
        out_dx[X_CORE_K] = heat / p.adiabatic_heat_capacity_JpK  # eq. 5.20
    else:
        out_dx[X_HEAT_OUT_J] = heat
    out_channels[CH_TORQUE] = torque
    out_channels[CH_VISCOUS] = t_visc
    out_channels[CH_COULOMB] = t_coul
    out_channels[CH_CORE_C] = tc - KELVIN
    out_channels[CH_HOUSING_C] = th - KELVIN
    out_channels[CH_PRESSURE] = p_bulk
    out_channels[CH_AIR_FRACTION] = v_air / v_h
    out_channels[CH_PLATE_POSITION] = xi
    out_channels[CH_TAB_TWIST] = twist
    out_channels[CH_MODE] = mode
    out_channels[CH_AXIAL_FORCE] = force_plate
    out_channels[CH_HEAT_W] = heat
    out_channels[CH_FREE_VOID] = free_void_fraction(tc, p)
    return torque


@kernel
def update_mode(dw_radps, x_unit, params: UnitParams):
    """Switch the hump mode after a step (see the module docstring).

    Parameters
    ----------
    dw_radps : float
        Relative speed [rad/s].
    x_unit : ndarray
        Unit state, modified in place (``X_MODE``, ``X_PLATE``).
    params : UnitParams

    Returns
    -------
    bool
        True if the mode changed.
    """
    p = params
    if p.model != MODEL_FULL:
        return False
    mode = int(x_unit[X_MODE] + 0.5)
    tc = x_unit[X_CORE_K]
    stop = xi_stop(p)
    p_bulk, _, _, _ = bulk_state(tc, p)
    if mode == MODE_SHEAR:
        xi = x_unit[X_PLATE]
        if abs(xi) >= stop - 1e-9 and dw_radps != 0.0:
            xs = stop if xi > 0.0 else -stop
            _, _, force, _ = _hump_forces(dw_radps, xs, tc, p_bulk, MODE_SHEAR, p)
            if force * xs > 0.0:
                x_unit[X_MODE] = MODE_HUMP
                x_unit[X_PLATE] = xs
                return True
        if xi > stop:
            x_unit[X_PLATE] = stop
        elif xi < -stop:
            x_unit[X_PLATE] = -stop
        return False
    # hump: the plates stay in contact while the contact force, with the Coulomb twist it
    # causes, pushes them onto the stop (eq. 5.86-5.88); they separate when it no longer
    # does (at dw = 0 or when the force reverses)
    xs = stop if x_unit[X_PLATE] >= 0.0 else -stop
    _, _, force, _ = _hump_forces(dw_radps, xs, tc, p_bulk, MODE_HUMP, p)
    if not force * xs > 0.0:
        x_unit[X_MODE] = MODE_SHEAR
        return True
    return False


def initial_state(params: UnitParams, temp_K: float) -> np.ndarray:
    """Unit state at rest, core and housing at ``temp_K``.

    Parameters
    ----------
    params : UnitParams
    temp_K : float
        Initial temperature [K].

    Returns
    -------
    numpy.ndarray
        ``N_UNIT_STATE`` floats: temperatures ``temp_K``, plates centred, shear mode,
        zero work and heat.
    """
    if not (math.isfinite(temp_K) and temp_K > 0.0):
        raise ValueError(f"temp_K: must be > 0 K, got {temp_K!r}")
    x = np.zeros(N_UNIT_STATE)
    x[X_CORE_K] = temp_K
    x[X_HOUSING_K] = temp_K
    return x


def stored_heat_J(x_unit: np.ndarray, x0_unit: np.ndarray, params: UnitParams) -> float:
    """Heat stored in the unit between the states ``x0_unit`` and ``x_unit`` [J]: the thermal
    masses of its model level times the temperature changes (adiabatic: eq. 5.20's core,
    with the drum if ``adiabatic_drum``; full: core and housing, eq. 5.62, 5.63)."""
    d_core = float(x_unit[X_CORE_K] - x0_unit[X_CORE_K])
    if params.model == MODEL_ADIABATIC:
        return params.adiabatic_heat_capacity_JpK * d_core
    return params.core_heat_capacity_JpK * d_core + params.housing_heat_capacity_JpK * float(
        x_unit[X_HOUSING_K] - x0_unit[X_HOUSING_K]
    )


def evaluate(dw_radps: float, x_unit: np.ndarray, params: UnitParams) -> tuple[float, np.ndarray, dict]:
    """Python convenience wrapper of :func:`unit_rhs`.

    Returns
    -------
    torque_Nm : float
    dx : numpy.ndarray
        State derivatives.
    channels : dict
        Channel name -> value.
    """
    dx = np.zeros(N_UNIT_STATE)
    ch = np.zeros(N_UNIT_CHANNELS)
    t = unit_rhs(float(dw_radps), np.asarray(x_unit, dtype=np.float64), params, dx, ch)
    return t, dx, dict(zip(CHANNEL_NAMES, ch.tolist()))
