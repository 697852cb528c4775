"""Discrete modes of the driveline in compiled form: projection, clutch switch, unit modes.

For a compiled fixed-step integrator (the same logic as the Python methods of
:class:`awdcli.drivetrain.builder.Drivetrain`):

* :func:`project_speeds` puts the body speeds on the constraints of a mode, conserving the
  generalised momentum ``G^T J w`` (call it after every mode change);
* :func:`clutch_margin` is the stick -> slip event function (eq. 4.83): static capacity minus
  the torque a stuck clutch would transmit; :func:`slip_speed` the slip -> stick one;
* :func:`next_clutch_locked` applies both after a step;
* :func:`update_unit_modes` switches the visco-lock units' hump modes after a step.

Argument ``args`` is the tuple ``Drivetrain.kernel_args`` = (eng, clu, net, drv, units, visco).
"""

from __future__ import annotations

import numpy as np

from awdcli.drivetrain.kernel import (CH_CLUTCH_MARGIN, CH_UNIT, N_CHANNELS, N_UNIT_CH, UNIT_CH_DW, derivs,
                                      projection_scratch)
from awdcli.drivetrain.topology import N_ENGINE, N_GB_IN, N_SHAFTS
from awdcli.kernels import allocating_kernel, kernel
from awdcli.visco.unit import N_UNIT_STATE, update_mode


@kernel
def _node_index(net, node):
    for k in range(net.massive_nodes.shape[0]):
        if net.massive_nodes[k] == node:
            return k
    return -1


@kernel
def project_speeds(x, gear, clutch_locked, net):
    """Project the massive body speeds of x (in place) onto a mode's constraints.

    q = M^-1 G_m^T J w, w <- G_m q (momentum-conserving plastic impact).
    """
    mode = 2 * gear + (1 if clutch_locked else 0)
    nm = net.nqm[mode]
    nM = net.massive_nodes.shape[0]
    p, q = projection_scratch(net)
    for i in range(nm):
        acc = 0.0
        for k in range(nM):
            n = net.massive_nodes[k]
            acc += net.G[mode, n, i] * net.inertia[n] * x[k]
        p[i] = acc
    for i in range(nm):
        acc = 0.0
        for j in range(nm):
            acc += net.Minv[mode, i, j] * p[j]
        q[i] = acc
    for k in range(nM):
        n = net.massive_nodes[k]
        acc = 0.0
        for i in range(nm):
            acc += net.G[mode, n, i] * q[i]
        x[k] = acc


@kernel
def slip_speed(x, net):
    """Engine minus gearbox input speed [rad/s] (slip -> stick event when it crosses zero)."""
    return x[_node_index(net, N_ENGINE)] - x[_node_index(net, N_GB_IN)]


@allocating_kernel
def clutch_margin(x, throttle, clutch_cmd, gear, brake_Nm, tyre_Nm, eng, clu, net, drv, units, visco):
    """Static capacity minus |torque of the stuck clutch| [N m] at state x (eq. 4.83)."""
    xs = x.copy()
    project_speeds(xs, gear, True, net)
    dx = np.zeros(x.shape[0])
    ch = np.zeros(N_CHANNELS)
    derivs(xs, throttle, clutch_cmd, gear, True, brake_Nm, tyre_Nm, eng, clu, net, drv, units, visco, dx, ch)
    return ch[CH_CLUTCH_MARGIN]


@kernel
def next_clutch_locked(x_prev, x, locked, throttle, clutch_cmd, gear, brake_Nm, tyre_Nm,
                       eng, clu, net, drv, units, visco):
    """Clutch mode after a step from x_prev to x.

    Stuck stays stuck while the margin is >= 0; slipping sticks when the slip speed has crossed
    (or reached) zero, the clutch is engaged and the stuck mode's margin is >= 0.
    """
    if locked:
        return clutch_margin(x, throttle, clutch_cmd, gear, brake_Nm, tyre_Nm,
                             eng, clu, net, drv, units, visco) >= 0.0
    s0 = slip_speed(x_prev, net)
    s1 = slip_speed(x, net)
    if s0 * s1 <= 0.0 and clutch_cmd > 0.0:
        return clutch_margin(x, throttle, clutch_cmd, gear, brake_Nm, tyre_Nm,
                             eng, clu, net, drv, units, visco) >= 0.0
    return False


@kernel
def update_unit_modes(x, ch, net, units, visco):
    """Switch the hump mode of each visco-lock unit after an accepted step (in place).

    ``ch`` holds the kernel channels at x (each unit's speed difference). Returns True when a
    mode changed. Without visco-lock units nothing changes.
    """
    changed = False
    if visco is None:
        return changed
    else:
        base = net.massive_nodes.shape[0] + N_SHAFTS
        for u in range(net.unit_a.shape[0]):
            dw = ch[CH_UNIT + N_UNIT_CH * net.unit_pos[u] + UNIT_CH_DW]
            off = base + units.state_off[u]
            if update_mode(dw, x[off:off + N_UNIT_STATE], visco[u]):
                changed = True
        return changed


__all__ = ["project_speeds", "slip_speed", "clutch_margin", "next_clutch_locked", "update_unit_modes"]
