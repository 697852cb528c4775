"""Chassis state and derivatives: sprung body (6 DOF) plus four unsprung vertical DOF.

Together with the four wheel-spin DOF of the drivetrain (eq. 4.28) this is the 14-DOF vehicle
of thesis chapter 4.  The tyre forces come from outside (the terramechanics model): the
kernel takes them per wheel in wheel axes.

State layout (``N_CHASSIS_STATE = 20``, module constants give the offsets):

=======  =====================================================  ======
index    state                                                  unit
=======  =====================================================  ======
0-2      x, y, z of the sprung CG in the road frame             m
3-5      roll phi, pitch theta, yaw psi                         rad
6-8      body velocities u, v, w                                m/s
9-11     body angular velocities p, q, r                        rad/s
12-15    hub heights above the road z_w (FL, FR, RL, RR)        m
16-19    hub vertical speeds dz_w                               m/s
=======  =====================================================  ======

Auxiliary outputs (``N_CHASSIS_AUX``): suspension forces [N] (``AUX_FSUSP``), compressions
[m] (``AUX_COMP``), link-couple forces [N] (``AUX_FLINK``), acceleration of the sprung CG in
body axes ``dv/dt + w x v`` [m/s^2] (``AUX_ACC``, 3 values: ax, ay, az).

Unsprung masses carried in the road plane (``params.carry_unsprung``): unsprung mass ``i``
moves with the body attachment point ``r_i`` in the road plane and freely along the road
normal.  Its road-plane acceleration is ``P a_i`` with ``a_i = dv/dt + w x v + dw/dt x r_i +
w x (w x r_i)`` (eq. 3.67 for a point of the body) and ``P = I - n n^T`` the projection on
the road plane (``n`` the road normal in body axes).  The link force ``m_i P a_i`` acts on the
body at ``r_i``, so the Newton-Euler equations become the 6 x 6 system

``(diag(m_s, m_s, m_s, J) + sum m_i B_i^T P B_i) [dv/dt, dw/dt] = [F - m_s w x v, M - w x J w]
- sum m_i B_i^T P (w x v + w x (w x r_i))``, ``B_i = [I, -[r_i]x]``,

which is eq. 4.7-4.12 when the unsprung masses are zero.  Further loads on the sprung mass
(a towing force at the hitch, the axle housings' torque reactions) therefore go through
:func:`chassis_derivatives_loaded`, which puts them into the right-hand side of this
system; adding ``f / m_s`` and ``J^-1 M`` to the derivative afterwards is only right with
``carry_unsprung=False``.
"""

from __future__ import annotations

import numpy as np

from awdcli.kernels import kernel
from awdcli.vehicle.body import (
    body_accelerations,
    euler_rates,
    gravity_vector,
    position_rates,
    rotation_matrix,
)
from awdcli.vehicle.corners import hub_positions, hub_velocities, sprung_loads
from awdcli.vehicle.params import (
    N_SCRATCH,
    SCRATCH_CARRIED,
    SCRATCH_ENERGY,
    SCRATCH_KINEMATICS,
    SCRATCH_LOADED,
    SCRATCH_PLAIN,
)
from awdcli.vehicle.suspension import (
    corner_points,
    static_corner_loads,
    suspension_forces,
    unsprung_accelerations,
)

N_CHASSIS_STATE = 20
IX_POS = 0
IX_EULER = 3
IX_VEL = 6
IX_OMEGA = 9
IX_ZW = 12
IX_DZW = 16

N_CHASSIS_AUX = 15
AUX_FSUSP = 0
AUX_COMP = 4
AUX_FLINK = 8
AUX_ACC = 12


@kernel
def _spd_solve(A, b, out):
    """Solve ``A x = b`` for a symmetric positive definite ``A`` by Cholesky (A overwritten)."""
    n = b.shape[0]
    for j in range(n):
        d = A[j, j]
        for k in range(j):
            d -= A[j, k] * A[j, k]
        d = np.sqrt(d)
        A[j, j] = d
        for i in range(j + 1, n):
            t = A[i, j]
            for k in range(j):
                t -= A[i, k] * A[j, k]
            A[i, j] = t / d
    for i in range(n):
        t = b[i]
        for k in range(i):
            t -= A[i, k] * out[k]
        out[i] = t / A[i, i]
    for i in range(n - 1, -1, -1):
        t = out[i]
        for k in range(i + 1, n):
            t -= A[k, i] * out[k]
        out[i] = t / A[i, i]


