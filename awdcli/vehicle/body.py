"""Sprung-mass rigid body: Newton-Euler equations, Euler-angle kinematics, gravity, aero drag.

Thesis sections 3.3 and 4.2.1, 4.2.4-4.2.6 (eq. 3.60, 4.1-4.15, 4.53-4.55, 4.60-4.65).

Frames: the road frame is fixed to the (plane) road surface, x along the road's direction of
the start, z normal to the road, up.  The body frame is fixed to the sprung mass at its CG
(ISO 8855: x forward, y left, z up).  The Euler angles roll ``phi``, pitch ``theta``, yaw
``psi`` of the body relative to the road frame are applied in the order yaw, pitch, roll, so
``R = Rz(psi) Ry(theta) Rx(phi)`` maps body components to road components (eq. 4.62, the
matrix T of eq. 3.60).  Road grade and camber tilt gravity in the road frame (eq. 4.53),
as in the thesis, which multiplies the gravity vector by the transformation with the road
angles.

Sign reading of eq. 4.53 in ISO axes: a positive grade ``theta_r`` is uphill ahead and a
positive camber ``phi_r`` raises the left-hand side; the unit gravity vector in road axes is
``(-sin(theta_r) cos(phi_r), -sin(phi_r), -cos(theta_r) cos(phi_r))`` (unit length, the
components printed in eq. 4.53 with the ISO signs: downhill backwards and towards the right).
"""

from __future__ import annotations

import numpy as np

from awdcli.kernels import kernel


@kernel
def rotation_matrix(phi, theta, psi, out):
    """Body-to-road rotation matrix (eq. 4.62).

    Parameters
    ----------
    phi, theta, psi : roll, pitch, yaw [rad]
    out : (3, 3) array filled with R [-]
    """
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    # eq. 4.62 (eq. 3.60): R = L(psi) L(theta) L(phi)
    out[0, 0] = ct * cp
    out[0, 1] = sf * st * cp - cf * sp
    out[0, 2] = cf * st * cp + sf * sp
    out[1, 0] = ct * sp
    out[1, 1] = sf * st * sp + cf * cp
    out[1, 2] = cf * st * sp - sf * cp
    out[2, 0] = -st
    out[2, 1] = ct * sf
    out[2, 2] = ct * cf


@kernel
def euler_rates(phi, theta, p, q, r, out):
    """Euler-angle rates from body angular velocity (eq. 4.63-4.65).

    Parameters
    ----------
    phi, theta : roll, pitch [rad]
    p, q, r : body roll, pitch, yaw rates [rad/s]
    out : (3,) array filled with (dphi, dtheta, dpsi) [rad/s]
    """
    cf, sf = np.cos(phi), np.sin(phi)
    qr = q * sf + r * cf
    out[0] = p + qr * np.tan(theta)  # eq. 4.63
    out[1] = q * cf - r * sf  # eq. 4.64
    out[2] = qr / np.cos(theta)  # eq. 4.65


@kernel
def body_accelerations(vel, force, moment, mass, inertia, inertia_inv, out):
    """Newton-Euler equations of the sprung mass in body axes (eq. 4.1-4.15, 3.84-3.89).

    ``m (dv/dt + w x v) = F`` and ``J dw/dt + w x (J w) = M`` with the full inertia tensor
    ``J`` (products of inertia included), solved with the precomputed ``J^-1``.  For
    ``Ixy = Iyz = 0`` this is eq. 4.7-4.12; the cross products are the gyroscopic terms of
    eq. 4.13-4.14.

    Parameters
    ----------
    vel : (6,) u, v, w [m/s], p, q, r [rad/s]
    force : (3,) external force in body axes [N]
    moment : (3,) external moment about the CG in body axes [N m]
    mass : [kg]
    inertia, inertia_inv : (9,) row-major J [kg m^2] and J^-1 [1/(kg m^2)]
    out : (6,) filled with du, dv, dw [m/s^2], dp, dq, dr [rad/s^2]
    """
    u, v, w = vel[0], vel[1], vel[2]
    p, q, r = vel[3], vel[4], vel[5]
    # eq. 4.7-4.9: m dU/dt = Fx - m (W q - V r) etc.
    out[0] = force[0] / mass - (w * q - v * r)
    out[1] = force[1] / mass - (u * r - w * p)
    out[2] = force[2] / mass - (v * p - u * q)
    # eq. 4.10-4.12 with the full tensor: J dw/dt = M - w x (J w)
    hx = inertia[0] * p + inertia[1] * q + inertia[2] * r
    hy = inertia[3] * p + inertia[4] * q + inertia[5] * r
    hz = inertia[6] * p + inertia[7] * q + inertia[8] * r
    mx = moment[0] - (q * hz - r * hy)
    my = moment[1] - (r * hx - p * hz)
    mz = moment[2] - (p * hy - q * hx)
    out[3] = inertia_inv[0] * mx + inertia_inv[1] * my + inertia_inv[2] * mz
    out[4] = inertia_inv[3] * mx + inertia_inv[4] * my + inertia_inv[5] * mz
    out[5] = inertia_inv[6] * mx + inertia_inv[7] * my + inertia_inv[8] * mz


