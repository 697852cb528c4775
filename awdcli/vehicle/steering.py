"""Ackermann steering with a proportion of Ackermann (thesis 4.2.7, eq. 4.66-4.77).

Gillespie's geometry: for a mean road-wheel angle ``delta_0 = L / R`` the exact Ackermann
angles are ``tan(delta_o) = L / (R + t/2)`` (outer wheel) and ``tan(delta_i) = L / (R - t/2)``
(inner), eq. 4.66-4.71, i.e. ``cot(delta_o) - cot(delta_i) = t / L``.  The thesis linearises
them by the binomial series (eq. 4.72-4.75) and scales the correction with the proportion of
Ackermann ``P_A`` (eq. 4.76):

``delta_outer = delta_0 (1 - P_A t / (2 L) |delta_0|)``,
``delta_inner = delta_0 (1 + P_A t / (2 L) |delta_0|)``.

Reading in ISO axes: positive steer turns left, so the left front wheel is the inner one for
``delta_0 > 0``.  With the signed angle both cases are one formula,
``delta_FL = delta_0 + k delta_0^2`` and ``delta_FR = delta_0 - k delta_0^2`` with
``k = P_A t_f / (2 L)``; the mean of the two is exactly ``delta_0``.  The rear wheels do not
steer (eq. 4.77).  ``P_A = 0`` is parallel steer, ``P_A = 1`` full (linearised) Ackermann,
``P_A < 0`` anti-Ackermann.
"""

from __future__ import annotations

import numpy as np

from awdcli.errors import InputError
from awdcli.kernels import kernel


@kernel
def road_wheel_angles(delta0, track_front, wheelbase, proportion, out):
    """Road-wheel angles of the four wheels from the mean steer angle (eq. 4.76-4.77).

    Parameters
    ----------
    delta0 : mean front road-wheel angle, positive left [rad]
    track_front : front track t [m]
    wheelbase : L [m]
    proportion : proportion of Ackermann P_A [-]
    out : (4,) filled with FL, FR, RL, RR angles [rad]
    """
    k = proportion * track_front / (2.0 * wheelbase)
    # eq. 4.76: delta_1,2 = delta_0 (1 -/+ P_A t / (2 L) delta_0), ISO signs
    out[0] = delta0 + k * delta0 * delta0
    out[1] = delta0 - k * delta0 * delta0
    # eq. 4.77: no rear steer
    out[2] = 0.0
    out[3] = 0.0


def largest_wheel_angle(delta0, track_front, wheelbase, proportion):
    """Largest road-wheel angle magnitude [rad] for mean angles ``delta0`` [rad] (eq. 4.76).

    ``|delta_0| + |P_A| t / (2 L) delta_0^2``: the inner wheel's angle (the outer one's for
    anti-Ackermann).  The steering lock of the vehicle file bounds this angle, not the mean.
    """
    d = np.asarray(delta0, dtype=np.float64)
    return np.abs(d) + abs(proportion) * track_front / (2.0 * wheelbase) * d * d  # eq. 4.76


def steer_angles(delta0, params) -> np.ndarray:
    """Road-wheel angles FL, FR, RL, RR [rad] for mean steer angles ``delta0`` [rad].

    Parameters
    ----------
    delta0 : float or array, mean road-wheel angle [rad]
    params : VehicleParams

    Returns
    -------
    (..., 4) array [rad]

    Raises
    ------
    InputError
        If an angle is not finite or a road wheel's angle exceeds the steering lock
        ``max_steer_rad``.
    """
    d = np.asarray(delta0, dtype=np.float64)
    if not np.all(np.isfinite(d)):
        raise InputError("steer angle must be finite", field="steer")
    wheel = largest_wheel_angle(d, params.track_front_m, params.wheelbase_m, params.ackermann_proportion)
    if np.any(wheel > params.max_steer_rad * (1 + 1e-12)):
        j = int(np.argmax(wheel))
        raise InputError(
            f"steer angle {np.degrees(np.abs(d.ravel()[j])):.3g} deg (road wheel "
            f"{np.degrees(wheel.ravel()[j]):.3g} deg) beyond lock "
            f"{np.degrees(params.max_steer_rad):.3g} deg", field="steer")
    flat = d.ravel()
    out = np.empty((flat.size, 4))
    row = np.empty(4)
    for j, val in enumerate(flat):
        road_wheel_angles(float(val), params.track_front_m, params.wheelbase_m,
                          params.ackermann_proportion, row)
        out[j] = row
    return out.reshape(d.shape + (4,))


def exact_ackermann(delta0: float, track: float, wheelbase: float) -> tuple[float, float]:
    """Exact Ackermann (left, right) angles [rad] for a mean angle ``delta0 = L/R`` [rad].

    Gillespie's geometry (eq. 4.66-4.67) with the turn centre on the rear-axle line at the
    radius ``R = L / tan(delta0)`` from the vehicle centre line.
    """
    if delta0 == 0:
        return 0.0, 0.0
    R = wheelbase / np.tan(abs(delta0))
    inner = np.arctan(wheelbase / (R - track / 2))
    outer = np.arctan(wheelbase / (R + track / 2))
    s = np.sign(delta0)
    return (s * inner, s * outer) if delta0 > 0 else (s * outer, s * inner)