@kernel
def carried_body_accelerations(vel, force, moment, R, params, out):
    """Body accelerations with the unsprung masses carried in the road plane (module doc).

    Parameters
    ----------
    vel : (6,) u, v, w [m/s], p, q, r [rad/s]
    force : (3,) external force on the sprung mass, body axes [N]
    moment : (3,) external moment about the sprung CG, body axes [N m]
    R : (3, 3) body-to-road rotation [-]
    params : VehicleParams (``carry_unsprung`` False: plain eq. 4.7-4.12)
    out : (6,) filled with du, dv, dw [m/s^2], dp, dq, dr [rad/s^2]
    """
    if not params.carry_unsprung:
        body_accelerations(vel, force, moment, params.sprung_mass_kg, params.inertia_kgm2,
                           params.inertia_inv, out)
        return
    u, v, w = vel[0], vel[1], vel[2]
    p, q, r = vel[3], vel[4], vel[5]
    J = params.inertia_kgm2
    ms = params.sprung_mass_kg
    wk = params.scratch[SCRATCH_CARRIED:SCRATCH_LOADED]
    A = wk[0:36].reshape((6, 6))
    b = wk[36:42]
    P = wk[42:51].reshape((3, 3))
    B = wk[51:69].reshape((3, 6))
    PB = wk[69:87].reshape((3, 6))
    A[:, :] = 0.0
    B[:, :] = 0.0
    for k in range(3):
        A[k, k] = ms
        for c in range(3):
            A[3 + k, 3 + c] = J[3 * k + c]
    # eq. 4.7-4.12: gyroscopic terms w x v and w x (J w)
    cx = q * w - r * v
    cy = r * u - p * w
    cz = p * v - q * u
    hx = J[0] * p + J[1] * q + J[2] * r
    hy = J[3] * p + J[4] * q + J[5] * r
    hz = J[6] * p + J[7] * q + J[8] * r
    b[0] = force[0] - ms * cx
    b[1] = force[1] - ms * cy
    b[2] = force[2] - ms * cz
    b[3] = moment[0] - (q * hz - r * hy)
    b[4] = moment[1] - (r * hx - p * hz)
    b[5] = moment[2] - (p * hy - q * hx)
    n0, n1, n2 = R[2, 0], R[2, 1], R[2, 2]
    P[0, 0] = 1.0 - n0 * n0
    P[0, 1] = -n0 * n1
    P[0, 2] = -n0 * n2
    P[1, 0] = P[0, 1]
    P[1, 1] = 1.0 - n1 * n1
    P[1, 2] = -n1 * n2
    P[2, 0] = P[0, 2]
    P[2, 1] = P[1, 2]
    P[2, 2] = 1.0 - n2 * n2
    for i in range(4):
        mu = params.unsprung_mass_kg[i]
        rx, ry, rz = params.corner_x_m[i], params.corner_y_m[i], params.corner_z_m[i]
        # B = [I, -[r]x]: point acceleration dv/dt + dw/dt x r
        B[0, 0] = 1.0
        B[1, 1] = 1.0
        B[2, 2] = 1.0
        B[0, 4] = rz
        B[0, 5] = -ry
        B[1, 3] = -rz
        B[1, 5] = rx
        B[2, 3] = ry
        B[2, 4] = -rx
        for a in range(3):
            for c in range(6):
                PB[a, c] = P[a, 0] * B[0, c] + P[a, 1] * B[1, c] + P[a, 2] * B[2, c]
        for a in range(6):
            for c in range(6):
                A[a, c] += mu * (B[0, a] * PB[0, c] + B[1, a] * PB[1, c] + B[2, a] * PB[2, c])
        # eq. 3.67: velocity-dependent acceleration of the point, w x v + w x (w x r)
        wrx = q * rz - r * ry
        wry = r * rx - p * rz
        wrz = p * ry - q * rx
        a0x = cx + (q * wrz - r * wry)
        a0y = cy + (r * wrx - p * wrz)
        a0z = cz + (p * wry - q * wrx)
        fx = mu * (P[0, 0] * a0x + P[0, 1] * a0y + P[0, 2] * a0z)
        fy = mu * (P[1, 0] * a0x + P[1, 1] * a0y + P[1, 2] * a0z)
        fz = mu * (P[2, 0] * a0x + P[2, 1] * a0y + P[2, 2] * a0z)
        b[0] -= fx
        b[1] -= fy
        b[2] -= fz
        b[3] -= ry * fz - rz * fy
        b[4] -= rz * fx - rx * fz
        b[5] -= rx * fy - ry * fx
    _spd_solve(A, b, out)


