"""Wheel hubs: kinematics for the tyre model and tyre forces onto the sprung mass.

Thesis 4.2.3 and 4.2.6 (eq. 4.29-4.52, 4.56-4.61).

Wheel axes: ``x_w`` along the wheel's heading in the road plane, ``y_w`` to its left, ``z_w``
along the road normal.  The heading of the body x axis in the road plane is the yaw angle
``psi`` (``atan2(R[1,0], R[0,0]) = psi`` for the yaw-pitch-roll sequence), so wheel ``i``
heads ``psi + delta_i``.  For zero roll and pitch the transforms below are exactly the
planar ones printed in the thesis (eq. 4.29-4.30, 4.56-4.59); in general they are their
rigid-body form (velocity of the body point ``v + w x r_i`` in the road frame, forces in
the road plane rotated into body axes by ``R^T``).

Application points of the forces on the sprung mass (reading of eq. 4.34-4.45 with the roll
centres of A.1.4, see :mod:`awdcli.vehicle.params`): the suspension force at the hub
attachment point ``r_i``; the longitudinal and the body-z part of the tyre force at the hub
(``r_i`` moved by the suspension compression along the road normal, eq. 4.34-4.37); the
body-y part at the axle's roll centre when ``lateral_at_roll_centre`` is set, the couple
between hub and roll centre going to the axle's unsprung masses as vertical forces
``+/- couple / track``.  Tyre aligning moments act about the road normal.
"""

from __future__ import annotations

import numpy as np

from awdcli.kernels import kernel
from awdcli.vehicle.body import aero_drag, gravity_vector


@kernel
def hub_velocities(R, psi, vel, steer, params, out_vx, out_vy):
    """Hub forward and lateral velocity in wheel axes (eq. 4.56-4.59).

    Parameters
    ----------
    R : (3, 3) body-to-road rotation [-]
    psi : yaw angle [rad]
    vel : (6,) u, v, w [m/s], p, q, r [rad/s]
    steer : (4,) road-wheel angles [rad]
    params : VehicleParams
    out_vx, out_vy : (4,) filled with forward and lateral hub velocity [m/s]
    """
    p, q, r = vel[3], vel[4], vel[5]
    for i in range(4):
        x = params.corner_x_m[i]
        y = params.corner_y_m[i]
        zc = params.corner_z_m[i]
        # eq. 4.56-4.57: body-axes velocity of the corner, v + w x r (planar: U -/+ t r / 2, V + a r)
        bx = vel[0] + q * zc - r * y
        by = vel[1] + r * x - p * zc
        bz = vel[2] + p * y - q * x
        gx = R[0, 0] * bx + R[0, 1] * by + R[0, 2] * bz
        gy = R[1, 0] * bx + R[1, 1] * by + R[1, 2] * bz
        h = psi + steer[i]
        c, s = np.cos(h), np.sin(h)
        # eq. 4.58-4.59: rotation into the wheel axes by the steer angle
        out_vx[i] = c * gx + s * gy
        out_vy[i] = -s * gx + c * gy


@kernel
def hub_positions(pos, R, zw, params, out):
    """Hub positions in the road frame (eq. 4.60-4.61).

    Parameters
    ----------
    pos : (3,) CG position in the road frame [m]
    R : (3, 3) body-to-road rotation [-]
    zw : (4,) hub heights above the road [m]
    params : VehicleParams
    out : (4, 3) filled with x, y, z of each hub [m]
    """
    for i in range(4):
        x = params.corner_x_m[i]
        y = params.corner_y_m[i]
        zc = params.corner_z_m[i]
        # eq. 4.60: r_w,G = r_OL,G + R r_w,L
        out[i, 0] = pos[0] + R[0, 0] * x + R[0, 1] * y + R[0, 2] * zc
        out[i, 1] = pos[1] + R[1, 0] * x + R[1, 1] * y + R[1, 2] * zc
        out[i, 2] = zw[i]


@kernel
def _add_point_load(rx, ry, rz, fx, fy, fz, F, M):
    F[0] += fx
    F[1] += fy
    F[2] += fz
    # eq. 4.38-4.51: M = r x F about the CG
    M[0] += ry * fz - rz * fy
    M[1] += rz * fx - rx * fz
    M[2] += rx * fy - ry * fx


