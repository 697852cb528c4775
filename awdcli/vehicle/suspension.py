"""Suspension corners and unsprung masses (thesis 4.2.2.1, eq. 4.16-4.27).

Each wheel's unsprung mass moves along the road normal; its hub height above the road is
``z_w`` [m].  The body's hub attachment point ``r_i`` (``corner_*_m`` of the parameters,
body axes) has the road-frame height ``Z_i = z + (R r_i)_z`` and vertical speed
``dZ_i = (R (v + w x r_i))_z``: the exact form of eq. 4.25-4.26, which it reduces to for
small roll and pitch (``Z_i = z + y_i phi - x_i theta + z_i``).  The suspension compression
is ``s_i = z_w - Z_i`` (zero at the design position, positive in bump), and the suspension
force, positive pushing body and wheel apart, is

``F_s = preload + K s + F_damper(ds/dt)``          (eq. 4.16, 4.27)

with the damper's piecewise-linear table.  The force acts on the body at ``r_i`` along the
road normal (up) and on the unsprung mass downwards.  The thesis's sign conventions (SAE, z
down) are replaced by ISO ones; the physics is the same.
"""

from __future__ import annotations

import numpy as np

from awdcli.kernels import kernel


@kernel
def table_lookup(x, xs, ys):
    """Piecewise-linear interpolation with linear extrapolation from the end segments.

    Parameters
    ----------
    x : abscissa (e.g. damper speed [m/s])
    xs : (n,) strictly increasing abscissae
    ys : (n,) ordinates (e.g. damper force [N])

    Returns
    -------
    float : interpolated ordinate
    """
    n = xs.shape[0]
    if x <= xs[0]:
        j = 0
    elif x >= xs[n - 1]:
        j = n - 2
    else:
        lo, hi = 0, n - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if xs[mid] <= x:
                lo = mid
            else:
                hi = mid
        j = lo
    t = (x - xs[j]) / (xs[j + 1] - xs[j])
    return ys[j] + t * (ys[j + 1] - ys[j])


@kernel
def corner_points(z, R, vel, params, out_Z, out_dZ):
    """Road-frame height and vertical speed of the body's four hub attachment points.

    Exact rigid-body form of eq. 4.25 (position) and eq. 4.26 (velocity).

    Parameters
    ----------
    z : CG height above the road [m]
    R : (3, 3) body-to-road rotation [-]
    vel : (6,) u, v, w [m/s], p, q, r [rad/s]
    params : VehicleParams
    out_Z : (4,) filled with heights [m]
    out_dZ : (4,) filled with vertical speeds [m/s]
    """
    p, q, r = vel[3], vel[4], vel[5]
    for i in range(4):
        x = params.corner_x_m[i]
        y = params.corner_y_m[i]
        zc = params.corner_z_m[i]
        # eq. 4.25: body vertical position at each corner
        out_Z[i] = z + R[2, 0] * x + R[2, 1] * y + R[2, 2] * zc
        # eq. 4.26: body vertical velocity at each corner, (R (v + w x r))_z
        vx = vel[0] + q * zc - r * y
        vy = vel[1] + r * x - p * zc
        vz = vel[2] + p * y - q * x
        out_dZ[i] = R[2, 0] * vx + R[2, 1] * vy + R[2, 2] * vz


@kernel
def suspension_forces(zw, dzw, Z, dZ, params, out_F, out_s):
    """Suspension force at each corner, spring plus damper (eq. 4.16, 4.27).

    Parameters
    ----------
    zw, dzw : (4,) hub heights above the road [m] and their rates [m/s]
    Z, dZ : (4,) body attachment point heights [m] and rates [m/s] (:func:`corner_points`)
    params : VehicleParams
    out_F : (4,) filled with forces pushing body and wheel apart [N]
    out_s : (4,) filled with compressions from the design position [m]
    """
    for i in range(4):
        s = zw[i] - Z[i]
        ds = dzw[i] - dZ[i]
        if i < 2:
            fd = table_lookup(ds, params.damper_front_v_mps, params.damper_front_F_N)
        else:
            fd = table_lookup(ds, params.damper_rear_v_mps, params.damper_rear_F_N)
        # eq. 4.16 / 4.27: F_s = C (dz_b - dz_w) + K (z_b - z_w), ISO signs, with preload
        out_F[i] = params.spring_preload_N[i] + params.spring_rate_Npm[i] * s + fd
        out_s[i] = s


@kernel
def unsprung_accelerations(F_susp, Fz_tyre, F_soil_damping, F_link, grade, camber, params, out):
    """Vertical acceleration of the four unsprung masses (eq. 4.17-4.24).

    ``m_w d2z_w/dt2 = F_z + F_b + F_link - F_s - m_w g cos(theta_r) cos(phi_r)``, with the
    tyre vertical force ``F_z`` (eq. 3.30 / 3.33), the soil damping force ``F_b = -b dz_w``
    (eq. 4.20; pass zeros if the tyre force already holds it) and the roll-centre link
    couple ``F_link`` (:func:`awdcli.vehicle.corners.sprung_loads`).

    Parameters
    ----------
    F_susp : (4,) suspension forces [N]
    Fz_tyre : (4,) tyre vertical forces on the wheels, up [N]
    F_soil_damping : (4,) soil damping forces on the wheels, up [N]
    F_link : (4,) link-couple forces on the wheels, up [N]
    grade, camber : road angles [rad]
    params : VehicleParams
    out : (4,) filled with accelerations along the road normal [m/s^2]
    """
    gn = params.g_mps2 * np.cos(grade) * np.cos(camber)
    for i in range(4):
        m = params.unsprung_mass_kg[i]
        # eq. 4.20-4.24: unsprung mass vertical dynamics
        out[i] = (Fz_tyre[i] + F_soil_damping[i] + F_link[i] - F_susp[i]) / m - gn


def damper_force(speed, params: "object", axle: str = "front") -> np.ndarray:
    """Damper force of the front or rear table for compression speeds [m/s] -> [N]."""
    xs = params.damper_front_v_mps if axle == "front" else params.damper_rear_v_mps
    ys = params.damper_front_F_N if axle == "front" else params.damper_rear_F_N
    sp = np.atleast_1d(np.asarray(speed, dtype=np.float64))
    return np.array([table_lookup(float(s), xs, ys) for s in sp])


def static_corner_loads(params) -> np.ndarray:
    """Static wheel loads on level ground at the design position [N] (sprung + unsprung)."""
    return params.spring_preload_N + params.unsprung_mass_kg * params.g_mps2
