"""Compiled fixed-step integrator: classic fourth-order Runge-Kutta (thesis 4.3: ODE4, 1 ms).

The whole loop runs in compiled code: four right-hand-side evaluations per step with the
discrete states held, then the mode transitions of :func:`awdcli.sim.modes.update_modes` at
the new time (so a clutch or gear switch takes effect within one step of its condition).
The right-hand side at the start of a step doubles as the channel sample of that time and as
the first stage of the step; it is the evaluation the mode update makes at the new time
(:func:`awdcli.sim.modes.update_modes_into`), evaluated again only when a transition changed
the state after it (clutch lock, visco-lock unit mode switch, stop).  Only the rows that are
recorded carry the energy-audit powers (``DD_SKIP_AUDIT`` of :mod:`awdcli.sim.model`): the
other stages leave them out, which the audit, integrated over the recorded rows, never reads.

Clutch stick-slip: a slipping clutch's torque is the kinetic capacity with the sign of the
slip (eq. 4.81), so it reverses where the slip crosses zero; a step across that crossing
would integrate a torque that changes sign inside the step, and the slip would saw-tooth
around zero without ever being seen to cross it at a step boundary.  Each (sub-)step whose
linear prediction from its first stage, ``s + h ds/dt``, changes the slip's sign is
therefore split at the predicted crossing (:func:`awdcli.sim.modes.clutch_crossing`): an
RK4 step to the crossing, the stick test of eq. 4.82-4.83 there
(:func:`awdcli.sim.modes.try_stick`: the clutch sticks if the torque the stuck constraint
needs stays within the static capacity, and the speeds are projected onto it), then the rest
of the step in the mode that holds.  The variable-step integrator locates the same crossing
as an event.

Low-speed sub-steps: the wheel-spin equations are stiff when a wheel turns slowly, because
the tyre's slip (eq. 3.37) is normalised by the wheel's own speed: the eigenvalue of a wheel
is about ``lambda = (dF_x/di) r^2 / (J v)`` (``i`` the slip, ``r`` the rolling radius, ``J``
the wheel's spin inertia), written ``lambda = K g(v) / J`` with ``g(v) = v / (v^2 + v_eps^2)``,
``v`` the larger of the vehicle and tread speeds and ``v_eps`` the tyre model's standstill
regularisation.  Measured on the library tyre near free rolling (slips -0.05..0.02, loads
2-8 kN, 1-3.3 bar): ``(dF_x/di) r^2`` up to 2.6e3 N m^2 on clay, 3.3e3 on sand and 4.6e3 on
loam; a free-rolling wheel (the undriven axle of FWD/RWD, ``J`` = 1 kg m^2) is the stiffest.
RK4 is stable for ``|lambda h| < 2.78``.  The bound ``STIFF_K = 6000 N m^2`` (1.3 times the
measured bound) says which wheels may need sub-steps: those whose ``h STIFF_K g(v) / J``
exceeds ``LAMBDA_H = 2.5`` (:func:`substeps` gives that bound's count, ``n_b``; at the speeds of
the manoeuvres, above about 2.5 m/s, and at rest it is 1 and the integrator is the plain
1 ms RK4 of the thesis).  (A bound of 2000 m/s^2 used before left a free-rolling wheel on loam
unstable between about 0.5 and 1.7 m/s: its force jumped by several hundred newtons late in a
drawbar pull test.)  For each of them the right-hand side at the step's start also gives its
spin stiffness ``S_i = dM_drive/d omega`` [N m s/rad] (``DD_SPIN_EST`` of
:mod:`awdcli.sim.model`: forward differences of that wheel's tyre model, its warm-start row
copied; the largest slope at its speed, at the step's end that its first stage predicts, and
at free rolling where that path crosses it), and the step is divided into
``n = max_i ceil(h SPIN_SAFETY S_i / (J_i LAMBDA_H))`` equal sub-steps, 1 to ``MAX_SUBSTEPS``.
``S_i / J_i`` is the magnitude of the wheel's spin eigenvalue (the diagonal of the Jacobian;
the most negative eigenvalue of the whole model lies within 3 % of the largest, the coupling
through the chassis, which ``SPIN_SAFETY = 1.05`` covers; with it every sub-step has
``|lambda h| <= 2.38`` and RK4's factor ``R(-2.38) = 0.54``).  On the library soils the bound
is about 1.35 times a free-rolling wheel's ``S v`` on loam (about 4.4e3 N m^2 in the slow
phase of the drawbar pull test) and 2.3 times on clay, so this takes 18-50 % fewer
right-hand sides than ``n_b`` there.  On a soil stiffer than the bound (a shear modulus of
1 mm: ``S v`` about 7e4 N m^2) it takes more: the slow wheels stay stable where ``n_b`` let
them jump to a spurious slip.  Left as before: a wheel above the sub-stepping speed gets no
stiffness, so on such a soil a fast wheel's plain step may still be unstable (the bound
holds for the library soils), and ``MAX_SUBSTEPS`` caps the count below about 0.6 m/s there.

:func:`rk4_chunk` integrates a given number of steps from the current state (in place), so
the caller can report progress between chunks.  It returns a status: ``STATUS_OK``,
``STATUS_STOPPED`` (the manoeuvre's stop condition), ``STATUS_NONFINITE`` (a state became NaN
or infinite; the index of the first bad state is returned).
"""