@kernel
def position_rates(R, vel, out):
    """Velocity of the CG in road axes, ``R (u, v, w)`` (eq. 4.60 differentiated).

    Parameters
    ----------
    R : (3, 3) body-to-road rotation [-]
    vel : (>=3,) u, v, w [m/s]
    out : (3,) filled with dx, dy, dz [m/s]
    """
    for i in range(3):
        out[i] = R[i, 0] * vel[0] + R[i, 1] * vel[1] + R[i, 2] * vel[2]


@kernel
def gravity_vector(grade, camber):
    """Unit gravity vector in road axes for a road grade and camber (eq. 4.53, ISO signs).

    Parameters
    ----------
    grade : road inclination theta_r, positive uphill [rad]
    camber : road camber phi_r, positive raising the left side [rad]

    Returns
    -------
    (x, y, z) : the unit vector's components [-]
    """
    # eq. 4.53: n_G = (sin th_r cos ph_r, -sin ph_r, cos th_r cos ph_r) read in ISO axes
    return -np.sin(grade) * np.cos(camber), -np.sin(camber), -np.cos(grade) * np.cos(camber)


@kernel
def gravity_force_body(R, mass, g, grade, camber, out):
    """Weight of a mass in body axes: ``m g R^T n_G`` (eq. 4.53).

    Parameters
    ----------
    R : (3, 3) body-to-road rotation [-]
    mass : [kg]
    g : gravity [m/s^2]
    grade, camber : road angles [rad]
    out : (3,) filled with the force [N]
    """
    n = gravity_vector(grade, camber)
    for i in range(3):
        out[i] = mass * g * (R[0, i] * n[0] + R[1, i] * n[1] + R[2, i] * n[2])


@kernel
def aero_drag(u, air_density, drag_coefficient, frontal_area):
    """Longitudinal aerodynamic drag at the CG (eq. 4.55), opposing the forward speed.

    Parameters
    ----------
    u : forward speed [m/s]
    air_density : [kg/m^3]
    drag_coefficient : [-]
    frontal_area : [m^2]

    Returns
    -------
    float : body-x force [N] (negative when moving forward)
    """
    # eq. 4.55: F_a = rho C_d A U^2 / 2
    return -0.5 * air_density * drag_coefficient * frontal_area * u * abs(u)


@kernel
def road_height(x, y, grade, camber):
    """Height of the inclined road surface at a point of the level frame (eq. 4.54).

    Parameters
    ----------
    x, y : position in the level (untilted) frame [m]
    grade, camber : road angles, positive uphill ahead / left side raised [rad]

    Returns
    -------
    float : height above the level origin [m]
    """
    # eq. 4.54 (ISO z up): z_G = x sin th_r + y sin ph_r
    return x * np.sin(grade) + y * np.sin(camber)


def body_derivatives(vel, force, moment, mass, inertia):
    """Vectorised wrapper of :func:`body_accelerations` for one state.

    Parameters
    ----------
    vel : (6,) [m/s, rad/s]
    force : (3,) [N]
    moment : (3,) [N m]
    mass : [kg]
    inertia : (3, 3) or (9,) [kg m^2]

    Returns
    -------
    (6,) array [m/s^2, rad/s^2]
    """
    J = np.asarray(inertia, dtype=np.float64).reshape(3, 3)
    out = np.empty(6)
    body_accelerations(np.asarray(vel, dtype=np.float64), np.asarray(force, dtype=np.float64),
                       np.asarray(moment, dtype=np.float64), float(mass), J.ravel().copy(),
                       np.linalg.inv(J).ravel().copy(), out)
    return out


def rotation(phi: float, theta: float, psi: float) -> np.ndarray:
    """Body-to-road rotation matrix (eq. 4.62) as a new (3, 3) array [-]."""
    out = np.empty((3, 3))
    rotation_matrix(float(phi), float(theta), float(psi), out)
    return out
