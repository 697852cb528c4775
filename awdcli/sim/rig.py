"""Device test rig (thesis 5.5-5.6): output side locked, input driven by a speed profile.

The unit sees the input speed as its relative speed (VC: input shaft against the locked
housing; LSD shaft-to-carrier: side gear against the locked crown wheel, 5.5.2.1).  The drive
is an ideal speed source, or, with a drive torque limit, a speed-controlled motor with that
torque limit in the limit of small inertia (:func:`_drive_speed`): it follows the profile
while it can hold the speed; the speeds at which the unit takes more than the limit are bands
it cannot cross, so it stalls at the lower edge of such a band (the stable equilibrium, where
the unit takes exactly the limit and its torque rises with speed), reached continuously from
the speed it had; the unit's torque-speed curve need not be monotone (hump mode, section 5.4).
The drive speed is carried from step to step, and every output row is the very evaluation that
starts an integration step, so the recorded speed and torque are what was integrated.

The unit state is integrated with the compiled Runge-Kutta 4 scheme the thesis uses (ODE4,
1 ms, section 5.4.4), each step split into sub-steps where the plate position relaxes fast
(its rate times the sub-step at most :data:`PLATE_RATE_STEP`); the hump mode is switched after
every sub-step by :func:`awdcli.visco.unit.update_mode`.  The speed profile is piecewise
linear.  The first time the core passes the fluid's maximum service temperature or the bulk
pressure the housing's pressure rating is recorded as an event; the run may stop there.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from awdcli.config.units import RPM
from awdcli.errors import SimulationError
from awdcli.kernels import allocating_kernel, kernel
from awdcli.visco.hump import xi_stop
from awdcli.visco.onset import edge_contact_index, hump_onset_index
from awdcli.visco.params import MODEL_FULL, UnitParams
from awdcli.visco.unit import (
    KELVIN,
    MODE_SHEAR,
    X_MODE,
    X_PLATE,
    X_CORE_K,
    CH_AIR_FRACTION,
    CH_COULOMB,
    CH_CORE_C,
    CH_FREE_VOID,
    CH_HOUSING_C,
    CH_MODE,
    CH_PLATE_POSITION,
    CH_PRESSURE,
    CH_TAB_TWIST,
    CH_TORQUE,
    CH_VISCOUS,
    CHANNEL_NAMES,
    N_UNIT_CHANNELS,
    X_HEAT_OUT_J,
    X_WORK_J,
    initial_state,
    stored_heat_J,
    unit_rhs,
    update_mode,
)

_CH_ORDER = np.array(
    [
        CH_TORQUE,
        CH_VISCOUS,
        CH_COULOMB,
        CH_CORE_C,
        CH_HOUSING_C,
        CH_PRESSURE,
        CH_AIR_FRACTION,
        CH_FREE_VOID,
        CH_PLATE_POSITION,
        CH_TAB_TWIST,
        CH_MODE,
    ],
    dtype=np.int64,
)
"""Unit channels recorded in the rig table, in column order."""

RIG_COLUMNS = ("time_s", "speed_diff_rpm") + tuple(CHANNEL_NAMES[i] for i in _CH_ORDER)
"""Columns of the rig table (``rig.csv``), in order: time, differential speed, then the
unit channels of :data:`_CH_ORDER` under their :data:`awdcli.visco.unit.CHANNEL_NAMES`."""


@dataclass
class RigResult:
    """Result of one rig run.

    Attributes
    ----------
    table : pandas.DataFrame
        Columns :data:`RIG_COLUMNS`.
    work_J : float
        Work done by the drive ``int T dw dt`` [J].
    stored_J : float
        Heat stored in core and housing [J].
    heat_out_J : float
        Heat that left the unit [J].
    meta : dict
        Model level, step, steps taken, wall time, ``edge_contact_s`` (first time in contact,
        the plates at the stop) and ``hump_onset_s`` (first time in contact with the voids
        filled: the thesis's hump, :mod:`awdcli.visco.onset`), each None if it does not occur,
        drive torque limit, ``events`` (limits crossed), ``stopped_at_limit``, ``max_substeps`` and
        ``converged`` (step control).
    """

    table: pd.DataFrame
    work_J: float
    stored_J: float
    heat_out_J: float
    meta: dict = field(default_factory=dict)


@kernel
def _speed(t, pt, pw):
    """Profile speed [rad/s] at time ``t`` [s] (piecewise linear through ``pt`` [s], ``pw`` [rad/s])."""
    n = pt.size
    if t <= pt[0]:
        return pw[0]
    if t >= pt[n - 1]:
        return pw[n - 1]
    i = np.searchsorted(pt, t) - 1
    if i < 0:
        i = 0
    f = (t - pt[i]) / (pt[i + 1] - pt[i])
    return pw[i] + f * (pw[i + 1] - pw[i])


_D0 = 1.0e-3
"""First step of the drive-speed search [rad/s] (about one 1 ms step of the thesis ramp)."""


@kernel
def _excess(u, sign, x, p, limit, dx, ch):
    """Unit torque magnitude over the drive limit [N m] at the drive speed ``sign * u`` [rad/s]."""
    return abs(unit_rhs(sign * u, x, p, dx, ch)) - limit


@kernel
def _root(lo, f_lo, hi, f_hi, sign, x, p, limit, dx, ch):
    """Illinois regula falsi for ``_excess = 0`` in ``[lo, hi]`` with ``f_lo <= 0 < f_hi`` (either order) [rad/s]."""
    side = 0
    w = lo
    for _ in range(100):
        w = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        f = _excess(w, sign, x, p, limit, dx, ch)
        if abs(f) <= 1e-9 * limit or abs(hi - lo) <= 1e-12 * (1.0 + abs(hi)):
            break
        if (f > 0.0) == (f_hi > 0.0):
            hi = w
            f_hi = f
            if side == 1:
                f_lo *= 0.5
            side = 1
        else:
            lo = w
            f_lo = f
            if side == -1:
                f_hi *= 0.5
            side = -1
    return w


@kernel
def _descend(u, f, u_cap, sign, x, p, limit, dx, ch):
    """From a speed ``u`` [rad/s] where the unit takes more than the limit (``f > 0``), the first
    speed below it where it takes exactly the limit (the lower edge of that band) [rad/s]."""
    d = _D0 * (1.0 + 1e-3 * u)
    hi = u
    f_hi = f
    while True:
        lo = hi - d
        if lo <= 0.0:
            lo = 0.0
            f_lo = -limit  # no torque at rest
        else:
            f_lo = _excess(lo, sign, x, p, limit, dx, ch)
        if f_lo <= 0.0:
            return _root(lo, f_lo, hi, f_hi, sign, x, p, limit, dx, ch)
        hi = lo
        f_hi = f_lo
        d = min(2.0 * d, 0.1 * u_cap + _D0)


@kernel
def _drive_speed(w_ref, w_from, x, p, limit, dx, ch):
    """Speed the drive delivers [rad/s] at the unit state ``x``, reached from ``w_from`` [rad/s].

    The drive is a speed-controlled motor with the torque limit ``limit`` [N m] (0: none, an
    ideal speed source) in the limit of small inertia.  It delivers its set speed ``w_ref``
    [rad/s] when it can hold it; the speeds at which the unit takes more than the limit are
    bands it cannot cross.  Accelerating from ``w_from`` towards ``w_ref`` it stalls at the
    lower edge of the first band on the way (where the unit takes exactly the limit and the
    torque rises with speed: the stable equilibrium); decelerating, or inside a band, it falls
    to the lower edge of the band.  The torque-speed curve need not be monotone (hump mode).
    A reversal passes through rest, where the unit takes no torque.
    """
    if limit <= 0.0 or w_ref == 0.0:
        return w_ref
    sign = 1.0 if w_ref > 0.0 else -1.0
    u_ref = abs(w_ref)
    u0 = max(sign * w_from, 0.0)
    if u_ref <= u0:
        f = _excess(u_ref, sign, x, p, limit, dx, ch)
        if f <= 0.0:
            return w_ref
        return sign * _descend(u_ref, f, u_ref, sign, x, p, limit, dx, ch)
    if u0 > 0.0:
        f0 = _excess(u0, sign, x, p, limit, dx, ch)
        if f0 > 0.0:
            return sign * _descend(u0, f0, u_ref, sign, x, p, limit, dx, ch)
    else:
        f0 = -limit
    d = _D0 * (1.0 + 1e-3 * u0)
    lo = u0
    f_lo = f0
    while True:
        hi = min(lo + d, u_ref)
        f_hi = _excess(hi, sign, x, p, limit, dx, ch)
        if f_hi > 0.0:
            return sign * _root(lo, f_lo, hi, f_hi, sign, x, p, limit, dx, ch)
        if hi >= u_ref:
            return w_ref
        lo = hi
        f_lo = f_hi
        d = min(2.0 * d, 0.1 * u_ref + _D0)


@kernel
def _stage(x, k_prev, h, w_ref, w_from, p, limit, xt, k_out, ch):
    """One Runge-Kutta stage: ``k_out = f(x + h k_prev)`` at the drive speed for ``w_ref``
    reached from ``w_from`` [rad/s]."""
    for i in range(x.size):
        xt[i] = x[i] + h * k_prev[i]
    w = _drive_speed(w_ref, w_from, xt, p, limit, k_out, ch)
    unit_rhs(w, xt, p, k_out, ch)


@kernel
def _plate_rate(w, x, k1, p, xt, dx, ch):
    """Relaxation rate of the plate position ``|d(dxi/dt)/dxi|`` [1/s] at the drive speed ``w``
    [rad/s] and the state ``x`` with its derivatives ``k1`` (0 outside the shear mode of the full
    level)."""
    if p.model != MODEL_FULL or int(x[X_MODE] + 0.5) != MODE_SHEAR:
        return 0.0
    stop = xi_stop(p)
    eps = 1e-4
    for i in range(x.size):
        xt[i] = x[i]
    if x[X_PLATE] + eps < stop:
        xt[X_PLATE] = x[X_PLATE] + eps
    else:
        xt[X_PLATE] = x[X_PLATE] - eps
    unit_rhs(w, xt, p, dx, ch)
    return abs(dx[X_PLATE] - k1[X_PLATE]) / eps


@allocating_kernel
def _integrate(x0, p, pt, pw, dt, n_steps, every, out, ch_order, limit, rate_h, max_sub, stop_at_limit, lim_out):
    """RK4 over ``n_steps`` steps of ``dt`` [s] from the state ``x0``, each split into sub-steps.

    A step is split into ``n = ceil(rate * dt / rate_h)`` sub-steps (at most ``max_sub``), with
    ``rate`` the plate position's relaxation rate at the step's start [1/s], so that RK4 resolves
    the fastest state.  Fills a row of ``out`` every ``every`` steps (time [s], drive speed
    [rad/s], the unit channels ``ch_order``) from the very evaluation that starts the step, so
    the rows show what was integrated; ``limit`` is the drive torque limit [N m] (0: none).
    ``lim_out`` rows (core temperature, bulk pressure): first time [s] and value at which the
    core temperature exceeds ``p.max_temp_K`` and the bulk pressure ``p.max_pressure_Pa``
    (time -1: never); with ``stop_at_limit`` the run stops there.  Returns
    ``(x, ok, step, rows, n_sub_max, capped)``: final state, False if it became non-finite at
    ``step``, rows written, the most sub-steps taken in one step, and whether the sub-step
    count was capped at ``max_sub`` in any step.
    """
    n = x0.size
    x = x0.copy()
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    xt = np.empty(n)
    dx = np.empty(n)
    ch = np.empty(N_UNIT_CHANNELS)
    row = 0
    n_sub_max = 1
    capped = False
    lim_out[0, 0] = -1.0
    lim_out[1, 0] = -1.0
    w = _drive_speed(_speed(0.0, pt, pw), 0.0, x, p, limit, k1, ch)
    for step in range(n_steps + 1):
        t = step * dt
        unit_rhs(w, x, p, k1, ch)
        if step % every == 0:
            out[row, 0] = t
            out[row, 1] = w
            for j in range(ch_order.size):
                out[row, 2 + j] = ch[ch_order[j]]
            row += 1
        hit = False
        if lim_out[0, 0] < 0.0 and x[X_CORE_K] > p.max_temp_K:
            lim_out[0, 0] = t
            lim_out[0, 1] = x[X_CORE_K]
            hit = True
        if lim_out[1, 0] < 0.0 and ch[CH_PRESSURE] > p.max_pressure_Pa:
            lim_out[1, 0] = t
            lim_out[1, 1] = ch[CH_PRESSURE]
            hit = True
        if step == n_steps or (hit and stop_at_limit):
            if step % every != 0:
                out[row, 0] = t
                out[row, 1] = w
                for j in range(ch_order.size):
                    out[row, 2 + j] = ch[ch_order[j]]
                row += 1
            return x, True, step, row, n_sub_max, capped
        rate = _plate_rate(w, x, k1, p, xt, dx, ch)
        n_sub = int(math.ceil(rate * dt / rate_h)) if rate * dt > rate_h else 1
        if n_sub > max_sub:
            n_sub = max_sub
            capped = True
        if n_sub > n_sub_max:
            n_sub_max = n_sub
        h = dt / n_sub
        for k in range(n_sub):
            ts = t + k * h
            if k > 0:
                unit_rhs(w, x, p, k1, ch)
            wm_ref = _speed(ts + 0.5 * h, pt, pw)
            we_ref = _speed(ts + h, pt, pw)
            _stage(x, k1, 0.5 * h, wm_ref, w, p, limit, xt, k2, ch)
            _stage(x, k2, 0.5 * h, wm_ref, w, p, limit, xt, k3, ch)
            _stage(x, k3, h, we_ref, w, p, limit, xt, k4, ch)
            for i in range(n):
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            for i in range(n):
                if not np.isfinite(x[i]):
                    return x, False, step, row, n_sub_max, capped
            w_new = _drive_speed(we_ref, w, x, p, limit, dx, ch)
            if update_mode(w_new, x, p):
                w_new = _drive_speed(we_ref, w, x, p, limit, dx, ch)
            w = w_new
    return x, True, n_steps, row, n_sub_max, capped


PLATE_RATE_STEP = 0.5
"""Largest product of the plate position's relaxation rate and the RK4 (sub-)step [-]; with
0.5 the default rig result agrees with a 20 times finer step within 1 % (the test at 5000 rpm)."""

MAX_SUBSTEPS = 200
"""Most sub-steps per integration step; a run that needs more is flagged ``converged: False``."""


def run_rig(
    params: UnitParams,
    profile_time_s,
    profile_speed_radps,
    initial_temp_K: float,
    dt_s: float = 1.0e-3,
    output_dt_s: float = 0.05,
    drive_torque_limit_Nm: float | None = None,
    stop_at_limit: bool = False,
    rate_step: float = PLATE_RATE_STEP,
) -> RigResult:
    """Run the rig: integrate one unit through a speed profile.

    Parameters
    ----------
    params : UnitParams
        The unit (its ``model`` field selects the model level).
    profile_time_s, profile_speed_radps : array_like
        Piecewise-linear input speed profile: increasing times [s] from 0 and speeds
        [rad/s].
    initial_temp_K : float
        Initial core and housing (skin) temperature [K].
    dt_s : float
        Integration step [s] (thesis: 1 ms); split into sub-steps where the plate position
        relaxes faster than ``rate_step / dt_s``.
    output_dt_s : float
        Interval of the output rows [s] (a multiple of ``dt_s``).
    drive_torque_limit_Nm : float, optional
        Torque limit of the drive [N m]; ``None``: ideal speed source.
    stop_at_limit : bool
        Stop the run when the core temperature or the bulk pressure first exceeds the unit's
        limit (``max_temp_K``, ``max_pressure_Pa``).
    rate_step : float
        Largest relaxation rate times sub-step [-] (:data:`PLATE_RATE_STEP`).

    Returns
    -------
    RigResult
        ``meta["events"]`` lists each limit crossed as ``{time_s, quantity, value, limit}``
        (quantity ``core_temp_C`` or ``pressure_Pa``, value and limit in that unit);
        ``meta["max_substeps"]`` and ``meta["converged"]`` report the step control.

    Raises
    ------
    SimulationError
        When the state becomes non-finite.
    """
    pt = np.ascontiguousarray(profile_time_s, dtype=np.float64)
    pw = np.ascontiguousarray(profile_speed_radps, dtype=np.float64)
    if pt.ndim != 1 or pt.size < 2 or pt.size != pw.size:
        raise ValueError("profile: needs at least two (time, speed) points of equal length")
    if abs(pt[0]) > 1e-12 or np.any(np.diff(pt) <= 0.0):
        raise ValueError("profile: times must start at 0 and increase")
    if not (dt_s > 0.0 and output_dt_s >= dt_s):
        raise ValueError("dt_s: must be > 0 and not above output_dt_s")
    if not (rate_step > 0.0 and np.isfinite(rate_step)):
        raise ValueError(f"rate_step: must be > 0, got {rate_step!r}")
    limit = 0.0 if drive_torque_limit_Nm is None else float(drive_torque_limit_Nm)
    if not (np.isfinite(limit) and limit >= 0.0) or (drive_torque_limit_Nm is not None and limit == 0.0):
        raise ValueError(f"drive_torque_limit_Nm: must be > 0, got {drive_torque_limit_Nm!r}")
    every = max(int(round(output_dt_s / dt_s)), 1)
    n_steps = int(np.ceil(pt[-1] / dt_s - 1e-9))
    n_rows = n_steps // every + 2
    out = np.zeros((n_rows, 2 + _CH_ORDER.size))
    lim = np.zeros((2, 2))
    x0 = initial_state(params, initial_temp_K)
    t0 = time.perf_counter()
    x, ok, step, rows, n_sub, capped = _integrate(
        x0, params, pt, pw, dt_s, n_steps, every, out, _CH_ORDER, limit, float(rate_step), MAX_SUBSTEPS,
        bool(stop_at_limit), lim,
    )
    wall = time.perf_counter() - t0
    if not ok:
        raise SimulationError("unit state became non-finite", time_s=step * dt_s, channel="unit state")
    out = out[:rows]
    table = pd.DataFrame(out, columns=["time_s", "speed_radps", *RIG_COLUMNS[2:]])
    table.insert(1, "speed_diff_rpm", table.pop("speed_radps") / RPM)
    table["mode"] = table["mode"].round().astype(int)
    i_edge = edge_contact_index(table["mode"])
    i_hump = hump_onset_index(table["mode"], table["free_void_fraction"])
    events = []
    if lim[0, 0] >= 0.0:
        events.append({"time_s": float(lim[0, 0]), "quantity": "core_temp_C", "value": float(lim[0, 1] - KELVIN),
                       "limit": float(params.max_temp_K - KELVIN)})
    if lim[1, 0] >= 0.0:
        events.append({"time_s": float(lim[1, 0]), "quantity": "pressure_Pa", "value": float(lim[1, 1]),
                       "limit": float(params.max_pressure_Pa)})
    events.sort(key=lambda e: e["time_s"])
    meta = {
        "model": int(params.model),
        "dt_s": dt_s,
        "steps": int(step),
        "wall_time_s": wall,
        "edge_contact_s": None if i_edge is None else float(table["time_s"].iloc[i_edge]),
        "hump_onset_s": None if i_hump is None else float(table["time_s"].iloc[i_hump]),
        "drive_torque_limit_Nm": drive_torque_limit_Nm,
        "events": events,
        "stopped_at_limit": bool(stop_at_limit and events and step < n_steps),
        "max_substeps": int(n_sub),
        "converged": not capped,
    }
    return RigResult(table, float(x[X_WORK_J]), float(stored_heat_J(x, x0, params)), float(x[X_HEAT_OUT_J]), meta)