from __future__ import annotations

import numpy as np

from awdcli.kernels import allocating_kernel, allocating_kernel_inline, kernel, kernel_inline
from awdcli.sim.channels import CH_CLUTCH_CMD
from awdcli.sim.model import (
    DD_CLUTCH_LOCKED,
    DD_DT_GEAR,
    DD_SKIP_AUDIT,
    DD_SPIN_EST,
    DD_SPIN_H,
    DD_SPIN_STIFF,
    DD_STOPPED,
    IX_DT,
    N_EV,
    rhs,
    rhs_eval,
    spin_rate,
)
from awdcli.sim.modes import FLAG_CLUTCH_LOCK, clutch_crossing, try_stick, update_modes_into
from awdcli.terra.contact import warm_start

STATUS_OK = 0
STATUS_STOPPED = 1
STATUS_NONFINITE = 2

STIFF_K = 6000.0  # bound of (dF_x/di) r^2 near free rolling [N m^2]
LAMBDA_H = 2.5  # largest |lambda h| of a sub-step (RK4 is stable below 2.78) [-]
MAX_SUBSTEPS = 50
SPIN_SAFETY = 1.05  # factor on the spin stiffness computed at the step's start [-]

#: Columns of the event log: time [s], flags (awdcli.sim.modes FLAG_*), gear, clutch locked.
N_LOG_COLS = 4


@kernel
def substeps(x, P, dt):
    """The stiffness bound's count ``n_b`` of RK4 sub-steps for a step ``dt`` at state ``x``
    (module docstring): 1 where no wheel is slow enough to need its stiffness; the loop sizes
    the sub-steps from the stiffness itself (:func:`spin_substeps`)."""
    g = 0.0
    for i in range(4):
        gi = spin_rate(x[6], x[IX_DT + P.wheel_state[i]], P.tyre_f if i < 2 else P.tyre_r, P.topt.v_eps)
        if gi > g:
            g = gi
    n = int(np.ceil(dt * STIFF_K * g / LAMBDA_H))
    if n < 1:
        n = 1
    if n > MAX_SUBSTEPS:
        n = MAX_SUBSTEPS
    return n


@kernel_inline
def spin_threshold(dt):
    """``dd[DD_SPIN_EST]`` for a step of ``dt`` [s]: the ``g(v) / J`` [s/(kg m^3)] of
    :func:`substeps` above which a wheel's bound asks for sub-steps, and its spin stiffness
    is computed."""
    return LAMBDA_H / (dt * STIFF_K)


