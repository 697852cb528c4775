"""Longitudinal slip of a wheel (eq. 3.37), regularised at standstill."""

from __future__ import annotations

import numba

from awdcli.kernels import kernel


@kernel
def slip_state(vx: float, omega: float, r_d: float, v_eps: float) -> tuple[float, float]:
    """Direction of travel (+1 forward, -1 reverse) and slip in [-1, 1] (eq. 3.37).

    ``vx`` hub speed [m/s], ``omega`` spin speed [rad/s], ``r_d`` rolling radius [m],
    ``v_eps`` [m/s] a floor on the denominators so that slip is finite and continuous at
    rest.  Driven (``omega r_d >= V``): ``i = (omega r_d - V) / (omega r_d)``; braked:
    ``i = (omega r_d - V) / V``; pushed and pulled wheels are not distinguished.
    """
    direction = 1.0 if vx + omega * r_d >= 0.0 else -1.0
    v = direction * vx
    w = direction * omega * r_d
    if w >= v:
        i = (w - v) / max(w, v_eps)  # eq. 3.37, driven
    else:
        i = (w - v) / max(v, v_eps)  # eq. 3.37, braked
    if i > 1.0:
        i = 1.0
    elif i < -1.0:
        i = -1.0
    return direction, i


@numba.vectorize(["float64(float64, float64, float64)"], cache=True)
def slip_ratio(vx, omega, r_d):
    """Vectorised slip (eq. 3.37) [-] from hub speed [m/s], spin [rad/s] and radius [m]."""
    return slip_state(vx, omega, r_d, 1e-9)[1]
