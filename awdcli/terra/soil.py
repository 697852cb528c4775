"""Soil laws: pressure-sinkage, shear strength and shear stress-displacement (thesis 3.1).

Every function here works on scalars inside compiled code and, through numpy broadcasting,
on arrays (``bekker_pressure(z_array, ...)``).  All quantities are SI:

* pressure, stress, cohesion [Pa]; sinkage, plate width, shear displacement [m];
* ``kc`` [N/m^(n+1)], ``kphi`` [N/m^(n+2)]; friction angle [rad]; soil stiffness [N/m^3].

Readings of the OCR text
------------------------
* eq. 3.10 (Wong / Preston-Thomas humped law) is printed garbled; the form used is the one
  published by Wong (Theory of Ground Vehicles, "hump" law)::

      tau = tau_max * K_r * (1 + (1/(K_r (1 - 1/e)) - 1) * exp(1 - j/K_w)) * (1 - exp(-j/K_w))

  with ``K_w`` the shear displacement at the peak and ``K_r`` the residual-to-peak ratio.
  It passes through ``tau_max`` at ``j = K_w`` (the hump's true maximum lies close to it,
  e.g. 0.95 K_w and 0.1 % above tau_max for K_r = 0.6) and tends to ``K_r * tau_max``.
* eq. 3.52 is read as ``tau_max = min(c + p tan(phi), mu * p)`` (Mohr-Coulomb limited by the
  tyre-soil adhesion of eq. 3.51).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from awdcli.kernels import kernel

#: shear law selectors (``SoilParams.shear_law``)
SHEAR_JANOSI_HANAMOTO = 0
SHEAR_WONG_HUMPED = 1
#: pressure-sinkage law selectors (``SoilParams.sinkage_law``)
SINKAGE_BEKKER = 0
SINKAGE_REECE = 1

_E_FACTOR = 1.0 - math.exp(-1.0)


@kernel
def bekker_modulus(b: float, kc: float, kphi: float) -> float:
    """Combined Bekker modulus ``k = kc/b + kphi`` [N/m^(n+2)] for a plate/tyre of width ``b`` [m]."""
    return kc / b + kphi  # eq. 3.1


@kernel
def sinkage_modulus(b: float, law: int, kc: float, kphi: float, k1: float, k2: float,
                    n: float) -> float:
    """Modulus k [N/m^(n+2)] of p = k z^n for a plate/tyre of width ``b`` [m].

    ``law`` :data:`SINKAGE_BEKKER`: ``k = kc/b + kphi`` (eq. 3.1; ``kc`` [N/m^(n+1)], ``kphi``
    [N/m^(n+2)]); :data:`SINKAGE_REECE`: Reece's ``p = (k1 + k2 b) (z/b)^n``, so
    ``k = (k1 + k2 b) / b^n`` (``k1`` [Pa], ``k2`` [N/m^3]).
    """
    if law == SINKAGE_REECE:
        return (k1 + k2 * b) / b ** n  # Reece (1965)
    return kc / b + kphi  # eq. 3.1


@numba.vectorize(["float64(float64, float64, float64, float64, float64)"], cache=True)
def bekker_pressure(z, b, kc, kphi, n):
    """Bekker pressure-sinkage law p = (kc/b + kphi) z^n (eq. 3.1).

    Parameters
    ----------
    z : sinkage [m] (negative values give zero pressure)
    b : smaller plate dimension (tyre width) [m]
    kc : cohesive modulus [N/m^(n+1)]
    kphi : frictional modulus [N/m^(n+2)]
    n : sinkage exponent [-]

    Returns
    -------
    pressure [Pa]
    """
    if z <= 0.0:
        return 0.0
    return (kc / b + kphi) * z ** n  # eq. 3.1


@numba.vectorize(["float64(float64, float64, float64, float64, float64)"], cache=True)
def bekker_sinkage(p, b, kc, kphi, n):
    """Inverse of eq. 3.1: plate sinkage [m] under pressure ``p`` [Pa]."""
    if p <= 0.0:
        return 0.0
    return (p / (kc / b + kphi)) ** (1.0 / n)  # eq. 3.1 inverted


@numba.vectorize(["float64(float64, float64, float64)"], cache=True)
def mohr_coulomb_strength(p, c, phi):
    """Mohr-Coulomb shear strength tau_max = c + p tan(phi) [Pa] (eq. 3.8).

    ``p`` normal pressure [Pa], ``c`` cohesion [Pa], ``phi`` friction angle [rad].
    """
    if p < 0.0:
        p = 0.0
    return c + p * math.tan(phi)  # eq. 3.8


@numba.vectorize(["float64(float64, float64, float64, float64)"], cache=True)
def limited_shear_strength(p, c, phi, mu):
    """Shear strength limited by tyre-soil adhesion (eq. 3.51-3.52) [Pa].

    ``mu`` is the tyre-soil friction coefficient [-]; ``mu <= 0`` disables the limit.
    """
    if p < 0.0:
        p = 0.0
    t_mc = c + p * math.tan(phi)  # eq. 3.8
    if mu <= 0.0:
        return t_mc
    t_ad = mu * p  # eq. 3.51
    return t_mc if t_mc < t_ad else t_ad  # eq. 3.52


@kernel
def _shear_factor(j: float, k: float, law: int, kr: float, kw: float) -> float:
    """Shear mobilisation factor tau/tau_max for displacement magnitude j >= 0 [m]."""
    if law == SHEAR_WONG_HUMPED:
        r = j / kw
        return kr * (1.0 + (1.0 / (kr * _E_FACTOR) - 1.0) * math.exp(1.0 - r)) * (
            1.0 - math.exp(-r)
        )  # eq. 3.10
    return 1.0 - math.exp(-j / k)  # eq. 3.9


@kernel
def signed_shear(j: float, tau_max: float, k: float, law: int, kr: float, kw: float) -> float:
    """Shear stress [Pa] at signed shear displacement ``j`` [m] (odd in ``j``).

    ``tau_max`` shear strength [Pa]; ``law``, ``k`` [m], ``kr`` [-], ``kw`` [m] as
    :func:`_shear_factor` (eq. 3.9 / 3.10).
    """
    s = 1.0 if j >= 0.0 else -1.0
    return s * tau_max * _shear_factor(abs(j), k, law, kr, kw)


@numba.vectorize(["float64(float64, float64, float64)"], cache=True)
def janosi_hanamoto(j, tau_max, k):
    """Janosi-Hanamoto shear stress tau = tau_max (1 - exp(-|j|/K)) sign(j) [Pa] (eq. 3.9).

    ``j`` shear displacement [m], ``tau_max`` shear strength [Pa], ``k`` shear modulus K [m].
    """
    return signed_shear(j, tau_max, k, SHEAR_JANOSI_HANAMOTO, 0.0, k)  # eq. 3.9


@numba.vectorize(["float64(float64, float64, float64, float64)"], cache=True)
def wong_humped(j, tau_max, kr, kw):
    """Wong / Preston-Thomas humped shear law (eq. 3.10) [Pa].

    ``j`` shear displacement [m], ``tau_max`` peak shear strength [Pa], ``kr`` residual/peak
    ratio [-], ``kw`` displacement at the peak [m].  Odd in ``j``.
    """
    return signed_shear(j, tau_max, kw, SHEAR_WONG_HUMPED, kr, kw)  # eq. 3.10


@numba.vectorize(["float64(float64, float64)"], cache=True)
def elastic_pressure(z_el, cb):
    """Elastic soil pressure p = C_B z_el [Pa] (eq. 3.18); ``cb`` [N/m^3], ``z_el`` [m]."""
    if z_el <= 0.0:
        return 0.0
    return cb * z_el  # eq. 3.18


@numba.vectorize(["float64(float64, float64)"], cache=True)
def elastic_rebound(p_max, cb):
    """Elastic rebound z_el,out = p_max / C_B [m] after unloading from ``p_max`` [Pa] (eq. 3.19)."""
    if p_max <= 0.0:
        return 0.0
    return p_max / cb  # eq. 3.19


@kernel
def loading_pressure(z: float, k: float, n: float, cb: float, z_rut: float, p_pre: float,
                     z_shift: float) -> float:
    """Pressure [Pa] at depth ``z`` [m] below the undisturbed surface while the soil is loaded.

    Repetitive loading after Wong (eq. 3.17-3.21): below the rut bottom ``z_rut`` the soil
    first reloads elastically with stiffness ``cb`` (eq. 3.18, 3.20) until the
    pre-compaction pressure ``p_pre`` is reached, then deforms plastically along the Bekker
    curve shifted by ``z_shift`` (eq. 3.1, 3.31).  On virgin soil ``z_rut = p_pre = z_shift = 0``
    and this is plain eq. 3.1.
    """
    d = z - z_rut
    if d <= 0.0:
        return 0.0
    if p_pre > 0.0:
        pe = cb * d  # eq. 3.20
        if pe <= p_pre:
            return pe
    zp = z - z_shift
    if zp <= 0.0:
        return 0.0
    return k * zp ** n  # eq. 3.1 / 3.31


@kernel
def plastic_shift(k: float, n: float, cb: float, z_rut: float, p_pre: float) -> float:
    """Depth offset [m] of the plastic branch so that it continues the elastic reloading line.

    Solves k (z_rut + p_pre/cb - z_shift)^n = p_pre (continuity of eq. 3.20 and 3.31).
    """
    if p_pre <= 0.0:
        return 0.0
    return z_rut + p_pre / cb - (p_pre / k) ** (1.0 / n)


def shear_stress(j, p, c, phi, k, law=SHEAR_JANOSI_HANAMOTO, kr=0.5, kw=None, mu=0.0):
    """Vectorised shear stress [Pa] for shear displacement ``j`` [m] at pressure ``p`` [Pa].

    ``law`` is :data:`SHEAR_JANOSI_HANAMOTO` (eq. 3.9) or :data:`SHEAR_WONG_HUMPED` (eq. 3.10);
    strength from eq. 3.8, or eq. 3.52 when ``mu > 0``.
    """
    tau_max = limited_shear_strength(np.asarray(p, dtype=float), float(c), float(phi), float(mu))
    if law == SHEAR_WONG_HUMPED:
        return wong_humped(np.asarray(j, dtype=float), tau_max, float(kr),
                           float(k if kw is None else kw))
    return janosi_hanamoto(np.asarray(j, dtype=float), tau_max, float(k))