@kernel
def chassis_derivatives(x, steer, Fx_w, Fy_w, Mz_w, Fz_tyre, F_soil, grade, camber, params,
                        out_dx, out_aux):
    """Time derivative of the chassis state (eq. 4.1-4.27, 4.29-4.55, 4.60-4.65).

    The thesis's loads only: :func:`chassis_derivatives_loaded` with no axle torque reaction
    and no extra load on the sprung mass.

    Parameters
    ----------
    x : (20,) chassis state (module docstring)
    steer : (4,) road-wheel angles [rad]
    Fx_w, Fy_w : (4,) tyre forces in wheel axes [N]
    Mz_w : (4,) tyre aligning moments [N m]
    Fz_tyre : (4,) tyre vertical forces on the wheels, up [N]
    F_soil : (4,) soil damping forces on the wheels, up [N] (zeros if inside ``Fz_tyre``)
    grade, camber : road angles [rad]
    params : VehicleParams
    out_dx : (20,) filled with the derivative
    out_aux : (15,) filled with the auxiliary outputs
    """
    z = params.scratch[SCRATCH_PLAIN:N_SCRATCH]
    z[:] = 0.0
    z4 = z[0:4]
    z3 = z[4:7]
    chassis_derivatives_loaded(x, steer, Fx_w, Fy_w, Mz_w, Fz_tyre, F_soil, z4, z3, z3, grade,
                               camber, params, out_dx, out_aux)


@kernel
def chassis_derivatives_loaded(x, steer, Fx_w, Fy_w, Mz_w, Fz_tyre, F_soil, axle_torque,
                               ext_force, ext_moment, grade, camber, params, out_dx, out_aux):
    """Chassis derivative with axle torque reactions and extra loads on the sprung mass.

    Axle torque reaction (live beam axles, housings held in pitch by their links): the torque
    ``T_i`` the axle exerts on wheel ``i`` about its spin axis (drive shaft plus brake,
    positive driving forward; the wheel spin axis is the body y axis turned by the steer
    angle) is reacted on the sprung mass as ``-T_i`` about that axis.  With the tyre force
    at the hub (eq. 4.42-4.45) the pitch moment of a driven wheel is then that of its
    longitudinal force at the ground.  Zeros give the thesis's loads.

    Parameters
    ----------
    x, steer, Fx_w, Fy_w, Mz_w, Fz_tyre, F_soil : as :func:`chassis_derivatives`
    axle_torque : (4,) torque of the axle on each wheel [N m]
    ext_force : (3,) further force on the sprung mass (e.g. a towing force), body axes,
        acting at the CG [N]
    ext_moment : (3,) further moment on the sprung mass about its CG, body axes [N m]
        (a force ``f`` at a body point ``r_h`` is ``ext_force = f``, ``ext_moment = r_h x f``)
    grade, camber : road angles [rad]
    params : VehicleParams
    out_dx : (20,) filled with the derivative
    out_aux : (15,) filled with the auxiliary outputs
    """
    wk = params.scratch[SCRATCH_LOADED:SCRATCH_KINEMATICS]
    R = wk[0:9].reshape((3, 3))
    Z = wk[9:13]
    dZ = wk[13:17]
    Fs = wk[17:21]
    s = wk[21:25]
    link = wk[25:29]
    azw = wk[29:33]
    F = wk[33:36]
    M = wk[36:39]
    dpos = wk[39:42]
    de = wk[42:45]
    acc = wk[45:51]
    rotation_matrix(x[3], x[4], x[5], R)
    vel = x[6:12]
    zw = x[12:16]
    dzw = x[16:20]
    corner_points(x[2], R, vel, params, Z, dZ)
    suspension_forces(zw, dzw, Z, dZ, params, Fs, s)
    sprung_loads(R, x[5], vel[0], steer, Fx_w, Fy_w, Mz_w, Fs, s, grade, camber, params, F, M, link)
    for i in range(4):
        # reaction of the axle torque on the body about the wheel's spin axis (-sin d, cos d, 0)
        M[0] += axle_torque[i] * np.sin(steer[i])
        M[1] -= axle_torque[i] * np.cos(steer[i])
    for k in range(3):
        F[k] += ext_force[k]
        M[k] += ext_moment[k]
    carried_body_accelerations(vel, F, M, R, params, acc)
    position_rates(R, vel, dpos)
    euler_rates(x[3], x[4], vel[3], vel[4], vel[5], de)
    unsprung_accelerations(Fs, Fz_tyre, F_soil, link, grade, camber, params, azw)
    for k in range(3):
        out_dx[IX_POS + k] = dpos[k]
        out_dx[IX_EULER + k] = de[k]
    for k in range(6):
        out_dx[IX_VEL + k] = acc[k]
    # acceleration of the CG in body axes: dv/dt + w x v
    out_aux[AUX_ACC + 0] = acc[0] + vel[4] * vel[2] - vel[5] * vel[1]
    out_aux[AUX_ACC + 1] = acc[1] + vel[5] * vel[0] - vel[3] * vel[2]
    out_aux[AUX_ACC + 2] = acc[2] + vel[3] * vel[1] - vel[4] * vel[0]
    for i in range(4):
        out_dx[IX_ZW + i] = dzw[i]
        out_dx[IX_DZW + i] = azw[i]
        out_aux[AUX_FSUSP + i] = Fs[i]
        out_aux[AUX_COMP + i] = s[i]
        out_aux[AUX_FLINK + i] = link[i]


