"""Discrete mode switches of the vehicle: driver phases, gear engagement, clutch stick/slip.

:func:`update_modes` is called between integration steps (fixed step) or at the end of every
solve_ivp segment (events and time break points).  It applies, in order:

1. the driver's shift sequence (:func:`awdcli.sim.driver.driver_update`);
2. the gear of the drivetrain mode follows the driver's gear; on a change the driveline
   speeds are projected onto the new mode's constraints conserving momentum
   (``q = M^-1 G^T J w``, the plastic-impact rule of a synchroniser);
3. the clutch switch conditions of eq. 4.82-4.83: a stuck clutch slips as soon as the torque
   it would have to transmit exceeds its static capacity (margin < 0); a slipping clutch
   sticks when its slip speed crosses zero (or is below ``SLIP_TOL``) and the stuck mode's
   margin is >= 0 (the speeds are then projected, which makes engine and gearbox input turn
   together);
4. the hump-mode switch of every visco-lock unit (:func:`awdcli.visco.unit.update_mode`,
   applied after an accepted step, as the unit's documentation asks);
5. the stop condition of the manoeuvre, through the load vehicle's programme
   (:func:`awdcli.sim.driver.load_update`): full slip ends the test, or starts a hold of the
   load that ends the test after ``hold_s``.

The fixed-step integrator locates the slip-speed zero crossing inside a step
(:func:`clutch_crossing`, :mod:`awdcli.sim.fixed_step`) and also checks the sign change over
a step; the variable-step integrator locates it as an event, so both switch at the same
physical condition.
"""

from __future__ import annotations

import numpy as np

from awdcli.drivetrain import kernel as dtk
from awdcli.drivetrain.modes import project_speeds
from awdcli.drivetrain.topology import N_SHAFTS
from awdcli.kernels import allocating_kernel, allocating_kernel_inline, kernel, kernel_inline
from awdcli.sim.driver import DD_GEAR, LOAD_DONE, LOAD_HOLD_STARTED, driver_update, load_update
from awdcli.sim.tables import table_hold
from awdcli.sim.channels import CH_CLUTCH_CMD, CH_LOAD_CAPACITY, CH_NTF_FRONT, CH_NTF_REAR, N_VEHICLE_CH
from awdcli.visco.unit import N_UNIT_STATE
from awdcli.visco.unit import update_mode as unit_update_mode
from awdcli.sim.model import (
    DD_CLUTCH_LOCKED,
    DD_DT_GEAR,
    DD_PREV_SLIP,
    DD_STOPPED,
    EV_CLUTCH,
    EV_STOP,
    IX_DT,
    N_EV,
    rhs,
)

#: Slip speed below which a slipping clutch is considered at its zero crossing [rad/s].
SLIP_TOL = 1e-6

FLAG_DRIVER = 1
FLAG_GEAR = 2
FLAG_CLUTCH_LOCK = 4
FLAG_CLUTCH_SLIP = 8
FLAG_STOP = 16
FLAG_UNIT = 32
FLAG_LOAD = 64


@kernel
def project_driveline(x, P, gear, locked):
    """Project the driveline speeds of ``x`` (in place) onto the constraints of a mode.

    The drivetrain's momentum-conserving projection
    (:func:`awdcli.drivetrain.modes.project_speeds`) applied to the drivetrain speed states.

    Parameters
    ----------
    x : ndarray
        Vehicle state; only the drivetrain speed states change.
    P : SimParams
    gear : int
        Gear of the mode (0 neutral).
    locked : bool
        Clutch stuck.
    """
    project_speeds(x[IX_DT:IX_DT + P.n_massive], gear, locked, P.net)


@kernel
def driver_gear(t, dd, P):
    """Gear the driver selects at time ``t`` [-]."""
    if P.drv.use_gear_table:
        return int(table_hold(t, P.drv.gear_t, P.drv.gear_v))
    return int(dd[DD_GEAR])


@allocating_kernel_inline
def stuck_margin(t, x, dd, P, nch):
    """Static capacity minus the torque a stuck clutch would transmit at ``(t, x)`` [N m]."""
    xs = x.copy()
    gear = int(dd[DD_DT_GEAR])
    project_driveline(xs, P, gear, True)
    d2 = dd.copy()
    d2[DD_CLUTCH_LOCKED] = 1.0
    dx = np.empty(x.shape[0])
    ch = np.empty(nch)
    ev = np.empty(N_EV)
    rhs(t, xs, d2, P, dx, ch, ev)
    return ev[EV_CLUTCH]


@kernel
def clutch_crossing(x, dd, P, dx, h, clutch_cmd):
    """Time within a step ``h`` [s] at which a slipping clutch's slip is predicted to cross zero.

    Linear prediction from the slip ``s = w_e - w_t`` and its rate from the step's first
    stage ``dx``; -1 when the clutch is stuck, open, in neutral, or the slip does not change
    sign within the step (or the gearbox input has no speed state).
    """
    if dd[DD_CLUTCH_LOCKED] > 0.5 or clutch_cmd <= 0.0 or int(dd[DD_DT_GEAR]) <= 0 or P.gbin_state < 0:
        return -1.0
    ie = IX_DT + P.engine_state
    ig = IX_DT + P.gbin_state
    s = x[ie] - x[ig]
    ds = dx[ie] - dx[ig]
    if s == 0.0:
        return 0.0
    if s * ds >= 0.0 or abs(s) > abs(ds) * h:
        return -1.0
    return -s / ds


