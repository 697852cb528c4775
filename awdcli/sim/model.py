"""The assembled vehicle: state layout, parameters and the compiled right-hand side.

The 14-DOF vehicle of thesis chapter 4 is assembled from the physics packages:

* chassis (sprung body 6 DOF + four unsprung vertical DOF, :mod:`awdcli.vehicle.chassis`),
* tyre-soil contact per wheel, position driven (:func:`awdcli.terra.contact.wheel_position`;
  inside the fixed-step integrator warm-started from the wheel's previous solution,
  :func:`awdcli.terra.contact.wheel_position_warm`),
* the torsional driveline network incl. the four wheel-spin DOF (:mod:`awdcli.drivetrain`),
* the driver (:mod:`awdcli.sim.driver`).

State vector ``x`` (offsets are module constants)::

    [0:20)          chassis state (awdcli.vehicle.chassis layout)
    IX_TRAVEL       distance travelled by the CG [m]
    IX_DRIVER..+4   driver states (PID integral [m], filtered speed [m/s], load capacity [N],
                    filtered vehicle speed of the load controller [m/s])
    IX_DT..         drivetrain state (wheel and driveline speeds, shaft twists, unit states)

Discrete state ``dd`` (float64): the driver's discrete states (``awdcli.sim.driver``,
indices ``0..N_DRIVER_DISC-1``) followed by ``DD_CLUTCH_LOCKED`` (clutch stuck, 0/1),
``DD_DT_GEAR`` (the gear of the drivetrain mode), ``DD_PREV_SLIP`` (clutch slip speed at the
previous step [rad/s], for the fixed-step stick detection), ``DD_STOPPED`` and
``DD_SKIP_AUDIT`` (not a state of the model: 1 while the caller will not record the channel
row, the intermediate stages of the fixed-step integrator, which then leaves the energy-audit
powers out of it as NaN; 0, the default, fills them), ``DD_SPIN_EST``, ``DD_SPIN_STIFF..+4``
and ``DD_SPIN_H``
(not states either: while ``DD_SPIN_EST`` is positive, each wheel whose ``g(v) / J`` of
:func:`awdcli.sim.fixed_step.substeps` exceeds it gets its spin stiffness ``S = d(M_drive)/d
omega`` [N m s/rad], the slope of the soil's resisting torque for the wheel's present load,
sinkage and rut, in ``DD_SPIN_STIFF + i`` (0 for the other wheels), by forward differences
of its tyre model: the largest slope at its own speed, at the end of the step of
``DD_SPIN_H`` [s] that its spin derivative predicts, and at free rolling ``v_x / r_d`` where
that path crosses it (the slip curve is steepest near free rolling), so that a wheel that a
step carries from high slip towards free rolling is not under-rated.  The fixed-step
integrator's sub-steps at low speed are sized from it).

Couplings assembled here (the physics stays in its packages):

* hub penetration for the tyre model ``h = R - z_w`` (the hub height above the undisturbed
  surface, road plane at ``z = 0``) and its rate ``-dz_w``; hub velocities in wheel axes from
  the chassis (eq. 4.56-4.59); tyre forces back to the chassis in wheel axes, the soil torque
  ``-M_drive`` on each wheel to the driveline (eq. 4.28);
* multi-pass: the rut (depth, pre-compaction pressure, passes) left by each front wheel is
  the soil state of the rear wheel on the same side (equal tracks: they track in a straight
  line).  It takes effect once the CG has travelled a wheelbase, blended in over
  ``MULTIPASS_RAMP_M`` as the rear tyre rolls into the rut (at rest the rear wheel stands on
  virgin soil);
* towing force at the hitch: horizontal in the road plane, pulling backwards along the
  vehicle's heading, applied at the hitch point: a force and its moment about the CG passed
  to :func:`awdcli.vehicle.chassis.chassis_derivatives_loaded` as external loads on the body;
* brakes: the brake command times the axle's maximum brake torque, half per wheel;
* axle torque reactions (``axle_reaction``, vehicle field
  ``suspension.axle_torque_reaction``, on by default): the tyre force acts at the hub
  (eq. 4.42-4.45) and the torque ``T_i`` that the axle exerts on wheel ``i`` (drive shaft,
  brake, a unit at the wheel) is reacted on the body through the live axle's housing,
  ``-T_i`` about the wheel's spin axis.  ``T_i = J_i dw_i/dt - T_soil,i`` from the wheel's
  spin balance, so driven, braked and free wheels are treated alike; for a wheel at steady
  spin the couple is ``F_x r``, which moves the tyre force's pitch moment from the hub to the
  ground and gives the longitudinal load transfer ``(m a h + F_tow h_hitch) / L``.  Off, the
  thesis's loads (no couple) remain.

Low-speed slip: the tyre model's slip (eq. 3.37) has a floor ``v_eps`` on its denominators
and fades the horizontal forces by ``v^2 / (v^2 + v_eps^2)``
(:mod:`awdcli.terra.contact`, ``TerraOptions.v_eps`` = 0.05 m/s): finite and continuous at
rest, and at walking speed (1.4 m/s) the forces differ from the unregularised ones by less
than 0.2 %.

Test contact (``contact == CONTACT_FRICTIONLESS``): the tyre model is replaced by a
frictionless linear spring ``F_z = k max(h, 0)`` with no horizontal force and no torque, used
to check energy conservation of the assembled vehicle.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from awdcli.drivetrain import kernel as dtk
from awdcli.drivetrain.topology import N_WHEEL
from awdcli.kernels import allocating_kernel, kernel, kernel_inline
from awdcli.sim.driver import (
    CMD_BRAKE,
    CMD_CLUTCH,
    CMD_LOAD_CAPACITY,
    CMD_STEER,
    CMD_TARGET_SPEED,
    CMD_THROTTLE,
    CMD_TOW,
    N_CMD,
    N_DRIVER_DISC,
    N_DRIVER_STATE,
    driver_commands,
    driver_event,
)
from awdcli.sim import channels as C
from awdcli.terra import columns as T
from awdcli.terra.contact import wheel_position, wheel_position_warm
from awdcli.terra.params import N_WARM
from awdcli.vehicle.body import aero_drag, rotation_matrix
from awdcli.vehicle.chassis import (
    IX_DZW,
    IX_VEL,
    IX_ZW,
    N_CHASSIS_AUX,
    N_CHASSIS_STATE,
    chassis_derivatives_loaded,
    chassis_energy,
    chassis_hub_kinematics,
)
from awdcli.vehicle.suspension import corner_points, table_lookup
from awdcli.vehicle.steering import road_wheel_angles

IX_TRAVEL = N_CHASSIS_STATE
IX_DRIVER = IX_TRAVEL + 1
IX_DT = IX_DRIVER + N_DRIVER_STATE

DD_CLUTCH_LOCKED = N_DRIVER_DISC
DD_DT_GEAR = N_DRIVER_DISC + 1
DD_PREV_SLIP = N_DRIVER_DISC + 2
DD_STOPPED = N_DRIVER_DISC + 3
DD_SKIP_AUDIT = N_DRIVER_DISC + 4
DD_SPIN_EST = N_DRIVER_DISC + 5
DD_SPIN_STIFF = N_DRIVER_DISC + 6  # 4 wheels
DD_SPIN_H = N_DRIVER_DISC + 10
N_DD = N_DRIVER_DISC + 11

#: Forward-difference step of the spin stiffness, relative to max(|omega|, 1 rad/s) [-].
SPIN_FD_REL = 1e-5
#: Spin speeds closer than this, relative to max(|v_x / r_d|, 1 rad/s), share one slope [-].
SPIN_FREE_BAND = 0.01

CONTACT_TERRA = 0
CONTACT_FRICTIONLESS = 1

STOP_NONE = 0
STOP_SLIP = 1
#: Scale of the forward speed [m/s] in the stop event (the event also fires at standstill).
STOP_SPEED_SCALE = 1.0

# event values filled by the right-hand side
EV_UPSHIFT = 0  # engine speed - up-shift speed [rad/s] (drive phase) else -1
EV_CLUTCH = 1  # slipping: clutch slip speed [rad/s]; stuck: static margin [N m]
EV_STOP = 2  # stop condition: min(stop slip - mean driven slip [-], (forward speed - crawl) / 1 m/s) (> 0 while running)
N_EV = 3

MULTIPASS_RAMP_M = 0.5

# the right-hand side's own scratch arrays, views of one block allocated per call: thirteen
# per-wheel vectors of 4 (omega, steer, vx, vy, Fx, Fy, Mz, Fz, Fsoil, tyre_Nm, brake_Nm, axle_Nm, zero
# reactions), the hub positions (4, 3), the tyre rows (4, N_OUT), the driver's commands and
# state derivatives, the chassis derivatives and auxiliaries, the towing force and moment,
# the rotation matrix for the towing force, the spin-stiffness difference's warm-start row and
# tyre row, then the drivetrain derivatives (P.n_dt)
_W_VEC = 0
N_W_VEC = 13
_W_POS = _W_VEC + N_W_VEC * 4
_W_TYRE = _W_POS + 12
_W_CMD = _W_TYRE + 4 * T.N_OUT
_W_DXD = _W_CMD + N_CMD
_W_DXC = _W_DXD + N_DRIVER_STATE
_W_AUX = _W_DXC + N_CHASSIS_STATE
_W_TOW = _W_AUX + N_CHASSIS_AUX
_W_ROT = _W_TOW + 6
_W_SPIN_IN = _W_ROT + 9
_W_SPIN = _W_SPIN_IN + 20
_W_AUDIT = _W_SPIN + N_WARM + T.N_OUT
_W_DT = _W_AUDIT + 8


class SimParams(NamedTuple):
    """Everything the compiled right-hand side needs (SI).

    Attributes
    ----------
    veh : awdcli.vehicle.params.VehicleParams
    soil : awdcli.terra.params.SoilParams
    tyre_f, tyre_r : awdcli.terra.params.TyreParams, front and rear tyres
    topt : awdcli.terra.params.TerraOptions
    eng, clu, net, dtp, units, visco : drivetrain parameter tuples
        (awdcli.drivetrain.kernel.derivs; ``visco`` None without visco-lock units)
    drv : awdcli.sim.driver.DriverParams
    n_dt : number of drivetrain states
    wheel_state : (4,) int, drivetrain state index of each wheel's speed
    engine_state, gbin_state : int, drivetrain state index of engine and gearbox input speed
        (-1 when the gearbox input is not a massive body)
    n_massive : int, number of drivetrain speed states
    brake_max_Nm : (4,) maximum brake torque per wheel [N m]
    driven : (4,) 1.0 for driven wheels (speed measurement and stop condition)
    grade, camber : road angles [rad]
    hitch : (3,) hitch point relative to the sprung CG, body axes [m]
    axle_reaction : bool, the axle torques on the wheels are reacted on the body (module doc)
    contact : CONTACT_TERRA or CONTACT_FRICTIONLESS
    contact_k : (4,) spring rate of the frictionless test contact [N/m]
    multipass_on : bool, rear wheels run in the front wheels' ruts
    stop_mode, stop_slip, stop_after : stop condition (STOP_SLIP after ``stop_after`` [s])
    """

    veh: Any
    soil: Any
    tyre_f: Any
    tyre_r: Any
    topt: Any
    eng: Any
    clu: Any
    net: Any
    dtp: Any
    units: Any
    visco: Any
    drv: Any
    n_dt: int
    wheel_state: np.ndarray
    engine_state: int
    gbin_state: int
    n_massive: int
    brake_max_Nm: np.ndarray
    driven: np.ndarray
    grade: float
    camber: float
    hitch: np.ndarray
    axle_reaction: bool
    contact: int
    contact_k: np.ndarray
    multipass_on: bool
    stop_mode: int
    stop_slip: float
    stop_after: float
    wk: np.ndarray


@kernel
def _zero_row(out):
    for k in range(T.N_OUT):
        out[k] = 0.0


@kernel
def _skip_audit_channels(ch):
    """The energy-audit powers and the chassis energy of a row that is not recorded: NaN."""
    for k in range(C.CH_P_CONTACT, C.CH_E_CHASSIS + 1):
        ch[k] = np.nan


@kernel
def _audit_channels(xc, vx, vy, omega, steer, Fx, Fy, Fz, Mz, tyre_Nm, reaction_Nm,
                    tyre_out, fb, P, locked, chdt, ch):
    """Fill the energy-audit channels (:mod:`awdcli.sim.channels`).

    Powers [W]: of the tyre forces on the chassis (hub velocities in wheel axes, the vertical
    force on the unsprung mass, the aligning moment about the road normal), delivered by the
    wheels' spin to the soil ``-sum T_soil w``, of the rolling resistance ``sum R |v_x|``,
    absorbed by drag and towing force, dissipated by the dampers, of the axle torque
    reactions on the body, the clutch slip heat; the chassis energy [J]
    (:func:`awdcli.vehicle.chassis.chassis_energy`).
    """
    veh = P.veh
    p, q, r = xc[9], xc[10], xc[11]
    R = P.wk[_W_ROT:_W_ROT + 9].reshape((3, 3))
    rotation_matrix(xc[3], xc[4], xc[5], R)
    wn = R[2, 0] * p + R[2, 1] * q + R[2, 2] * r
    pc = 0.0
    ps = 0.0
    prr = 0.0
    prc = 0.0
    for i in range(4):
        pc += Fx[i] * vx[i] + Fy[i] * vy[i] + Fz[i] * xc[IX_DZW + i] + Mz[i] * wn
        ps -= tyre_Nm[i] * omega[i]
        prr += tyre_out[i, T.RR_TOTAL] * abs(vx[i])
        prc += reaction_Nm[i] * (np.sin(steer[i]) * p - np.cos(steer[i]) * q)
    # dampers: the suspension force less its spring part, times the compression rate
    Z = P.wk[_W_AUDIT:_W_AUDIT + 4]
    dZ = P.wk[_W_AUDIT + 4:_W_AUDIT + 8]
    corner_points(xc[2], R, xc[6:12], veh, Z, dZ)
    pd = 0.0
    for i in range(4):
        s = xc[IX_ZW + i] - Z[i]
        ds = xc[IX_DZW + i] - dZ[i]
        if i < 2:
            fd = table_lookup(ds, veh.damper_front_v_mps, veh.damper_front_F_N)
        else:
            fd = table_lookup(ds, veh.damper_rear_v_mps, veh.damper_rear_F_N)
        pd += fd * ds
    u = xc[IX_VEL]
    h = P.hitch
    vhx = xc[6] + q * h[2] - r * h[1]
    vhy = xc[7] + r * h[0] - p * h[2]
    vhz = xc[8] + p * h[1] - q * h[0]
    ch[C.CH_P_CONTACT] = pc
    ch[C.CH_P_SOIL] = ps
    ch[C.CH_P_RR] = prr
    ch[C.CH_P_AERO] = -aero_drag(u, veh.air_density_kgpm3, veh.drag_coefficient, veh.frontal_area_m2) * u
    ch[C.CH_P_TOW] = -(fb[0] * vhx + fb[1] * vhy + fb[2] * vhz)
    ch[C.CH_P_DAMPER] = pd
    ch[C.CH_P_REACTION] = prc
    ch[C.CH_P_CLUTCH] = 0.0 if locked else chdt[dtk.CH_CLUTCH_TORQUE] * chdt[dtk.CH_CLUTCH_SLIP]
    ch[C.CH_E_CHASSIS] = chassis_energy(xc, veh, P.grade, P.camber)


@kernel_inline
def spin_rate(u, omega, tyre, v_eps):
    """``g(v) / J`` [s/(kg m^3)] of a wheel turning at ``omega`` [rad/s] on a vehicle at ``u``
    [m/s]: ``g(v) = v / (v^2 + v_eps^2)`` with ``v`` the larger of the vehicle and tread speeds,
    ``J`` the wheel's spin inertia; its spin eigenvalue is about ``K g(v) / J`` for a slip
    stiffness ``K = (dF_x/di) r^2`` (:mod:`awdcli.sim.fixed_step`)."""
    v = max(abs(u), abs(omega) * tyre.rolling_radius)
    return v / (v * v + v_eps * v_eps) / tyre.inertia


@kernel
def _spin_slope(spin_in, vx, vy, w, m_w, soil, tyre, topt, warm, wk):
    """Slope ``d(M_drive)/d omega`` [N m s/rad] of one wheel's soil torque at spin speed ``w``
    [rad/s] by a forward difference of its tyre model (``spin_in`` the wheel's contact inputs
    of :func:`rhs`; ``m_w`` the torque at ``w`` [N m], NaN when not known), from copies of its
    warm-start row ``warm`` so that the row itself is kept."""
    wcopy = wk[_W_SPIN:_W_SPIN + N_WARM]
    row2 = wk[_W_SPIN + N_WARM:_W_AUDIT]
    pen, pen_rate, rd, rp, rn = spin_in[0], spin_in[1], spin_in[2], spin_in[3], spin_in[4]
    if not np.isfinite(m_w):
        for k in range(N_WARM):
            wcopy[k] = warm[k]
        wheel_position_warm(pen, pen_rate, vx, vy, w, rd, rp, rn, soil, tyre, topt, wcopy, row2)
        m_w = row2[T.DRIVE_TORQUE]
    d = SPIN_FD_REL * max(abs(w), 1.0)
    for k in range(N_WARM):
        wcopy[k] = warm[k]
    wheel_position_warm(pen, pen_rate, vx, vy, w + d, rd, rp, rn, soil, tyre, topt, wcopy, row2)
    return (row2[T.DRIVE_TORQUE] - m_w) / d


@kernel
def _spin_stiffness(u, vx, vy, omega, tyre_out, spin_in, dxdt, spin_est, dd, P, wk):
    """``dd[DD_SPIN_STIFF + i]``: the spin stiffness [N m s/rad] of each wheel whose ``g(v) / J``
    exceeds ``spin_est`` (module docstring), 0 for the others."""
    h = dd[DD_SPIN_H]
    for i in range(4):
        dd[DD_SPIN_STIFF + i] = 0.0
        tyre = P.tyre_f if i < 2 else P.tyre_r
        if not (spin_rate(u, omega[i], tyre, P.topt.v_eps) > spin_est):
            continue
        w = omega[i]
        stiff = _spin_slope(spin_in[i], vx[i], vy[i], w, tyre_out[i, T.DRIVE_TORQUE], P.soil, tyre, P.topt,
                            P.topt.warm[i], wk)
        # the first stage's prediction of the step's end, and free rolling where the slip curve
        # is steepest: the slope at the far end of the path and at free rolling on it as well
        w1 = w + h * dxdt[P.wheel_state[i]]
        w0 = vx[i] / tyre.rolling_radius
        band = SPIN_FREE_BAND * max(abs(w0), 1.0)
        if abs(w1 - w) > band:
            stiff = max(stiff, _spin_slope(spin_in[i], vx[i], vy[i], w1, np.nan, P.soil, tyre, P.topt,
                                           P.topt.warm[i], wk))
        if min(w, w1) < w0 < max(w, w1) and abs(w0 - w) > band and abs(w0 - w1) > band:
            stiff = max(stiff, _spin_slope(spin_in[i], vx[i], vy[i], w0, np.nan, P.soil, tyre, P.topt,
                                           P.topt.warm[i], wk))
        dd[DD_SPIN_STIFF + i] = stiff


@kernel
def rhs(t, x, dd, P, dx, ch, ev):
    """Time derivative of the vehicle state, output channels and event values.

    Parameters
    ----------
    t : float
        Time [s].
    x : ndarray
        State (module docstring).
    dd : ndarray (N_DD,)
        Discrete states.
    P : SimParams
    dx : ndarray
        Filled with the derivative.
    ch : ndarray (N_VEHICLE_CH + drivetrain channels,)
        Filled with the channel row (SI, :mod:`awdcli.sim.channels`).
    ev : ndarray (N_EV,)
        Filled with the event values.
    """
    veh = P.veh
    xc = x[0:N_CHASSIS_STATE]
    xdt = x[IX_DT:IX_DT + P.n_dt]
    wk = P.wk
    vec = wk[_W_VEC:_W_POS].reshape((N_W_VEC, 4))
    omega, steer, vx, vy = vec[0], vec[1], vec[2], vec[3]
    Fx, Fy, Mz, Fz = vec[4], vec[5], vec[6], vec[7]
    Fsoil, tyre_Nm, brake_Nm, axle_Nm, zero4 = vec[8], vec[9], vec[10], vec[11], vec[12]
    Fsoil[:] = 0.0
    zero4[:] = 0.0
    pos = wk[_W_POS:_W_POS + 12].reshape((4, 3))
    tyre_out = wk[_W_TYRE:_W_TYRE + 4 * T.N_OUT].reshape((4, T.N_OUT))
    cmd = wk[_W_CMD:_W_CMD + N_CMD]
    dxd = wk[_W_DXD:_W_DXD + N_DRIVER_STATE]
    dxc = wk[_W_DXC:_W_DXC + N_CHASSIS_STATE]
    aux = wk[_W_AUX:_W_AUX + N_CHASSIS_AUX]
    fb = wk[_W_TOW:_W_TOW + 3]
    mb = wk[_W_TOW + 3:_W_TOW + 6]
    wk[_W_TOW:_W_TOW + 6] = 0.0
    dxdt = wk[_W_DT:_W_DT + P.n_dt]
    # ---- driver
    for i in range(4):
        omega[i] = xdt[P.wheel_state[i]]
    nd = 0.0
    vw = 0.0
    for i in range(4):
        if P.driven[i] > 0.0:
            r_d = P.tyre_f.rolling_radius if i < 2 else P.tyre_r.rolling_radius
            vw += omega[i] * r_d
            nd += 1.0
    if nd > 0.0:
        vw /= nd
    u = xc[IX_VEL]
    driver_commands(t, x[IX_DRIVER:IX_DRIVER + N_DRIVER_STATE], dd, u, vw, xdt[P.engine_state], P.drv, cmd, dxd)
    # ---- steering (eq. 4.66-4.77)
    road_wheel_angles(cmd[CMD_STEER], veh.track_front_m, veh.wheelbase_m, veh.ackermann_proportion, steer)
    # ---- hub kinematics (eq. 4.56-4.61)
    chassis_hub_kinematics(xc, steer, veh, vx, vy, pos)
    # ---- tyre-soil contact per wheel, front first (their ruts feed the rear wheels)
    spin_est = dd[DD_SPIN_EST]
    spin_in = wk[_W_SPIN_IN:_W_SPIN].reshape((4, 5))
    blend = 0.0
    if P.multipass_on:
        s = x[IX_TRAVEL] - (veh.wheelbase_m - 0.5 * MULTIPASS_RAMP_M)
        blend = min(max(s / MULTIPASS_RAMP_M, 0.0), 1.0)
    for i in range(4):
        tyre = P.tyre_f if i < 2 else P.tyre_r
        pen = tyre.radius - xc[IX_ZW + i]
        pen_rate = -xc[IX_DZW + i]
        row = tyre_out[i]
        if P.contact == CONTACT_FRICTIONLESS:
            _zero_row(row)
            if pen > 0.0:
                row[T.FZ] = P.contact_k[i] * pen
                row[T.FZ_STATIC] = row[T.FZ]
                row[T.DEFLECTION] = pen
                row[T.MODE] = T.MODE_RIGID
            continue
        rd = 0.0
        rp = 0.0
        rn = 0.0
        if i >= 2 and blend > 0.0:
            f = tyre_out[i - 2]
            rd = blend * f[T.RUT_DEPTH_OUT]
            rp = blend * f[T.RUT_PRESSURE_OUT]
            rn = f[T.RUT_PASSES_OUT]
        if P.topt.warm.shape[0] > i:
            # this wheel's warm-start row (in use while the fixed-step integrator runs)
            wheel_position_warm(pen, pen_rate, vx[i], vy[i], omega[i], rd, rp, rn, P.soil, tyre,
                                P.topt, P.topt.warm[i], row)
            if spin_est > 0.0:
                # the contact's inputs, for the spin stiffness below
                spin_in[i, 0] = pen
                spin_in[i, 1] = pen_rate
                spin_in[i, 2] = rd
                spin_in[i, 3] = rp
                spin_in[i, 4] = rn
        else:
            wheel_position(pen, pen_rate, vx[i], vy[i], omega[i], rd, rp, rn, P.soil, tyre, P.topt, row)
    for i in range(4):
        Fx[i] = tyre_out[i, T.FX]
        Fy[i] = tyre_out[i, T.FY]
        Mz[i] = tyre_out[i, T.MZ]
        Fz[i] = tyre_out[i, T.FZ]
        tyre_Nm[i] = -tyre_out[i, T.DRIVE_TORQUE]
        brake_Nm[i] = cmd[CMD_BRAKE] * P.brake_max_Nm[i]
    # ---- drivetrain (eq. 4.28, 4.78-4.92)
    gear = int(dd[DD_DT_GEAR])
    locked = dd[DD_CLUTCH_LOCKED] > 0.5
    chdt = ch[C.N_VEHICLE_CH:]
    dtk.derivs(xdt, cmd[CMD_THROTTLE], cmd[CMD_CLUTCH], gear, locked, brake_Nm, tyre_Nm,
               P.eng, P.clu, P.net, P.dtp, P.units, P.visco, dxdt, chdt)
    # ---- axle torque reactions: the torque of the axle on wheel i (drive shaft, brake and any
    # unit on the wheel) from the wheel's spin balance J dw/dt = T_axle + T_soil (eq. 4.28)
    for i in range(4):
        axle_Nm[i] = P.net.inertia[N_WHEEL[i]] * dxdt[P.wheel_state[i]] - tyre_Nm[i]
    reaction_Nm = axle_Nm if P.axle_reaction else zero4
    if spin_est > 0.0:
        if P.contact != CONTACT_FRICTIONLESS and P.topt.warm.shape[0] >= 4:
            _spin_stiffness(xc[IX_VEL], vx, vy, omega, tyre_out, spin_in, dxdt, spin_est, dd, P, wk)
        else:  # no soil torque (the test contact), or no warm-start rows to copy
            for i in range(4):
                dd[DD_SPIN_STIFF + i] = 0.0
    # ---- chassis (eq. 4.1-4.27, 4.29-4.55, 4.60-4.65)
    # towing force at the hitch: horizontal, backwards along the heading, applied to the body
    # as an external force and its moment about the CG, so the whole vehicle mass that the
    # chassis equations accelerate (the axles move with the body) takes it
    tow = cmd[CMD_TOW]
    if tow != 0.0:
        R = wk[_W_ROT:_W_ROT + 9].reshape((3, 3))
        rotation_matrix(xc[3], xc[4], xc[5], R)
        psi = xc[5]
        frx = -tow * np.cos(psi)
        fry = -tow * np.sin(psi)
        for k in range(3):
            fb[k] = R[0, k] * frx + R[1, k] * fry
        h = P.hitch
        mb[0] = h[1] * fb[2] - h[2] * fb[1]
        mb[1] = h[2] * fb[0] - h[0] * fb[2]
        mb[2] = h[0] * fb[1] - h[1] * fb[0]
    chassis_derivatives_loaded(xc, steer, Fx, Fy, Mz, Fz, Fsoil, reaction_Nm, fb, mb,
                               P.grade, P.camber, veh, dxc, aux)
    # ---- assemble the derivative
    for k in range(N_CHASSIS_STATE):
        dx[k] = dxc[k]
    dx[IX_TRAVEL] = np.sqrt(xc[6] * xc[6] + xc[7] * xc[7])
    for k in range(N_DRIVER_STATE):
        dx[IX_DRIVER + k] = dxd[k]
    for k in range(P.n_dt):
        dx[IX_DT + k] = dxdt[k]
    # ---- channels (SI)
    p_, q_, r_ = xc[9], xc[10], xc[11]
    uu, vv, ww = xc[6], xc[7], xc[8]
    ch[C.CH_X] = xc[0]
    ch[C.CH_Y] = xc[1]
    ch[C.CH_Z] = xc[2]
    ch[C.CH_ROLL] = xc[3]
    ch[C.CH_PITCH] = xc[4]
    ch[C.CH_YAW] = xc[5]
    ch[C.CH_VX] = uu
    ch[C.CH_VY] = vv
    ch[C.CH_VZ] = ww
    ch[C.CH_P] = p_
    ch[C.CH_Q] = q_
    ch[C.CH_R] = r_
    # CG acceleration in body axes: dv/dt + w x v
    ch[C.CH_AX] = dxc[6] + q_ * ww - r_ * vv
    ch[C.CH_AY] = dxc[7] + r_ * uu - p_ * ww
    ch[C.CH_AZ] = dxc[8] + p_ * vv - q_ * uu
    ch[C.CH_SPEED] = np.sqrt(uu * uu + vv * vv)
    ch[C.CH_STEER] = 0.5 * (steer[0] + steer[1])
    ch[C.CH_ENGINE_SPEED] = chdt[dtk.CH_ENGINE_SPEED_RPM] * np.pi / 30.0
    ch[C.CH_ENGINE_TORQUE] = chdt[dtk.CH_ENGINE_TORQUE]
    ch[C.CH_THROTTLE] = cmd[CMD_THROTTLE]
    ch[C.CH_BRAKE] = cmd[CMD_BRAKE]
    ch[C.CH_GEAR] = gear
    ch[C.CH_CLUTCH_LOCKED] = 1.0 if locked else 0.0
    ch[C.CH_TOW] = tow
    ch[C.CH_LOAD_CAPACITY] = cmd[CMD_LOAD_CAPACITY]
    ch[C.CH_NTF_FRONT] = Fx[0] + Fx[1]
    ch[C.CH_NTF_REAR] = Fx[2] + Fx[3]
    ch[C.CH_INPUT_POWER] = chdt[dtk.CH_INPUT_POWER]
    ch[C.CH_TARGET_SPEED] = cmd[CMD_TARGET_SPEED]
    ch[C.CH_CLUTCH_CMD] = cmd[CMD_CLUTCH]
    for i in range(4):
        b = C.CH_WHEEL0 + C.N_W * i
        row = tyre_out[i]
        ch[b + C.CH_W_STEER] = steer[i]
        ch[b + C.CH_W_FX] = Fx[i]
        ch[b + C.CH_W_FY] = Fy[i]
        ch[b + C.CH_W_FZ] = Fz[i]
        ch[b + C.CH_W_MZ] = Mz[i]
        ch[b + C.CH_W_SLIP] = row[T.SLIP]
        ch[b + C.CH_W_SLIP_ANGLE] = row[T.SLIP_ANGLE]
        ch[b + C.CH_W_SINKAGE] = row[T.SINKAGE]
        ch[b + C.CH_W_OMEGA] = omega[i]
        ch[b + C.CH_W_DRIVE_TORQUE] = chdt[dtk.CH_DRIVE_TORQUE + i]
        ch[b + C.CH_W_RR] = row[T.RR_TOTAL]
        ch[b + C.CH_W_CONTACT_LENGTH] = row[T.CONTACT_LENGTH]
        ch[b + C.CH_W_RUT_DEPTH] = row[T.RUT_DEPTH_OUT]
    # ---- energy audit channels (awdcli.sim.energy), for a row that may be recorded
    for i in range(4):
        ch[C.CH_AXLE_TORQUE0 + i] = axle_Nm[i]
        ch[C.CH_HUB_HEIGHT0 + i] = xc[IX_ZW + i]
    ch[C.CH_GRADE] = 100.0 * np.tan(P.grade)
    if dd[DD_SKIP_AUDIT] > 0.5:
        _skip_audit_channels(ch)
    else:
        _audit_channels(xc, vx, vy, omega, steer, Fx, Fy, Fz, Mz, tyre_Nm, reaction_Nm,
                        tyre_out, fb, P, locked, chdt, ch)
    # ---- event values
    we = xdt[P.engine_state]
    ev[EV_UPSHIFT] = driver_event(t, dd, we, P.drv)
    if locked:
        ev[EV_CLUTCH] = chdt[dtk.CH_CLUTCH_MARGIN]
    else:
        ev[EV_CLUTCH] = chdt[dtk.CH_CLUTCH_SLIP]
    ev[EV_STOP] = 1.0
    if P.stop_mode == STOP_SLIP and t >= P.stop_after:
        sl = 0.0
        for i in range(4):
            if P.driven[i] > 0.0:
                sl += tyre_out[i, T.SLIP]
        if nd > 0.0:
            ev[EV_STOP] = P.stop_slip - sl / nd
        # the towing force has pulled the vehicle to a standstill, or a load vehicle has
        # pulled it down to its crawl (one axle spinning at full slip while the other rolls
        # keeps the mean below stop_slip): full slip is reached too
        crawl = P.drv.crawl_speed_mps if P.drv.load_vehicle else 0.0
        ev[EV_STOP] = min(ev[EV_STOP], (uu - crawl) / STOP_SPEED_SCALE)


@allocating_kernel
def rhs_eval(t, x, dd, P, nch):
    """:func:`rhs` returning new arrays ``(dx, ch, ev)``."""
    dx = np.empty(x.shape[0])
    ch = np.empty(nch)
    ev = np.empty(N_EV)
    rhs(t, x, dd, P, dx, ch, ev)
    return dx, ch, ev