@kernel
def chassis_hub_kinematics(x, steer, params, out_vx, out_vy, out_pos):
    """Hub velocities in wheel axes and hub positions for the tyre model (eq. 4.56-4.61).

    Parameters
    ----------
    x : (20,) chassis state
    steer : (4,) road-wheel angles [rad]
    params : VehicleParams
    out_vx, out_vy : (4,) filled with hub forward / lateral velocity in wheel axes [m/s]
    out_pos : (4, 3) filled with hub positions in the road frame [m]; the hub vertical speed
        is ``x[IX_DZW:IX_DZW + 4]``
    """
    R = params.scratch[SCRATCH_KINEMATICS:SCRATCH_ENERGY].reshape((3, 3))
    rotation_matrix(x[3], x[4], x[5], R)
    hub_velocities(R, x[5], x[6:12], steer, params, out_vx, out_vy)
    hub_positions(x[0:3], R, x[12:16], params, out_pos)


def design_state(params, speed_mps: float = 0.0) -> np.ndarray:
    """Chassis state at the design position, moving straight ahead at ``speed_mps`` [m/s].

    Returns
    -------
    (20,) array: CG at ``cg_height_m``, hubs at ``hub_height_m``, zero angles and rates.
    """
    x = np.zeros(N_CHASSIS_STATE)
    x[IX_POS + 2] = params.cg_height_m
    x[IX_VEL] = float(speed_mps)
    x[IX_ZW:IX_ZW + 4] = params.hub_height_m
    return x


def chassis_rhs(x, steer, Fx_w, Fy_w, Mz_w, Fz_tyre, F_soil, params, grade: float = 0.0,
                camber: float = 0.0, axle_torque=None, ext_force=None,
                ext_moment=None) -> tuple[np.ndarray, np.ndarray]:
    """Python wrapper of :func:`chassis_derivatives_loaded`: returns ``(dx, aux)``.

    Arguments as for :func:`chassis_derivatives_loaded` (any array-likes); ``grade`` and
    ``camber`` [rad] default to a level road, the axle torques [N m] and extra loads [N],
    [N m] to zero.
    """

    def f(a, n=4):
        return np.zeros(n) if a is None else np.ascontiguousarray(a, dtype=np.float64)

    dx = np.empty(N_CHASSIS_STATE)
    aux = np.empty(N_CHASSIS_AUX)
    chassis_derivatives_loaded(f(x), f(steer), f(Fx_w), f(Fy_w), f(Mz_w), f(Fz_tyre), f(F_soil),
                               f(axle_torque), f(ext_force, 3), f(ext_moment, 3), float(grade),
                               float(camber), params, dx, aux)
    return dx, aux