@allocating_kernel_inline
def try_stick(t, x, dd, P, nch):
    """Stick a slipping clutch at ``(t, x)`` if the stuck mode's margin is >= 0 (eq. 4.82-4.83).

    On sticking the driveline speeds are projected onto the stuck constraint (in place) and
    True is returned.
    """
    if stuck_margin(t, x, dd, P, nch) >= 0.0:
        dd[DD_CLUTCH_LOCKED] = 1.0
        project_driveline(x, P, int(dd[DD_DT_GEAR]), True)
        dd[DD_PREV_SLIP] = 0.0
        return True
    return False


@kernel
def update_unit_modes(x, ch, visco, P):
    """Switch the visco-lock units' hump modes at state ``x`` with channel row ``ch``."""
    if visco is None:
        return False
    changed = False
    base = IX_DT + P.n_massive + N_SHAFTS
    for u in range(len(visco)):
        pos = P.net.unit_pos[u]
        dw = ch[N_VEHICLE_CH + dtk.CH_UNIT + dtk.N_UNIT_CH * pos + dtk.UNIT_CH_DW]
        off = base + P.units.state_off[u]
        xu = x[off:off + N_UNIT_STATE]
        if unit_update_mode(dw, xu, visco[u]):
            changed = True
    return changed


@allocating_kernel
def update_modes(t, x, dd, P, nch):
    """Apply the discrete transitions at ``(t, x)``; returns bit flags of what changed.

    ``x`` and ``dd`` are modified in place (projection of the driveline speeds on a gear or
    clutch change).  See the module docstring for the order of the checks.
    """
    dx = np.empty(x.shape[0])
    ch = np.empty(nch)
    ev = np.empty(N_EV)
    flags, _ = update_modes_into(t, x, dd, P, dx, ch, ev)
    return flags


@allocating_kernel_inline
def update_modes_into(t, x, dd, P, dx, ch, ev):
    """:func:`update_modes` with caller-provided ``rhs`` buffers ``dx``, ``ch``, ``ev``.

    Returns ``(flags, current)``: ``current`` is True when ``dx``, ``ch`` and ``ev`` hold the
    right-hand side at the returned ``(t, x, dd)`` (no transition changed the state after its
    last evaluation), so the caller can use them as the first stage of the next step.
    """
    flags = 0
    we = x[IX_DT + P.engine_state]
    if driver_update(t, dd, we, P.drv):
        flags |= FLAG_DRIVER
    g = driver_gear(t, dd, P)
    if g != int(dd[DD_DT_GEAR]):
        dd[DD_DT_GEAR] = float(g)
        project_driveline(x, P, g, dd[DD_CLUTCH_LOCKED] > 0.5)
        flags |= FLAG_GEAR
    rhs(t, x, dd, P, dx, ch, ev)
    current = True
    if dd[DD_CLUTCH_LOCKED] > 0.5:
        if ev[EV_CLUTCH] < 0.0:
            dd[DD_CLUTCH_LOCKED] = 0.0
            flags |= FLAG_CLUTCH_SLIP
            rhs(t, x, dd, P, dx, ch, ev)
            dd[DD_PREV_SLIP] = ev[EV_CLUTCH]
    else:
        s = ev[EV_CLUTCH]
        s0 = dd[DD_PREV_SLIP]
        cmd_clutch = ch[CH_CLUTCH_CMD]
        crossed = s * s0 <= 0.0 or abs(s) < SLIP_TOL
        dd[DD_PREV_SLIP] = s
        if crossed and cmd_clutch > 0.0 and int(dd[DD_DT_GEAR]) > 0:
            if try_stick(t, x, dd, P, ch.shape[0]):
                flags |= FLAG_CLUTCH_LOCK
                current = False
    # a unit's mode switch changes its torque; the plate clamp it may apply in place does
    # not (the unit kernel clamps the plate position itself, awdcli.visco.unit.unit_rhs)
    if update_unit_modes(x, ch, P.visco, P):
        flags |= FLAG_UNIT
        current = False
    if dd[DD_STOPPED] < 0.5:
        act = load_update(t, dd, ev[EV_STOP] <= 0.0, ch[CH_NTF_FRONT] + ch[CH_NTF_REAR], ch[CH_LOAD_CAPACITY],
                          P.drv)
        if act == LOAD_HOLD_STARTED:
            flags |= FLAG_LOAD
            current = False
        elif act == LOAD_DONE:
            dd[DD_STOPPED] = 1.0
            flags |= FLAG_STOP
            current = False
    return flags, current
