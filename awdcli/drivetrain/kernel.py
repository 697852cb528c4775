"""Compiled right-hand side of the drivetrain network.

State vector ``x`` (length ``nM + N_SHAFTS + nU * n_unit_state``):

* ``x[0:nM]`` speeds of the massive bodies ``NetworkParams.massive_nodes`` [rad/s]
  (the four wheels among them, see :attr:`Drivetrain.wheel_state`);
* ``x[nM:nM+7]`` shaft twists ``phi`` in the order of ``SHAFT_NAMES`` [rad];
* then the internal states of the torque units, ``n_unit_state`` each.

Sign conventions: a shaft's torque is positive when it drives its downstream body (engine
towards wheels); ``tyre_Nm[w]`` is the soil's torque on wheel w about its spin axis, positive
in the sense of forward rolling (a driven wheel on soil sees a negative one); ``brake_Nm[w]``
is the magnitude of the brake torque (>= 0), which opposes spin.

Discrete mode = ``2 * gear + clutch_locked``; in every mode the constraint of that mode holds
exactly, because the derivative of the body speeds lies in the range of ``G`` (the caller
projects the speeds with :meth:`Drivetrain.project` when the mode changes).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from awdcli.drivetrain.engine import clutch_capacity, effective_throttle, engine_torque, friction_torque
from awdcli.drivetrain.topology import N_ENGINE, N_GB_IN, N_GB_OUT, N_CENTRE, N_NODES, N_SHAFTS
from awdcli.drivetrain.topology import N_PINION_F, N_PINION_R, N_TC_IN, N_WHEEL
from awdcli.kernels import kernel, kernel_inline
from awdcli.visco.unit import (
    N_UNIT_CHANNELS,
    N_UNIT_STATE,
    X_CORE_K,
    X_MODE,
    X_PLATE,
    unit_props,
    unit_rhs_props,
    unit_torque_slope_state,
)

# output channel indices
CH_ENGINE_SPEED_RPM = 0
CH_ENGINE_TORQUE = 1          # net engine torque M_e - M_f [N m]
CH_ENGINE_FRICTION = 2        # friction torque M_f [N m]
CH_CLUTCH_TORQUE = 3          # torque transmitted by the clutch [N m]
CH_CLUTCH_CAP_STATIC = 4      # static capacity [N m]
CH_CLUTCH_CAP_KINETIC = 5     # kinetic capacity [N m]
CH_CLUTCH_LOCKED = 6
CH_CLUTCH_SLIP = 7            # engine minus gearbox input speed [rad/s]
CH_CLUTCH_MARGIN = 8          # locked: static capacity - |transmitted| [N m]; slipping: -1
CH_GEARBOX_LOSS = 9           # gear mesh loss torque at the gearbox input [N m]
CH_INPUT_POWER = 10           # power delivered to the driveline by the clutch [W]
CH_LOSS_POWER = 11            # power dissipated inside the driveline [W]
CH_STORED_ENERGY = 12         # kinetic + elastic energy of the network [J]
CH_THROTTLE_EFF = 13          # throttle after the idle governor [-]
CH_GEAR = 14
CH_OMEGA = 15                 # 15..18 wheel speeds [rad/s]
CH_DRIVE_TORQUE = 19          # 19..22 driveline torque on each wheel [N m]
CH_SHAFT = 23                 # 23..29 shaft torques in SHAFT_NAMES order [N m]
CH_GB_OUT_SPEED = 30          # gearbox output speed [rad/s]
CH_CENTRE_SPEED = 31          # centre carrier speed [rad/s]
CH_ENGINE_NET_POWER = 32      # (M_e - M_f) w_e [W]
CH_BRAKE_POWER = 33           # power absorbed by the four brakes [W]
N_CORE_CHANNELS = 34
# per torque unit, at CH_UNIT + 3 * position (centre, front, rear)
CH_UNIT = N_CORE_CHANNELS
UNIT_CH_TORQUE = 0            # torque of the unit [N m]
UNIT_CH_DW = 1                # speed difference across it w_a - w_b [rad/s]
UNIT_CH_POWER = 2             # power it dissipates [W]
UNIT_CH_VISCO = 3             # then the visco-lock unit's own channels (awdcli.visco.unit CH_*)
N_UNIT_CH = 3 + N_UNIT_CHANNELS
N_CHANNELS = N_CORE_CHANNELS + 3 * N_UNIT_CH


class DriveParams(NamedTuple):
    """Scalars of the drivetrain kernel (SI).

    Attributes
    ----------
    brake_creep_radps : float
        Stick band of the brakes [rad/s] (see :func:`brake_torque`; at least h T_brake / J_wheel
        for the fixed step h).
    transfer_eff : float
        Transfer case efficiency [-]; its loss acts at the transfer input.
    final_eff_front, final_eff_rear : float
        Axle differential (final drive) efficiencies [-]; their loss acts at the pinion.
    loss_creep_radps : float
        Speed of a mesh's input below which its loss torque fades linearly to zero [rad/s]: the
        efficiency loss (eq. 4.85) opposes motion, and this keeps it continuous (and the
        network stable at 1 ms) where the speed changes sign; no power is lost at rest.
    engagement_floor : float
        Smallest fraction of a shaft's damping kept inside its backlash [-], so the torque
        balance of a massless body stays regular.
    n_unit_state : int
        Internal states per torque unit.
    """

    brake_creep_radps: float
    transfer_eff: float
    final_eff_front: float
    final_eff_rear: float
    loss_creep_radps: float
    engagement_floor: float
    n_unit_state: int


class CharacteristicUnits(NamedTuple):
    """Torque units of the network.

    Without visco-lock parameters (``visco`` is None in :func:`derivs`) each unit follows its
    characteristic T = K |dw|^m sgn(dw) (eq. 6.11, 6.27): ``K`` [N m/(rad/s)^m] is the torque
    capacity at 1 rad/s and ``m`` [-] the exponent (1: Newtonian fluid, < 1: shear thinning).
    With ``visco`` (a tuple of :class:`awdcli.visco.params.UnitParams`, one per unit) the full
    unit kernel :func:`awdcli.visco.unit.unit_rhs` gives the torque and its state starts at
    ``state_off[u]`` after the shaft twists.
    """

    K: np.ndarray
    m: np.ndarray
    state_off: np.ndarray


@kernel
def backlash_twist(phi, backlash):
    """Effective twist of a shaft with free play [rad] and its engagement d(out)/d(phi) [-].

    Dead zone of total width ``backlash`` centred on zero: out = phi - b/2 above b/2,
    phi + b/2 below -b/2 and exactly 0 inside; the corners are rounded by quadratic blends over
    +-5 % of the width so that the torque is continuously differentiable. Exactly phi when
    backlash = 0.
    """
    if backlash <= 0.0:
        return phi, 1.0
    h = 0.5 * backlash
    e = 0.05 * backlash
    a = abs(phi)
    if a <= h - e:
        return 0.0, 0.0
    if a >= h + e:
        out = a - h
        eng = 1.0
    else:
        z = a - h + e
        out = z * z / (4.0 * e)
        eng = z / (2.0 * e)
    if phi < 0.0:
        out = -out
    return out, eng


@kernel
def _fade(w, w_creep):
    """Direction of a friction-like loss torque: sign(w), fading linearly inside |w| < w_creep."""
    r = w / w_creep
    return min(max(r, -1.0), 1.0)


@kernel
def brake_torque(capacity_Nm, w_radps, other_Nm, band_radps):
    """Brake torque on a wheel [N m] (a friction brake that holds a wheel at rest).

    Outside the stick band |w| >= band: -capacity sgn(w) (kinetic friction). Inside it the
    brake balances the other torques on the wheel as far as its capacity allows and pulls the
    speed to zero:  T_b = clip(-other (1 - |w|/band) - capacity w / band, +-capacity), which is
    continuous at the band edge, holds a braked wheel exactly at rest when |other| < capacity
    (no creep) and keeps the fixed 1 ms step stable for band >= h capacity / J_wheel.

    Parameters
    ----------
    capacity_Nm : brake torque magnitude [N m]
    w_radps : wheel speed [rad/s]
    other_Nm : sum of the other torques on the wheel (tyre, axle shaft) [N m]
    band_radps : stick band [rad/s]
    """
    if capacity_Nm <= 0.0:
        return 0.0
    a = abs(w_radps)
    if a >= band_radps:
        return -capacity_Nm if w_radps > 0.0 else capacity_Nm
    t = -other_Nm * (1.0 - a / band_radps) - capacity_Nm * w_radps / band_radps
    return min(max(t, -capacity_Nm), capacity_Nm)


@kernel
def phi_base(net):
    """Index of the first unit state in the state vector."""
    return net.massive_nodes.shape[0] + N_SHAFTS


@kernel
def _unit_torque(units, visco, u, dw, x, base, fp, dxu, chu):
    """Torque of unit u at speed difference dw [N m]; fills its state derivative and channels.

    ``fp[u]``: the unit's fluid properties (:func:`awdcli.visco.unit.unit_props`, with
    ``visco``).
    """
    if visco is None:
        k = units.K[u]
        m = units.m[u]
        a = abs(dw)
        if a == 0.0:
            return 0.0
        t = k * a**m
        return t if dw > 0.0 else -t
    else:
        off = base + units.state_off[u]
        return unit_rhs_props(dw, x[off:off + N_UNIT_STATE], visco[u], fp[u, 0], fp[u, 1],
                              fp[u, 2], dxu, chu)


@kernel
def _unit_props(units, visco, x, base, fp):
    """Fill ``fp`` (nU, 3) with each visco-lock unit's fluid properties at its state in
    ``x`` (:func:`awdcli.visco.unit.unit_props`; nothing without ``visco``)."""
    if visco is not None:
        for u in range(fp.shape[0]):
            off = base + units.state_off[u]
            rho, nu_t, gc = unit_props(x[off:off + N_UNIT_STATE], visco[u])
            fp[u, 0] = rho
            fp[u, 1] = nu_t
            fp[u, 2] = gc


@kernel
def _element_torques(w, phi, net, drv, units, visco, x, fp, tau, shaft_T, unit_T, unit_dx, unit_ch):
    """Torques of shafts and units on the bodies for body speeds w; returns the loss power [W].

    Fills shaft_T (N_SHAFTS,), unit_T (nU,), and each unit's state derivative and channels
    (unit_dx (nU, N_UNIT_STATE), unit_ch (nU, N_UNIT_CHANNELS)).
    """
    tau[:] = 0.0
    loss = 0.0
    for s in range(N_SHAFTS):
        shaft_T[s] = 0.0
        if not net.shaft_present[s]:
            continue
        a = net.shaft_a[s]
        b = net.shaft_b[s]
        eff, eng = backlash_twist(phi[s], net.shaft_backlash[s])
        if eng < drv.engagement_floor:
            eng = drv.engagement_floor
        dw = w[a] - w[b]
        cd = net.shaft_c[s] * eng
        t = net.shaft_k[s] * eff + cd * dw  # eq. 4.92 (stiffness and damping effect)
        shaft_T[s] = t
        tau[a] -= t
        tau[b] += t
        loss += cd * dw * dw
    for u in range(net.unit_a.shape[0]):
        a = net.unit_a[u]
        b = net.unit_b[u]
        dw = w[a] - w[b]
        unit_dx[u, :] = 0.0
        unit_ch[u, :] = 0.0
        t = _unit_torque(units, visco, u, dw, x, phi_base(net), fp, unit_dx[u], unit_ch[u])  # eq. 6.27
        unit_T[u] = t
        tau[a] -= t
        tau[b] += t
        loss += t * dw
    return loss


@kernel
def _unit_torque_slope(K, m, vp, dw, core_K, plate, mode, rho, nu_t, gc):
    """Torque of one unit at speed difference dw [N m] and its slope d(torque)/d(dw)
    [N m s/rad] (>= 0, possibly infinite at dw = 0 for an exponent below one), from scalars
    only: the characteristic ``K``, ``m`` (``vp`` None) or the visco-lock unit ``vp`` at its
    core temperature [K], plate position [-] and mode with its fluid properties."""
    if vp is None:
        a = abs(dw)
        if a == 0.0:
            if m < 1.0:
                return 0.0, math.inf
            return 0.0, (K if m == 1.0 else 0.0)
        t = K * a**m
        return (t if dw > 0.0 else -t), K * m * a ** (m - 1.0)
    else:
        return unit_torque_slope_state(dw, core_K, plate, mode, vp, rho, nu_t, gc)


@kernel
def _units_balance(s, r, dr, uinfo, visco, fp):
    """The units' part of one massless coordinate's balance at ``s``: ``r`` and ``dr`` less
    each unit's ``gd t(dw + gd s)`` [N m] and ``gd^2 dt/d(dw)`` [N m s/rad] (``uinfo`` rows:
    gd, dw at s = 0, K, m, core temperature, plate position, mode; see
    :func:`_solve_massless`)."""
    for u in range(uinfo.shape[0]):
        gd = uinfo[u, 0]
        if gd == 0.0:
            continue
        dw = uinfo[u, 1] + gd * s
        if visco is not None:
            t, sl = _unit_torque_slope(0.0, 0.0, visco[u], dw, uinfo[u, 4], uinfo[u, 5],
                                       uinfo[u, 6], fp[u, 0], fp[u, 1], fp[u, 2])
        else:
            t, sl = _unit_torque_slope(uinfo[u, 2], uinfo[u, 3], None, dw, 0.0, 0.0, 0.0,
                                       0.0, 0.0, 0.0)
        r -= gd * t  # eq. 6.27
        dr -= gd * gd * sl
    return r, dr


#: Values per torque unit in ``NetworkParams.scratch``: its fluid properties (3), torque, state
#: derivatives, channels, and the 7 values of :func:`_solve_massless`
_UNIT_SCRATCH = 3 + 1 + N_UNIT_STATE + N_UNIT_CHANNELS + 7


def scratch_size(nq_max: int, n_units: int) -> int:
    """Length of ``NetworkParams.scratch`` for a network of ``nq_max`` coordinates per mode and
    ``n_units`` torque units: the work space of :func:`derivs` (coordinate speeds and their
    rates, node speeds, torques and accelerations, shaft torques, the units' values) and of
    :func:`awdcli.drivetrain.modes.project_speeds` (two coordinate vectors)."""
    return 5 * nq_max + 3 * N_NODES + N_SHAFTS + n_units * _UNIT_SCRATCH


@kernel_inline
def _units_offset(net):
    """Offset of the units' values in ``net.scratch``."""
    return 3 * net.G.shape[2] + 3 * N_NODES + N_SHAFTS


@kernel_inline
def projection_scratch(net):
    """The two coordinate vectors of ``net.scratch`` that
    :func:`awdcli.drivetrain.modes.project_speeds` works in (for compiled callers: a view
    returned to Python is boxed as the whole scratch array)."""
    nq = net.G.shape[2]
    o = _units_offset(net) + net.unit_a.shape[0] * _UNIT_SCRATCH
    return net.scratch[o:o + nq], net.scratch[o + nq:o + 2 * nq]


@kernel
def _solve_massless(w, phi, net, drv, units, visco, x, mode, fp):
    """Speeds of the massless coordinates from G_0^T tau = 0, one coordinate at a time
    (their bodies are disjoint, so the balances decouple).

    The residual r(s) = g^T tau(w + g s) is strictly decreasing in s (dampers and viscous
    units only dissipate); its damper part is affine, ``r_lin(0) + d s``, which gives s_lin,
    and [0, s_lin] brackets the root. Without a unit on the coordinate s_lin is exact;
    otherwise Newton steps from s = 0 with the units' torque slopes refine it, kept inside
    the shrinking bracket (a false-position step on the bracket where a Newton step would
    leave it or the slope is not finite), until |r| <= 1e-6 + 1e-9 |r(0)| N m.  The units
    are evaluated from scalars (their state read once), so the iteration passes no arrays.
    """
    nm = net.nqm[mode]
    nu = net.unit_a.shape[0]
    base = phi_base(net)
    # per unit: gd, dw at s = 0, K, m, core temperature, plate position, mode
    o = _units_offset(net) + nu * (_UNIT_SCRATCH - 7)
    uinfo = net.scratch[o:o + 7 * nu].reshape((nu, 7))
    uinfo[:, :] = 0.0
    for j in range(net.nq0[mode]):
        g = net.G[mode, :, nm + j]
        d = 0.0
        r0 = 0.0
        for s in range(N_SHAFTS):
            if not net.shaft_present[s]:
                continue
            a = net.shaft_a[s]
            b = net.shaft_b[s]
            gd = g[a] - g[b]
            if gd == 0.0:
                continue
            eff, eng = backlash_twist(phi[s], net.shaft_backlash[s])
            if eng < drv.engagement_floor:
                eng = drv.engagement_floor
            r0 -= gd * (net.shaft_k[s] * eff + net.shaft_c[s] * eng * (w[a] - w[b]))
            d -= net.shaft_c[s] * eng * gd * gd
        r_lin0 = r0
        nonlinear = False
        for u in range(nu):
            gd = g[net.unit_a[u]] - g[net.unit_b[u]]
            uinfo[u, 0] = gd
            if g[net.unit_a[u]] != 0.0 or g[net.unit_b[u]] != 0.0:
                nonlinear = True
            if gd == 0.0:
                continue
            uinfo[u, 1] = w[net.unit_a[u]] - w[net.unit_b[u]]
            uinfo[u, 2] = units.K[u]
            uinfo[u, 3] = units.m[u]
            if visco is not None:
                off = base + units.state_off[u]
                uinfo[u, 4] = x[off + X_CORE_K]
                uinfo[u, 5] = x[off + X_PLATE]
                uinfo[u, 6] = x[off + X_MODE]
        r0, dr0 = _units_balance(0.0, r0, d, uinfo, visco, fp)
        if r0 == 0.0 or d >= 0.0:
            continue
        s_lin = -r0 / d
        s_new = s_lin
        if nonlinear:
            tol = 1e-6 + 1e-9 * abs(r0)
            # bracket: a (residual of the sign of r0) and b (s_lin, where the residual has
            # the other sign or is zero; its value is evaluated only when needed)
            sa, ra = 0.0, r0
            sb, rb, rb_known = s_lin, 0.0, False
            s_cur, r_cur, dr_cur = 0.0, r0, dr0
            for _it in range(60):
                if np.isfinite(dr_cur) and dr_cur < 0.0:
                    s_new = s_cur - r_cur / dr_cur  # Newton step
                else:
                    s_new = sb
                lo = min(sa, sb)
                hi = max(sa, sb)
                if not (s_new > lo and s_new < hi):
                    if rb_known:
                        s_new = (sa * rb - sb * ra) / (rb - ra)  # false position
                    else:
                        s_new = sb
                r_cur, dr_cur = _units_balance(s_new, r_lin0 + d * s_new, d, uinfo, visco, fp)
                s_cur = s_new
                if abs(r_cur) <= tol or abs(sb - sa) <= 1e-13 * (abs(s_lin) + 1e-13):
                    break
                if (r_cur > 0.0) == (r0 > 0.0):
                    sa, ra = s_new, r_cur
                else:
                    sb, rb, rb_known = s_new, r_cur, True
        for n in range(N_NODES):
            w[n] += g[n] * s_new


@kernel
def derivs(x, throttle, clutch_cmd, gear, clutch_locked, brake_Nm, tyre_Nm,
           eng, clu, net, drv, units, visco, dx, ch):
    """Drivetrain state derivatives and output channels.

    Parameters
    ----------
    x : (n_state,) state [rad/s, rad, unit states]
    throttle : float, pedal 0..1 [-]
    clutch_cmd : float, clutch engagement 0 (open) .. 1 (closed) [-]
    gear : int, 0 neutral, 1..n forward gears
    clutch_locked : bool, the discrete clutch mode (stuck)
    brake_Nm : (4,) brake torque magnitudes FL, FR, RL, RR [N m]
    tyre_Nm : (4,) soil torque on each wheel about its axle, positive forward [N m]
    eng, clu, net, drv, units : parameter tuples (EngineParams, ClutchParams, NetworkParams,
        DriveParams, CharacteristicUnits)
    visco : None, or a tuple of UnitParams (one per unit) for the full visco-lock kernel
    dx : (n_state,) output, state derivatives [rad/s^2, rad/s, ...]
    ch : (N_CHANNELS,) output channels (indices CH_*)
    """
    mode = 2 * gear + (1 if clutch_locked else 0)
    nM = net.massive_nodes.shape[0]
    nm = net.nqm[mode]
    phi = x[nM:nM + N_SHAFTS]
    # work space (net.scratch, zeroed): coordinate speeds, their right-hand side and rates,
    # node speeds, torques, accelerations, shaft torques, the units' values
    nq = net.G.shape[2]
    nu = net.unit_a.shape[0]
    sc = net.scratch
    if sc.shape[0] < _units_offset(net) + nu * _UNIT_SCRATCH + 2 * nq:
        raise ValueError("NetworkParams.scratch is shorter than scratch_size()")
    q = sc[0:nm]
    rhs = sc[nq:nq + nm]
    qd = sc[2 * nq:2 * nq + nm]
    o = 3 * nq
    w = sc[o:o + N_NODES]
    tau = sc[o + N_NODES:o + 2 * N_NODES]
    wd = sc[o + 2 * N_NODES:o + 3 * N_NODES]
    shaft_T = sc[o + 3 * N_NODES:o + 3 * N_NODES + N_SHAFTS]
    o = _units_offset(net)
    fp = sc[o:o + 3 * nu].reshape((nu, 3))
    o += 3 * nu
    unit_T = sc[o:o + nu]
    o += nu
    unit_dx = sc[o:o + nu * N_UNIT_STATE].reshape((nu, N_UNIT_STATE))
    o += nu * N_UNIT_STATE
    unit_ch = sc[o:o + nu * N_UNIT_CHANNELS].reshape((nu, N_UNIT_CHANNELS))
    sc[0:_units_offset(net) + nu * (_UNIT_SCRATCH - 7)] = 0.0
    # body speeds from the massive coordinates
    for i in range(nm):
        acc = 0.0
        for k in range(nM):
            acc += net.Pm[mode, i, k] * x[k]
        q[i] = acc
    for n in range(N_NODES):
        acc = 0.0
        for i in range(nm):
            acc += net.G[mode, n, i] * q[i]
        w[n] = acc
    _unit_props(units, visco, x, phi_base(net), fp)
    _solve_massless(w, phi, net, drv, units, visco, x, mode, fp)
    loss = _element_torques(w, phi, net, drv, units, visco, x, fp, tau, shaft_T, unit_T, unit_dx, unit_ch)
    # transfer case and final drive mesh losses (eq. 4.85 applied to each mesh); their input
    # torque is the shaft torque entering them
    we = w[N_ENGINE]
    wt = w[N_GB_IN]
    for node, s, eta in ((N_TC_IN, 0, drv.transfer_eff), (N_PINION_F, 1, drv.final_eff_front),
                         (N_PINION_R, 2, drv.final_eff_rear)):
        if net.shaft_present[s] and eta < 1.0:
            lt = (1.0 - eta) * abs(shaft_T[s])
            sg = _fade(w[node], drv.loss_creep_radps)
            tau[node] -= lt * sg
            loss += lt * sg * w[node]
    # engine (eq. 4.78) and clutch (eq. 4.79-4.81)
    me = engine_torque(eng, throttle, we)
    mf = friction_torque(eng, we)
    cap_k = clutch_capacity(clu, clutch_cmd, False)
    cap_s = clutch_capacity(clu, clutch_cmd, True)
    tau[N_ENGINE] += me - mf
    tau[N_GB_IN] -= clu.transmission_damping_Nms * wt
    loss += clu.transmission_damping_Nms * wt * wt
    mc = 0.0
    if not clutch_locked:
        slip = we - wt
        sg = 1.0 if slip > 0.0 else (-1.0 if slip < 0.0 else 0.0)
        mc = cap_k * sg  # eq. 4.81
        tau[N_ENGINE] -= mc
        tau[N_GB_IN] += mc
        loss += mc * slip
    # wheels: tyre reaction and brakes
    p_brake = 0.0
    for i in range(4):
        n = N_WHEEL[i]
        tb = brake_torque(abs(brake_Nm[i]), w[n], tyre_Nm[i] + tau[n], drv.brake_creep_radps)
        tau[n] += tyre_Nm[i] + tb
        p_brake -= tb * w[n]
    # reduced dynamics M dq/dt = G_m^T tau, with the gear mesh loss (eq. 4.85)
    # L = (1 - eta) |M_in|; M_in (the gearbox input torque) is affine in L, so two trial
    # solutions (L = 0, L = 1) give L exactly and a third applies it
    eta = net.gear_eff[gear] if gear > 0 else 1.0
    sgt = _fade(wt, drv.loss_creep_radps)
    lg = 0.0
    n_pass = 3 if (gear > 0 and eta < 1.0) else 1
    m_a = 0.0
    for _it in range(n_pass):
        if _it == 1:
            lg = 1.0
        for i in range(nm):
            acc = 0.0
            for n in range(N_NODES):
                acc += net.G[mode, n, i] * tau[n]
            rhs[i] = acc - net.G[mode, N_GB_IN, i] * lg * sgt
        for i in range(nm):
            acc = 0.0
            for k in range(nm):
                acc += net.Minv[mode, i, k] * rhs[k]
            qd[i] = acc
        for n in range(N_NODES):
            acc = 0.0
            for i in range(nm):
                acc += net.G[mode, n, i] * qd[i]
            wd[n] = acc
        if _it < n_pass - 1:
            m_in = tau[N_GB_IN] - net.inertia[N_GB_IN] * wd[N_GB_IN]
            if clutch_locked:
                m_in += tau[N_ENGINE] - net.inertia[N_ENGINE] * wd[N_ENGINE]
            if _it == 0:
                m_a = m_in
            else:
                m_b = m_in - m_a
                c = 1.0 - eta
                la = c * m_a / (1.0 - c * m_b)
                lb = -c * m_a / (1.0 + c * m_b)
                if la >= 0.0 and m_a + m_b * la >= 0.0:
                    lg = la  # eq. 4.85 with M_in >= 0
                elif lb >= 0.0 and m_a + m_b * lb <= 0.0:
                    lg = lb  # eq. 4.85 with M_in < 0
                else:
                    lg = c * abs(m_a)
    loss += lg * sgt * wt
    if clutch_locked:
        mc = me - mf - net.inertia[N_ENGINE] * wd[N_ENGINE]  # eq. 4.83 (generalised)
    for k in range(nM):
        dx[k] = wd[net.massive_nodes[k]]
    energy = 0.0
    for k in range(nM):
        n = net.massive_nodes[k]
        energy += 0.5 * net.inertia[n] * w[n] * w[n]
    for s in range(N_SHAFTS):
        if net.shaft_present[s]:
            dx[nM + s] = w[net.shaft_a[s]] - w[net.shaft_b[s]]
            eff, _e = backlash_twist(phi[s], net.shaft_backlash[s])
            energy += 0.5 * net.shaft_k[s] * eff * eff
        else:
            dx[nM + s] = 0.0
    ch[:] = 0.0
    base0 = phi_base(net)
    for k in range(base0, x.shape[0]):
        dx[k] = 0.0
    for u in range(nu):
        dw = w[net.unit_a[u]] - w[net.unit_b[u]]
        t = unit_T[u]
        base = CH_UNIT + N_UNIT_CH * net.unit_pos[u]
        ch[base + UNIT_CH_TORQUE] = t
        ch[base + UNIT_CH_DW] = dw
        ch[base + UNIT_CH_POWER] = t * dw
        if visco is not None:
            off = base0 + units.state_off[u]
            for k in range(N_UNIT_STATE):
                dx[off + k] = unit_dx[u, k]
            for k in range(N_UNIT_CHANNELS):
                ch[base + UNIT_CH_VISCO + k] = unit_ch[u, k]
    ch[CH_ENGINE_SPEED_RPM] = we * 30.0 / np.pi
    ch[CH_ENGINE_TORQUE] = me - mf
    ch[CH_ENGINE_FRICTION] = mf
    ch[CH_CLUTCH_TORQUE] = mc
    ch[CH_CLUTCH_CAP_STATIC] = cap_s
    ch[CH_CLUTCH_CAP_KINETIC] = cap_k
    ch[CH_CLUTCH_LOCKED] = 1.0 if clutch_locked else 0.0
    ch[CH_CLUTCH_SLIP] = we - wt
    ch[CH_CLUTCH_MARGIN] = cap_s - abs(mc) if clutch_locked else -1.0
    ch[CH_GEARBOX_LOSS] = lg
    ch[CH_INPUT_POWER] = mc * wt
    ch[CH_LOSS_POWER] = loss
    ch[CH_STORED_ENERGY] = energy
    ch[CH_THROTTLE_EFF] = effective_throttle(eng, throttle, we)
    ch[CH_GEAR] = gear
    for i in range(4):
        ch[CH_OMEGA + i] = w[N_WHEEL[i]]
        ch[CH_DRIVE_TORQUE + i] = shaft_T[3 + i]
    for s in range(N_SHAFTS):
        ch[CH_SHAFT + s] = shaft_T[s]
    ch[CH_GB_OUT_SPEED] = w[N_GB_OUT]
    ch[CH_CENTRE_SPEED] = w[N_CENTRE]
    ch[CH_ENGINE_NET_POWER] = (me - mf) * we
    ch[CH_BRAKE_POWER] = p_brake

