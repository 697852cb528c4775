"""The two integration paths of a built model: compiled RK4 and solve_ivp with events.

Both return the channel samples on the same uniform output grid, the mode-switch log and the
time at which the run stopped; both report a failed integration as
:class:`awdcli.errors.SimulationError` naming the time and the first non-finite state.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from awdcli.errors import SimulationError
from awdcli.sim.driver import driver_next_time
from awdcli.sim import modes as M
from awdcli.sim.adaptive import integrate_hybrid
from awdcli.sim.fixed_step import N_LOG_COLS, STATUS_NONFINITE, STATUS_STOPPED, rk4_chunk, sample
from awdcli.sim.model import (
    DD_CLUTCH_LOCKED,
    DD_DT_GEAR,
    DD_STOPPED,
    EV_CLUTCH,
    EV_STOP,
    EV_UPSHIFT,
    STOP_NONE,
    rhs_eval,
)

#: Simulated seconds per compiled chunk between progress reports.
CHUNK_S = 1.0
MAX_LOG = 10000
#: With visco-lock units, solve_ivp segments end at least this often so the units' hump-mode
#: switch (checked after accepted steps, :func:`awdcli.visco.unit.update_mode`) is applied
#: within this interval [s].
UNIT_CHECK_S = 0.005


def describe_flags(t: float, flags: int, gear: float, locked: float) -> list[dict]:
    """Event-log entries for the bit flags of :func:`awdcli.sim.modes.update_modes`."""
    out = []
    if flags & M.FLAG_DRIVER:
        out.append({"time_s": float(t), "kind": "shift_phase", "detail": f"gear {int(gear)}"})
    if flags & M.FLAG_GEAR:
        out.append({"time_s": float(t), "kind": "gear", "detail": f"gear {int(gear)} engaged"})
    if flags & M.FLAG_CLUTCH_LOCK:
        out.append({"time_s": float(t), "kind": "clutch", "detail": "stuck"})
    if flags & M.FLAG_CLUTCH_SLIP:
        out.append({"time_s": float(t), "kind": "clutch", "detail": "slipping"})
    if flags & M.FLAG_UNIT:
        out.append({"time_s": float(t), "kind": "visco_unit", "detail": "hump mode switched"})
    if flags & M.FLAG_LOAD:
        out.append({"time_s": float(t), "kind": "load", "detail": "full slip: load held"})
    if flags & M.FLAG_STOP:
        out.append({"time_s": float(t), "kind": "stop", "detail": "stop condition reached"})
    return out


def output_grid(duration_s: float, output_step_s: float) -> np.ndarray:
    """Uniform output times ``0, h, 2h, ... <= duration`` [s]."""
    n = int(np.floor(duration_s / output_step_s + 1e-9))
    return np.arange(n + 1) * output_step_s


def integrate_rk4(model, x0, dd0, duration_s: float, step_s: float, output_step_s: float,
                  progress: Callable[[float, float], None] | None = None):
    """Fixed-step RK4 (compiled) from t = 0 to ``duration_s``.

    Returns
    -------
    (times, rows, events, t_end, n_rhs)
    """
    P = model.P
    x = np.array(x0, dtype=np.float64)
    dd = np.array(dd0, dtype=np.float64)
    n_steps = int(round(duration_s / step_s))
    rec_every = max(1, int(round(output_step_s / step_s)))
    n_rec_max = n_steps // rec_every + 2
    T_rec = np.zeros(n_rec_max)
    CH_rec = np.zeros((n_rec_max, model.n_ch))
    log = np.zeros((MAX_LOG, N_LOG_COLS))
    n_rec = 0
    n_log = 0
    i = 0
    n_rhs = 0
    chunk = max(1, int(round(CHUNK_S / step_s)))
    status = 0
    while True:  # once at least: a run of no step still starts with its mode switches
        k = min(chunk, n_steps - i)
        status, done, n_rec, n_log, bad, nr = rk4_chunk(0.0, i, step_s, k, x, dd, P, rec_every, T_rec, CH_rec,
                                                    n_rec, log, n_log, i == 0)
        i += done
        n_rhs += nr
        if status == STATUS_NONFINITE:
            name = model.state_names[bad] if 0 <= bad < len(model.state_names) else f"state[{bad}]"
            raise SimulationError("state became non-finite (fixed-step RK4)", i * step_s, name)
        if progress is not None:
            progress(i * step_s, duration_s)
        if status == STATUS_STOPPED or i >= n_steps:
            break
    t_end = i * step_s
    if status != STATUS_STOPPED and (n_rec == 0 or T_rec[n_rec - 1] < t_end - 1e-12) and n_rec < n_rec_max:
        if i % rec_every == 0:
            T_rec[n_rec] = t_end
            CH_rec[n_rec] = sample(t_end, x, dd, P, model.n_ch)
            n_rec += 1
    events = []
    for j in range(min(n_log, MAX_LOG)):
        events.extend(describe_flags(log[j, 0], int(log[j, 1]), log[j, 2], log[j, 3]))
    if n_log > MAX_LOG:
        events.append({"time_s": float(log[MAX_LOG - 1, 0]), "kind": "event_log",
                       "detail": f"log full: the {n_log - MAX_LOG} later mode switches are not listed"})
    return T_rec[:n_rec].copy(), CH_rec[:n_rec].copy(), events, t_end, n_rhs


class VehicleSystem:
    """The built model as a hybrid system for :func:`awdcli.sim.adaptive.integrate_hybrid`."""

    def __init__(self, model, dd0, breaks):
        self.model = model
        self.P = model.P
        self.dd = np.array(dd0, dtype=np.float64)
        self.nch = model.n_ch
        self.state_names = model.state_names
        self.breaks = np.asarray(sorted(set(float(b) for b in breaks)), dtype=float)
        self.n_rhs = 0
        self._memo_t = None
        self._memo_x = None
        self._memo = None

    def _eval(self, t, x):
        if self._memo_t == t and self._memo_x is not None and np.array_equal(self._memo_x, x):
            return self._memo
        self.n_rhs += 1
        res = rhs_eval(float(t), np.ascontiguousarray(x, dtype=np.float64), self.dd, self.P, self.nch)
        self._memo_t = t
        self._memo_x = np.array(x, copy=True)
        self._memo = res
        return res

    def fun(self, t, x):
        dx = self._eval(t, x)[0]
        if not np.isfinite(dx).all():
            # solve_ivp cannot recover from a non-finite derivative: report it at once
            bad = int(np.flatnonzero(~np.isfinite(dx))[0])
            name = self.state_names[bad] if bad < len(self.state_names) else f"state[{bad}]"
            raise SimulationError("derivative became non-finite (solve_ivp)", float(t), name)
        return dx

    def sample(self, t, x):
        return self._eval(t, x)[1].copy()

    def event_functions(self):
        evs = []
        drv = self.P.drv
        if drv.auto_upshift:
            def up(t, x):
                return self._eval(t, x)[2][EV_UPSHIFT]

            up.terminal = True
            up.direction = 1.0
            evs.append(up)

        def clutch(t, x):
            return self._eval(t, x)[2][EV_CLUTCH]

        clutch.terminal = True
        clutch.direction = -1.0 if self.dd[DD_CLUTCH_LOCKED] > 0.5 else 0.0
        evs.append(clutch)
        if self.P.stop_mode != STOP_NONE:
            def stop(t, x):
                return self._eval(t, x)[2][EV_STOP]

            stop.terminal = True
            stop.direction = -1.0
            evs.append(stop)
        return evs

    def next_break(self, t):
        cands = [np.inf]
        j = np.searchsorted(self.breaks, t + 1e-12, side="right")
        if j < len(self.breaks):
            cands.append(float(self.breaks[j]))
        tn = float(driver_next_time(self.dd, self.P.drv))
        if tn > t + 1e-12:
            cands.append(tn)
        if self.P.stop_mode != STOP_NONE and self.P.stop_after > t + 1e-12:
            cands.append(float(self.P.stop_after))
        if self.P.visco is not None:
            cands.append(t + UNIT_CHECK_S)
        return min(cands)

    def on_event(self, t, x):
        x_new = np.array(x, dtype=np.float64)
        flags = int(M.update_modes(float(t), x_new, self.dd, self.P, self.nch))
        self._memo_t = None
        desc = describe_flags(t, flags, self.dd[DD_DT_GEAR], self.dd[DD_CLUTCH_LOCKED]) if flags else []
        return x_new, bool(self.dd[DD_STOPPED] > 0.5), desc


def integrate_ivp(model, x0, dd0, duration_s: float, output_step_s: float, *, method: str, rtol: float,
                  atol: float, max_step_s: float | None, breaks,
                  progress: Callable[[float, float], None] | None = None):
    """solve_ivp with events from t = 0 to ``duration_s``.

    Returns
    -------
    (times, rows, events, t_end, n_rhs)
    """
    sysm = VehicleSystem(model, dd0, breaks)
    x = np.array(x0, dtype=np.float64)
    # the same start-of-run mode check as the fixed-step path
    x, _, ev0 = sysm.on_event(0.0, x)
    grid = output_grid(duration_s, output_step_s)
    times, rows, events, t_end = integrate_hybrid(
        sysm, x, 0.0, duration_s, grid, method=method, rtol=rtol, atol=atol,
        max_step=np.inf if max_step_s is None else float(max_step_s), progress=progress,
    )
    return times, rows, ev0 + events, t_end, sysm.n_rhs
