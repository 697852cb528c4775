"""Vectorised Python wrappers around the compiled tyre-soil kernels.

``evaluate_load`` and ``evaluate_position`` broadcast their array arguments and return a
2-D array (one row per operating point, columns of :mod:`awdcli.terra.columns`).
"""

from __future__ import annotations

import numpy as np

from awdcli.kernels import kernel
from awdcli.terra.columns import N_OUT
from awdcli.terra.contact import wheel_load, wheel_position
from awdcli.terra.params import SoilParams, TerraOptions, TyreParams


@kernel
def _loop_load(fz, vx, vy, om, rd, rp, rn, soil, tyre, opts, out):
    """:func:`wheel_load` over flat arrays (load [N], hub velocity [m/s], spin [rad/s], rut)."""
    for m in range(fz.shape[0]):
        wheel_load(fz[m], vx[m], vy[m], om[m], rd[m], rp[m], rn[m], soil, tyre, opts, out[m])


@kernel
def _loop_position(pen, rate, vx, vy, om, rd, rp, rn, soil, tyre, opts, out):
    """:func:`wheel_position` over flat arrays (penetration [m], its rate [m/s], ...)."""
    for m in range(pen.shape[0]):
        wheel_position(pen[m], rate[m], vx[m], vy[m], om[m], rd[m], rp[m], rn[m], soil, tyre,
                       opts, out[m])


def _flat(*arrays):
    """Broadcast shape and contiguous 1-D float64 copies of ``arrays`` (units unchanged)."""
    b = np.broadcast_arrays(*[np.asarray(a, dtype=np.float64) for a in arrays])
    shape = b[0].shape
    return shape, [np.ascontiguousarray(x.ravel()) for x in b]


def evaluate_load(fz_n, vx_mps, vy_mps, omega_radps, soil: SoilParams, tyre: TyreParams,
                  opts: TerraOptions, rut_depth_m=0.0, rut_pressure_pa=0.0,
                  rut_passes=0.0) -> np.ndarray:
    """Load-driven evaluation; returns an array of shape ``broadcast_shape + (N_OUT,)``.

    ``fz_n`` load [N], ``vx_mps``/``vy_mps`` hub velocity [m/s], ``omega_radps`` spin
    [rad/s], rut state of the wheel ahead (depth [m], pressure [Pa], passes [-]).
    """
    shape, (fz, vx, vy, om, rd, rp, rn) = _flat(fz_n, vx_mps, vy_mps, omega_radps, rut_depth_m,
                                                rut_pressure_pa, rut_passes)
    out = np.zeros((fz.shape[0], N_OUT))
    _loop_load(fz, vx, vy, om, rd, rp, rn, soil, tyre, opts, out)
    return out.reshape(shape + (N_OUT,))


def evaluate_position(pen_m, pen_rate_mps, vx_mps, vy_mps, omega_radps, soil: SoilParams,
                      tyre: TyreParams, opts: TerraOptions, rut_depth_m=0.0,
                      rut_pressure_pa=0.0, rut_passes=0.0) -> np.ndarray:
    """Position-driven evaluation (hub penetration [m] and its rate [m/s] given)."""
    shape, (pen, rate, vx, vy, om, rd, rp, rn) = _flat(
        pen_m, pen_rate_mps, vx_mps, vy_mps, omega_radps, rut_depth_m, rut_pressure_pa,
        rut_passes)
    out = np.zeros((pen.shape[0], N_OUT))
    _loop_position(pen, rate, vx, vy, om, rd, rp, rn, soil, tyre, opts, out)
    return out.reshape(shape + (N_OUT,))


def operating_point(slip: float, slip_angle_rad: float, speed_mps: float, r_d: float):
    """Hub velocity (vx, vy) [m/s] and spin [rad/s] that realise a slip and a slip angle.

    Driven (``slip >= 0``): the tread speed ``omega r_d`` is ``speed_mps`` and the hub moves
    at ``(1 - i) speed_mps`` (eq. 3.37 inverted; slip 1 is a wheel spinning in place).
    Braked (``slip < 0``): the hub moves at ``speed_mps`` and ``omega r_d = (1 + i) vx``
    (slip -1 is a locked wheel).  The hub velocity points ``slip_angle_rad`` away from the
    wheel heading, to the right for a positive angle (positive lateral force).
    """
    i = float(slip)
    if i >= 0.0:
        v = (1.0 - i) * speed_mps
        vx = v * np.cos(slip_angle_rad)
        return vx, -v * np.sin(slip_angle_rad), vx / (1.0 - i) / r_d if i < 1.0 else \
            speed_mps / r_d
    vx = speed_mps * np.cos(slip_angle_rad)
    return vx, -speed_mps * np.sin(slip_angle_rad), (1.0 + i) * vx / r_d
