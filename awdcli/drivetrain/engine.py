"""Engine (eq. 4.78) and friction clutch (eq. 4.79-4.83) torque laws.

Pure compiled functions on :class:`EngineParams` and :class:`ClutchParams`; the torsional
network (:mod:`awdcli.drivetrain.kernel`) applies them to the engine and gearbox-input bodies.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from awdcli.kernels import kernel


class EngineParams(NamedTuple):
    """Engine parameters (SI).

    Attributes
    ----------
    speed_radps : 1-D array
        Speeds of the full-load torque table [rad/s], strictly increasing.
    torque_Nm : 1-D array
        Full-load combustion torque at those speeds [N m].
    idle_speed_radps : float
        Idle speed held by the idle governor [rad/s]; 0 disables the idle governor.
    idle_band_radps : float
        Speed below idle over which the idle governor opens the throttle fully [rad/s].
    governed_speed_radps : float
        Speed at which the governor starts to cut fuel [rad/s].
    cutoff_speed_radps : float
        Speed above which the combustion torque is zero [rad/s] (> governed speed).
    friction_torque_Nm : float
        Constant part of the internal friction torque M_f [N m].
    friction_coeff_Nms : float
        Speed-proportional part of the friction torque (damping b_e of eq. 4.79) [N m s/rad].
    inertia_kgm2 : float
        Engine and flywheel inertia I_e [kg m^2].
    """

    speed_radps: np.ndarray
    torque_Nm: np.ndarray
    idle_speed_radps: float
    idle_band_radps: float
    governed_speed_radps: float
    cutoff_speed_radps: float
    friction_torque_Nm: float
    friction_coeff_Nms: float
    inertia_kgm2: float


class ClutchParams(NamedTuple):
    """Friction clutch parameters (SI), eq. 4.80.

    Attributes
    ----------
    clamp_force_N : float
        Normal force F_n between the plates at full engagement (command 1) [N].
    mu_kinetic, mu_static : float
        Kinetic and static friction coefficients [-].
    n_surfaces : float
        Number of friction surfaces N_s [-].
    r_inner_m, r_outer_m : float
        Inner and outer friction radius [m].
    transmission_damping_Nms : float
        Damping b_t at the transmission side of the clutch (eq. 4.79) [N m s/rad].
    """

    clamp_force_N: float
    mu_kinetic: float
    mu_static: float
    n_surfaces: float
    r_inner_m: float
    r_outer_m: float
    transmission_damping_Nms: float


@kernel
def effective_radius(r_inner_m, r_outer_m):
    """Effective torque radius of an annular plate under uniform pressure [m].

    R_e = 2/3 (r_o^3 - r_i^3) / (r_o^2 - r_i^2)   # eq. 4.80
    """
    return 2.0 / 3.0 * (r_outer_m**3 - r_inner_m**3) / (r_outer_m**2 - r_inner_m**2)


@kernel
def clutch_capacity(p, command, static):
    """Torque capacity of the clutch [N m] for a command 0..1 [-].

    M_cap = F_n u N_s R_e   # eq. 4.80 (kinetic, eq. 4.81) or with u_s (static, after 4.83)
    The command scales the normal force linearly.
    """
    c = min(max(command, 0.0), 1.0)
    mu = p.mu_static if static else p.mu_kinetic
    return c * p.clamp_force_N * mu * p.n_surfaces * effective_radius(p.r_inner_m, p.r_outer_m)


@kernel
def table_interp(x, xp, fp):
    """``np.interp(x, xp, fp)`` for a scalar ``x``: the same arithmetic (end values held
    outside, a node's own value on it), without the array numba's ``np.interp`` allocates for
    its result.  ``xp`` increasing and as long as ``fp``, at least one node (checked where the
    tables are built, :func:`awdcli.drivetrain.builder.build_from_spec`; the vehicle schema
    asks for strictly increasing speeds).  The driver's time tables have their own look-up
    (``awdcli.sim.tables.table_linear``, with jumps at repeated times), in the layer above and
    rounding differently from ``np.interp``, whose values the engine map keeps to the bit."""
    n = xp.shape[0]
    if n == 1:
        return fp[0]
    if np.isnan(x):
        return x
    if x < xp[0]:
        return fp[0]
    if x >= xp[n - 1]:
        return fp[n - 1]
    j = np.searchsorted(xp, x, side="right") - 1  # xp[j] <= x < xp[j + 1]
    if xp[j] == x:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    r = slope * (x - xp[j]) + fp[j]
    if np.isnan(r):  # as numpy: from the other end, then the common value of a flat segment
        r = slope * (x - xp[j + 1]) + fp[j + 1]
        if np.isnan(r) and fp[j] == fp[j + 1]:
            r = fp[j]
    return r


@kernel
def full_load_torque(p, w_radps):
    """Full-load net torque of the table at engine speed w [N m] (end values held outside)."""
    return table_interp(w_radps, p.speed_radps, p.torque_Nm)


@kernel
def governor_factor(p, w_radps):
    """Fuel fraction left by the governor [-]: 1 up to the governed speed, falling linearly to 0
    at the cut-off speed and 0 above (the thesis: "if the engine speed exceeds the maximum
    specified speed the engine torque drops to zero"); 0 at w <= 0 (a stalled engine)."""
    if w_radps <= 0.0 or w_radps >= p.cutoff_speed_radps:
        return 0.0
    if w_radps <= p.governed_speed_radps:
        return 1.0
    return (p.cutoff_speed_radps - w_radps) / (p.cutoff_speed_radps - p.governed_speed_radps)


@kernel
def effective_throttle(p, throttle, w_radps):
    """Throttle [0..1] after the idle governor: it opens linearly below idle speed."""
    th = min(max(throttle, 0.0), 1.0)
    if p.idle_speed_radps > 0.0:
        gov = (p.idle_speed_radps - w_radps) / p.idle_band_radps
        gov = min(max(gov, 0.0), 1.0)
        if gov > th:
            th = gov
    return th


@kernel
def friction_torque(p, w_radps):
    """Internal friction torque M_f opposing rotation [N m] (positive for w > 0).

    M_f = sat(w / 10 rad/s) M_f0 + b_e w: the constant part is ramped over the first 10 rad/s so
    it vanishes at standstill (a stopped engine is not driven backwards by its friction).
    """
    s = w_radps / 10.0
    s = min(max(s, -1.0), 1.0)
    return p.friction_torque_Nm * s + p.friction_coeff_Nms * w_radps


@kernel
def engine_torque(p, throttle, w_radps):
    """Combustion torque M_e of eq. 4.78 [N m].

    M_e = u g(w) (M_full(w) + M_f(w)), u the effective throttle and g the governor factor. The
    table holds the net full-load torque, so at full throttle M_e - M_f equals the table.
    """
    u = effective_throttle(p, throttle, w_radps)
    return u * governor_factor(p, w_radps) * (full_load_torque(p, w_radps) + friction_torque(p, w_radps))