@kernel_inline
def spin_substeps(dd, P, dt):
    """Sub-steps of a step of ``dt`` from the wheels' spin stiffnesses ``dd[DD_SPIN_STIFF + i]``
    computed at its start (module docstring), 1 to ``MAX_SUBSTEPS``."""
    n = 1
    for i in range(4):
        tyre = P.tyre_f if i < 2 else P.tyre_r
        lam_h = dt * SPIN_SAFETY * dd[DD_SPIN_STIFF + i] / tyre.inertia
        ni = int(np.ceil(lam_h / LAMBDA_H))
        if ni > n:
            n = ni
    if n > MAX_SUBSTEPS:
        n = MAX_SUBSTEPS
    return n


@kernel_inline
def _log_event(log, n_log, t, flags, dd):
    """Append ``(t, flags, gear, clutch locked)`` to the event log if it has room; the new
    count (it goes on counting beyond the log's rows, so the caller can report the events
    that were not recorded)."""
    if n_log < log.shape[0]:
        log[n_log, 0] = t
        log[n_log, 1] = flags
        log[n_log, 2] = dd[DD_DT_GEAR]
        log[n_log, 3] = dd[DD_CLUTCH_LOCKED]
    return n_log + 1


@kernel_inline
def _rk4_step(t, h, x, dd, P, k1, k2, k3, k4, xt, chw, evw):
    """One classic RK4 step of ``h`` from ``(t, x)`` with ``k1 = f(t, x)`` given (in place)."""
    n = x.shape[0]
    h2 = 0.5 * h
    for k in range(n):
        xt[k] = x[k] + h2 * k1[k]
    rhs(t + h2, xt, dd, P, k2, chw, evw)
    for k in range(n):
        xt[k] = x[k] + h2 * k2[k]
    rhs(t + h2, xt, dd, P, k3, chw, evw)
    for k in range(n):
        xt[k] = x[k] + h * k3[k]
    rhs(t + h, xt, dd, P, k4, chw, evw)
    for k in range(n):
        x[k] += h / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k])


@allocating_kernel
def rk4_chunk(t0, i0, dt, n_steps, x, dd, P, rec_every, T_rec, CH_rec, n_rec, log, n_log, start_modes):
    """Advance ``x``/``dd`` by up to ``n_steps`` RK4 steps of ``dt`` from step ``i0``.

    The tyres' equilibrium iterations are warm-started from each wheel's previous solution
    while the chunk runs (:func:`awdcli.terra.contact.warm_start`; the stored solutions are
    forgotten at the start and the warm start is switched off at the end, so every other
    caller of the right-hand side sees the cold, history-free evaluation).

    Parameters
    ----------
    t0 : float
        Time of step 0 [s] (the time of step ``i`` is ``t0 + i dt``).
    i0 : int
        Index of the current step.
    dt : float
        Step [s].
    n_steps : int
        Steps to take.
    x, dd : ndarray
        Continuous and discrete state at step ``i0`` (modified in place).
    P : SimParams
    rec_every : int
        Record the channels every ``rec_every`` steps (when ``i % rec_every == 0``).
    T_rec, CH_rec : ndarray
        Record buffers: times [s] and channel rows (SI).
    n_rec : int
        Records already in the buffers.
    log : ndarray (max_log, N_LOG_COLS)
        Event log buffer.
    n_log : int
        Entries already in the log.
    start_modes : bool
        Apply the mode transitions of :func:`awdcli.sim.modes.update_modes` at step ``i0``
        first, logged there (the start of a run: the initial state may contradict its gear or
        clutch state), so that the loop is the only compiled kernel a run needs besides the
        right-hand side.

    Returns
    -------
    (status, steps_done, n_rec, n_log, bad_index, n_rhs)
    """
    warm_start(P.topt.warm, True)
    res = _rk4_chunk(t0, i0, dt, n_steps, x, dd, P, rec_every, T_rec, CH_rec, n_rec, log, n_log, start_modes)
    warm_start(P.topt.warm, False)
    dd[DD_SKIP_AUDIT] = 0.0
    dd[DD_SPIN_EST] = 0.0
    return res


