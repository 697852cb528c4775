"""Bulk pressure inside the housing: gas phase, then liquid phase (thesis 5.4.2.1-5.4.2.2).

At filling (temperature ``T_f``, pressure ``p_f``) the housing void ``V_h`` holds the fluid
``V_f = C_f V_h`` (eq. 5.69) and air ``V_a0 = (1 - C_f) V_h``.  At a core temperature T
(fluid and air at the same temperature, first assumption of 5.4.2.1):

* free fluid volume ``V_ff = V_f (1 + beta (T - T_f))`` as eq. 5.68 and 5.70 write it
  (``UnitParams.linear_expansion``, the default; otherwise ``V_f exp(beta (T - T_f))``, the
  integral of ``dV = beta V dT``); housing ``V_h(T) = V_h (1 + beta_h (T - T_f))`` (eq. 5.71);
* the fluid is compressed by the gauge pressure ``p' = p - p_f`` with bulk modulus K
  (eq. 5.67): ``V_fl = V_ff (1 - p' / K)``;
* the air fills what is left, ``V_a = V_h(T) - V_fl``, as an ideal gas
  ``p V_a = p_f V_a0 T / T_f`` (eq. 5.64).

Both conditions together give one quadratic in ``p'`` with a single positive root, solved
in a cancellation-free form.  While air voids remain, the air's compressibility dominates
and the pressure rises slowly (gas phase, eq. 5.64-5.66); once the expanded fluid fills
the voids the air volume collapses to almost nothing and the pressure follows the liquid
law ``p' = K (V_ff - V_h) / V_ff`` (eq. 5.72) with a sharp rise.  One formula covers both
phases, so the pressure is continuous and ``V_a + V_fl = V_h(T)`` holds exactly (volume is
conserved through the transition).
"""

from __future__ import annotations

import math


from awdcli.kernels import kernel
from awdcli.visco.params import UnitParams


@kernel
def free_volumes(temp_K, p: UnitParams):
    """Uncompressed fluid volume and housing void volume at a core temperature ``temp_K`` [K].

    Returns ``(V_ff, V_h(T))`` [m^3]: ``V_f (1 + beta (T - T_f))`` (eq. 5.68, 5.70; or
    ``V_f exp(beta (T - T_f))`` without ``p.linear_expansion``) and
    ``V_h (1 + beta_h (T - T_f))`` (eq. 5.71).
    """
    dT = temp_K - p.fill_temp_K
    if p.linear_expansion:
        v_ff = p.fluid_volume_m3 * (1.0 + p.fluid.expansion_1pK * dT)  # eq. 5.68, 5.70
    else:
        v_ff = p.fluid_volume_m3 * math.exp(p.fluid.expansion_1pK * dT)  # integral of eq. 5.66
    v_h = p.void_volume_m3 * (1.0 + p.housing_expansion_1pK * dT)  # eq. 5.71
    return v_ff, v_h


@kernel
def free_void_fraction(temp_K, p: UnitParams):
    """Housing void the uncompressed fluid leaves, over the housing void volume [-].

    ``(V_h(T) - V_ff(T)) / V_h(T)`` with the volumes of :func:`free_volumes`: positive while
    the expanded fluid leaves air voids (gas phase), zero at the void-filling temperature of
    :func:`fill_temperature_K` and negative above it, where "the volume of silicone fluid has
    expanded to fully fill the voids" and the bulk pressure follows the liquid law (thesis
    lines 6619-6621, eq. 5.72).  Unlike the air volume fraction of :func:`bulk_state` (the
    compressed air, which never reaches zero) it changes sign at the filling.
    """
    v_ff, v_h = free_volumes(temp_K, p)
    return (v_h - v_ff) / v_h


@kernel
def bulk_state(temp_K, p: UnitParams):
    """Bulk pressure and air volume at a core temperature.

    Parameters
    ----------
    temp_K : float
        Core (fluid and air) temperature [K].
    p : UnitParams

    Returns
    -------
    pressure_Pa : float
        Absolute bulk pressure [Pa].
    air_volume_m3 : float
        Air volume [m^3].
    fluid_volume_m3 : float
        Compressed fluid volume [m^3].
    housing_volume_m3 : float
        Housing void volume at this temperature [m^3].
    """
    v_ff, v_h = free_volumes(temp_K, p)
    p0 = p.fill_pressure_Pa
    c_gas = p0 * (p.void_volume_m3 - p.fluid_volume_m3) * temp_K / p.fill_temp_K  # eq. 5.64
    d = v_h - v_ff  # free void left by the expanded, uncompressed fluid
    e = v_ff / p.fluid.bulk_modulus_Pa  # eq. 5.67: dV/dp of the fluid
    # (p0 + g)(d + e g) = c_gas  ->  e g^2 + (d + e p0) g + (p0 d - c_gas) = 0
    b = d + e * p0
    c = p0 * d - c_gas
    disc = math.sqrt(b * b - 4.0 * e * c)
    if b >= 0.0:
        g = -2.0 * c / (b + disc)
    else:
        g = (-b + disc) / (2.0 * e)
    v_fl = v_ff * (1.0 - g / p.fluid.bulk_modulus_Pa)
    return p0 + g, v_h - v_fl, v_fl, v_h


@kernel
def liquid_pressure_rise(temp_K, p: UnitParams):
    """Pressure rise of the liquid phase alone, eq. 5.72 (no air left).

    The fluid's expansion is that of :func:`free_volumes` (eq. 5.70's ``1 + beta dT`` by
    default).

    Parameters
    ----------
    temp_K : float
        Core temperature [K].
    p : UnitParams

    Returns
    -------
    float
        ``K (C_f (1 + beta dT) - (1 + beta_h dT)) / (C_f (1 + beta dT))`` [Pa]
        (negative while voids remain).
    """
    v_ff, v_h = free_volumes(temp_K, p)
    # eq. 5.72, numerator and denominator multiplied by V_h
    return p.fluid.bulk_modulus_Pa * (v_ff - v_h) / v_ff


def fill_temperature_K(p: UnitParams) -> float:
    """Core temperature at which the free fluid just fills the housing void [K] (the zero of
    :func:`free_void_fraction`; with eq. 5.70 ``T_f + (1 - C_f) / (C_f beta - beta_h)``)."""
    lo, hi = p.fill_temp_K, p.fill_temp_K + 2000.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        v_ff, v_h = free_volumes(mid, p)
        if v_ff < v_h:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