@kernel
def chassis_energy(x, params, grade, camber):
    """Kinetic plus potential energy of body and unsprung masses [J] (compiled).

    Kinetic energy of the sprung mass (translation and rotation with the full tensor), of
    the unsprung vertical motion and (``carry_unsprung``) of their road-plane motion; the
    gravity potential (the unsprung masses' road-plane weight share acting at their body
    attachment points, their normal share at the hub heights) and the spring energy
    ``preload s + K s^2 / 2`` (relative to the design position).

    Parameters
    ----------
    x : (20,) chassis state
    params : VehicleParams
    grade, camber : road angles [rad]
    """
    wk = params.scratch[SCRATCH_ENERGY:SCRATCH_PLAIN]
    R = wk[0:9].reshape((3, 3))
    rotation_matrix(x[3], x[4], x[5], R)
    vel = x[6:12]
    J = params.inertia_kgm2
    p, q, r = vel[3], vel[4], vel[5]
    ke = 0.5 * params.sprung_mass_kg * (vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2])
    ke += 0.5 * (p * (J[0] * p + J[1] * q + J[2] * r) + q * (J[3] * p + J[4] * q + J[5] * r)
                 + r * (J[6] * p + J[7] * q + J[8] * r))
    n = gravity_vector(grade, camber)
    g = params.g_mps2
    pe = -params.sprung_mass_kg * g * (n[0] * x[0] + n[1] * x[1] + n[2] * x[2])
    nb0, nb1, nb2 = R[2, 0], R[2, 1], R[2, 2]
    for i in range(4):
        mu = params.unsprung_mass_kg[i]
        ke += 0.5 * mu * x[16 + i] * x[16 + i]
        rx, ry, rz = params.corner_x_m[i], params.corner_y_m[i], params.corner_z_m[i]
        if params.carry_unsprung:
            vx = vel[0] + q * rz - r * ry
            vy = vel[1] + r * rx - p * rz
            vz = vel[2] + p * ry - q * rx
            vn = nb0 * vx + nb1 * vy + nb2 * vz
            vx -= nb0 * vn
            vy -= nb1 * vn
            vz -= nb2 * vn
            ke += 0.5 * mu * (vx * vx + vy * vy + vz * vz)
        pe -= mu * g * n[2] * x[12 + i]
        cx = x[0] + R[0, 0] * rx + R[0, 1] * ry + R[0, 2] * rz
        cy = x[1] + R[1, 0] * rx + R[1, 1] * ry + R[1, 2] * rz
        pe -= mu * g * (n[0] * cx + n[1] * cy)
    Z = wk[9:13]
    dZ = wk[13:17]
    corner_points(x[2], R, vel, params, Z, dZ)
    for i in range(4):
        si = x[12 + i] - Z[i]
        pe += params.spring_preload_N[i] * si + 0.5 * params.spring_rate_Npm[i] * si * si
    return ke + pe


def mechanical_energy(x, params, tyre_rate_Npm=None, grade: float = 0.0, camber: float = 0.0) -> float:
    """Kinetic plus potential energy of body and unsprung masses [J].

    :func:`chassis_energy` and, if ``tyre_rate_Npm`` [N/m] (4,) is given, the energy of
    linear tyre springs that carry the static wheel loads at the design hub heights.
    Dampers and tyre forces outside these springs do work not counted here.
    """
    xa = np.ascontiguousarray(x[:N_CHASSIS_STATE], dtype=np.float64)
    e = chassis_energy(xa, params, float(grade), float(camber))
    if tyre_rate_Npm is not None:
        k = np.asarray(tyre_rate_Npm, dtype=np.float64)
        d = params.hub_height_m - xa[12:16]  # extra tyre deflection
        e += float(np.sum(static_corner_loads(params) * d + 0.5 * k * d**2))
    return e