@allocating_kernel_inline
def _rk4_chunk(t0, i0, dt, n_steps, x, dd, P, rec_every, T_rec, CH_rec, n_rec, log, n_log, start_modes):
    """:func:`rk4_chunk` without switching the warm start and without resetting
    ``dd[DD_SKIP_AUDIT]`` on return."""
    n = x.shape[0]
    nch = CH_rec.shape[1]
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    xt = np.empty(n)
    ch = np.empty(nch)
    chw = np.empty(nch)
    ev = np.empty(N_EV)
    evw = np.empty(N_EV)
    n_rhs = 0
    # each pass: the mode transitions at step i (not at the start of a chunk unless
    # start_modes) and the right-hand side there, which is the channel row of step i and the
    # first stage of its step; then, unless the chunk is done, the step (one place for each
    # call of the inlined mode update and RK4 step, which the compiler would copy)
    j = 0
    while True:
        i = i0 + j
        t = t0 + i * dt
        current = False
        # the row of step i is recorded every rec_every steps
        dd[DD_SKIP_AUDIT] = 0.0 if i % rec_every == 0 else 1.0
        # the slow wheels' spin stiffness comes with that row
        dd[DD_SPIN_EST] = spin_threshold(dt)
        dd[DD_SPIN_H] = dt
        if j > 0 or start_modes:
            flags, current = update_modes_into(t, x, dd, P, k1, ch, ev)
            if flags != 0:
                n_log = _log_event(log, n_log, t, flags, dd)
        if not current:
            rhs(t, x, dd, P, k1, ch, ev)
        if j == 0:
            n_rhs += 1
        if j >= n_steps:
            break
        if i % rec_every == 0 and n_rec < T_rec.shape[0]:
            T_rec[n_rec] = t
            CH_rec[n_rec, :] = ch
            n_rec += 1
        if dd[DD_STOPPED] > 0.5:
            return STATUS_STOPPED, j, n_rec, n_log, -1, n_rhs
        dd[DD_SKIP_AUDIT] = 1.0  # the stages' channel rows are never recorded
        n_sub = spin_substeps(dd, P, dt)
        dd[DD_SPIN_EST] = 0.0
        h = dt / n_sub
        for sub in range(n_sub):
            ts = t + sub * h
            if sub > 0:
                rhs(ts, x, dd, P, k1, chw, evw)
            cmd_clutch = ch[CH_CLUTCH_CMD] if sub == 0 else chw[CH_CLUTCH_CMD]
            tau = clutch_crossing(x, dd, P, k1, h, cmd_clutch)
            # at a localised zero crossing of the clutch slip: a step to it, the stick test
            # there, then the rest of the step in the mode that holds; else one step
            n_seg = 2 if tau >= 0.0 else 1  # (a NaN crossing time takes the plain step)
            for seg in range(n_seg):
                t_seg = ts if seg == 0 else ts + tau
                h_seg = h if n_seg == 1 else (tau if seg == 0 else h - tau)
                if h_seg > 0.0:
                    _rk4_step(t_seg, h_seg, x, dd, P, k1, k2, k3, k4, xt, chw, evw)
                    n_rhs += 3
                if n_seg == 2 and seg == 0:
                    if try_stick(ts + tau, x, dd, P, chw.shape[0]):
                        n_log = _log_event(log, n_log, ts + tau, FLAG_CLUTCH_LOCK, dd)
                    rhs(ts + tau, x, dd, P, k1, chw, evw)
                    n_rhs += 1
        n_rhs += n_sub
        for k in range(n):
            if not np.isfinite(x[k]):
                return STATUS_NONFINITE, j + 1, n_rec, n_log, k, n_rhs
        j += 1
    return STATUS_OK, n_steps, n_rec, n_log, -1, n_rhs


def sample(t, x, dd, P, nch):
    """Channel row (SI) at ``(t, x)`` with the discrete states ``dd`` (from
    :func:`awdcli.sim.model.rhs_eval`, the compiled right-hand side called from Python)."""
    return rhs_eval(t, x, dd, P, nch)[1]