@kernel
def sprung_loads(R, psi, u, steer, Fx_w, Fy_w, Mz_w, F_susp, s_comp, grade, camber, params,
                 out_F, out_M, out_link):
    """Total force and moment on the sprung mass (eq. 4.29-4.33, 4.38-4.52, 4.53, 4.55).

    Parameters
    ----------
    R : (3, 3) body-to-road rotation [-]
    psi : yaw angle [rad]
    u : body forward speed (for aero drag) [m/s]
    steer : (4,) road-wheel angles [rad]
    Fx_w, Fy_w : (4,) tyre forces in wheel axes [N]
    Mz_w : (4,) tyre aligning moments about the road normal [N m]
    F_susp : (4,) suspension forces [N]
    s_comp : (4,) suspension compressions [m]
    grade, camber : road angles [rad]
    params : VehicleParams
    out_F : (3,) filled with the force in body axes [N]
    out_M : (3,) filled with the moment about the CG in body axes [N m]
    out_link : (4,) filled with the roll-centre link-couple forces on the wheels, up [N]
    """
    for k in range(3):
        out_F[k] = 0.0
        out_M[k] = 0.0
    for i in range(4):
        out_link[i] = 0.0
    n = gravity_vector(grade, camber)
    g = params.g_mps2
    couple_front = 0.0
    couple_rear = 0.0
    for i in range(4):
        x = params.corner_x_m[i]
        y = params.corner_y_m[i]
        zc = params.corner_z_m[i]
        # eq. 4.29-4.30: tyre forces from wheel axes by the steer angle (road plane)
        h = psi + steer[i]
        c, s = np.cos(h), np.sin(h)
        fgx = c * Fx_w[i] - s * Fy_w[i]
        fgy = s * Fx_w[i] + c * Fy_w[i]
        # unsprung weight along the road plane is carried by the suspension links
        mug = params.unsprung_mass_kg[i] * g
        fgx_u = mug * n[0]
        fgy_u = mug * n[1]
        fbx = R[0, 0] * fgx + R[1, 0] * fgy
        fby = R[0, 1] * fgx + R[1, 1] * fgy
        fbz = R[0, 2] * fgx + R[1, 2] * fgy
        # eq. 4.34-4.37: hub position relative to the CG (moves with the compression)
        hx = x + s_comp[i] * R[2, 0]
        hy = y + s_comp[i] * R[2, 1]
        hz = zc + s_comp[i] * R[2, 2]
        if params.lateral_at_roll_centre:
            _add_point_load(hx, hy, hz, fbx, 0.0, fbz, out_F, out_M)
            zrc = params.roll_centre_z_m[i]
            _add_point_load(x, y, zrc, 0.0, fby, 0.0, out_F, out_M)
            if i < 2:
                couple_front += (zrc - hz) * fby
            else:
                couple_rear += (zrc - hz) * fby
        else:
            _add_point_load(hx, hy, hz, fbx, fby, fbz, out_F, out_M)
        _add_point_load(x, y, zc,
                        R[0, 0] * fgx_u + R[1, 0] * fgy_u,
                        R[0, 1] * fgx_u + R[1, 1] * fgy_u,
                        R[0, 2] * fgx_u + R[1, 2] * fgy_u, out_F, out_M)
        # eq. 4.33: suspension force along the road normal at the corner
        fs = F_susp[i]
        _add_point_load(x, y, zc, fs * R[2, 0], fs * R[2, 1], fs * R[2, 2], out_F, out_M)
        # aligning moment about the road normal
        out_M[0] += Mz_w[i] * R[2, 0]
        out_M[1] += Mz_w[i] * R[2, 1]
        out_M[2] += Mz_w[i] * R[2, 2]
    out_link[0] = couple_front / params.track_front_m
    out_link[1] = -couple_front / params.track_front_m
    out_link[2] = couple_rear / params.track_rear_m
    out_link[3] = -couple_rear / params.track_rear_m
    # eq. 4.53: sprung weight in body axes
    ms_g = params.sprung_mass_kg * g
    for k in range(3):
        out_F[k] += ms_g * (R[0, k] * n[0] + R[1, k] * n[1] + R[2, k] * n[2])
    # eq. 4.55: aerodynamic drag at the CG
    out_F[0] += aero_drag(u, params.air_density_kgpm3, params.drag_coefficient, params.frontal_area_m2)
