"""Rheology of silicone (PDMS) fluids: viscosity vs temperature and shear rate, density.

Thesis section 5.2 (eq. 5.1-5.5) and appendix A.2 (fluid tables). Everything here is SI:
kinematic viscosity [m^2/s], shear rate [1/s], temperature [K], density [kg/m^3].

Model
-----
Zero-shear ("nominal") kinematic viscosity at temperature T, from the nominal viscosity
``nu0`` given at the nominal temperature ``T0 = 298.15 K`` (25 C), by one of two laws:

* ``LAW_LOGLOG`` -- the one-constant log-log law, eq. 5.1::

      log10(nu_T / nu_u) = log10(nu0 / nu_u) * 10 ** (-A * log10(T / T0))
                         = log10(nu0 / nu_u) * (T / T0) ** (-A)

  Reading (the OCR of eq. 5.1 and of eq. 2.23 is broken): this is the classic log-log
  (Walther / ASTM D341 type) form ``log log nu = a - A log T`` written relative to the
  nominal state; the OCR's "- 10" is a product with a power of ten.  The viscosity unit
  ``nu_u`` is 1 kcSt = 1e-3 m^2/s (the thesis quotes silicone viscosities in kcSt, e.g.
  "30 K", "nu0 = 80 kcSt") and T is absolute [K].  The table gives A > 0 (LSD II: 1.37);
  the prose's "A = -1.37" is the sign of the exponent.  With this reading the appendix
  constants give nu(150 C)/nu(25 C) of 0.20 (VC, A=1.84, 30 kcSt), 0.19 (LSD II, 1.37,
  80 kcSt), 0.17 (LSD I and fluid B, 1.4, 100 kcSt), 0.15 (fluid A, 0.92, 1000 kcSt),
  0.26 (fluid C, 2.5, 10 kcSt), the size of the Dow Corning law's 0.19, and a
  viscosity-temperature coefficient ``1 - nu(98.9 C)/nu(37.8 C)`` of 0.53-0.64, right for
  PDMS (readings with nu in cSt or T in C give ratios of 0.01 or 0.6 instead).  The law is
  degenerate for ``nu0 <= 1 kcSt`` (log10 <= 0: the viscosity would not fall with
  temperature), consistent with the thesis giving no constant ("Table") for fluid D
  (1 kcSt); use the Dow Corning law there.  :func:`make_fluid` refuses the log-log law for
  such fluids.

* ``LAW_DOW_CORNING`` -- the Dow Corning (1962) law, eq. 5.2.  The thesis prints
  ``log10(nu_T) = (722.5 + 0.000032 nu0)/T + 1.004 log10(nu0) - 2.447`` (nu in cSt,
  T in K).  Taken literally it does not return nu0 at 25 C (+1 % at 80 kcSt, +28 % at
  1000 kcSt), contradicting the definition of nu0 as the viscosity at 25 C.  Reading used
  here: keep the thesis's viscosity-dependent slope and normalise at T0::

      log10(nu_T) = log10(nu0) + (722.5 + 3.2e-5 * nu0[cSt]) * (1/T - 1/T0)

  (the commonly published form has the constant slope 763.1 K; the ratio
  nu(150 C)/nu(25 C) is 0.19 here and 0.175 with 763.1 K, at 80 kcSt).

  A fluid may instead declare its own slope ``B`` (``dow_corning_slope_K``, fitted from
  rheometer data by ``awdcli fit-rheology``): ``log10(nu_T) = log10(nu0) + B (1/T - 1/T0)``.
  ``dow_corning_slope_K = 0`` in :class:`FluidParams` means the thesis's slope above.

Shear-rate dependence (Tung and Linden 1985), eq. 5.3/5.4, with slope ``m < 0``
(pseudo-plastic) and critical shear rate ``gc``.  Reading (the OCR of eq. 5.3/5.4 is
broken): ``mu/mu_T = (1 + gamma/gc)^m``, the form whose log-log asymptotes meet at ``gc``
as the definition of the critical shear rate (fig. 5.5) requires, and which becomes
eq. 5.5 for ``gamma >> gc``; divided by the density it is eq. 5.4::

      nu(gamma, T) = nu_T * (1 + |gamma| / gc_T) ** m        # eq. 5.4
      nu(gamma, T) ~ nu_T * (|gamma| / gc_T) ** m  (gamma >> gc)   # eq. 5.5

This has the two asymptotes of fig. 5.5: the horizontal line through nu_T and the line BC
of slope m through (gc, nu_T) on log axes.  ``-1 < m <= 0`` keeps the shear stress
``rho nu gamma`` increasing with shear rate; ``m = 0`` is Newtonian.

The critical shear rate is the table value (measured at 25 C) at every temperature unless
``shift_critical_rate`` is set: then it follows time-temperature superposition,
``gc_T = gc * nu0 / nu_T`` (the same curve shifted along the shear-rate axis), which makes
the drop of apparent viscosity "more pronounced at the lower range of temperatures" as the
rheometer tests of section 5.5 report.

Density and thermal expansion: the fluid volume grows as ``dV = beta V dT`` (the
assumption used for the bulk pressure, eq. 5.64-5.66), integrated exactly:
``V_T = V_0 exp(beta (T - T0))`` and ``rho_T = rho0 exp(-beta (T - T0))``.

The reference temperature ``T0`` is a parameter (``ref_temp_K``, 298.15 K in the thesis and
by default).  Kernels are compiled scalar functions (:data:`awdcli.kernels.kernel`) taking a
:class:`FluidParams` tuple; the ``*_array`` wrappers broadcast numpy arrays;
:func:`from_config` builds the tuple from a fluid file.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from awdcli.kernels import allocating_kernel, kernel


T_NOMINAL_K = 298.15
"""Nominal temperature of the nominal viscosity and density, 25 C [K]."""

KCST_M2PS = 1.0e-3
"""1 kcSt in [m^2/s]: the viscosity unit of the log-log law eq. 5.1."""

CST_M2PS = 1.0e-6
"""1 cSt in [m^2/s]."""

DOW_CORNING_SLOPE_K = 722.5
"""Slope constant of eq. 5.2 [K]."""

DOW_CORNING_SLOPE_PER_CST_K = 0.000032
"""Viscosity dependence of the slope of eq. 5.2 [K/cSt]."""

LAW_LOGLOG = 0
"""Temperature law index: one-constant log-log law, eq. 5.1."""

LAW_DOW_CORNING = 1
"""Temperature law index: Dow Corning law, eq. 5.2."""

TEMPERATURE_LAWS = {"log_log": LAW_LOGLOG, "dow_corning": LAW_DOW_CORNING}
"""Law names used in fluid files and on the command line -> law index."""


class FluidParams(NamedTuple):
    """Silicone fluid properties, SI (appendix A.2, "Fluid rheology").

    Attributes
    ----------
    nu0_m2ps : float
        Nominal kinematic viscosity at 25 C and zero shear rate [m^2/s].
    shear_rate_crit_1ps : float
        Critical shear rate of eq. 5.4 at 25 C [1/s].
    slope_m : float
        Slope of the viscosity-shear rate curve at high shear rates, -1 < m <= 0 [-].
    density_kgpm3 : float
        Density at 25 C [kg/m^3].
    expansion_1pK : float
        Volumetric thermal expansion coefficient beta [1/K].
    ref_temp_K : float
        Reference (nominal) temperature T0 of ``nu0``, ``gc`` and the density [K].
    temperature_law : int
        ``LAW_LOGLOG`` or ``LAW_DOW_CORNING``.
    loglog_constant_A : float
        Empirical constant A of eq. 5.1 [-] (unused by the Dow Corning law).
    shift_critical_rate : bool
        Shift the critical shear rate with temperature (time-temperature superposition).
    bulk_modulus_Pa : float
        Bulk modulus of the fluid [Pa].
    conductivity_WpmK : float
        Thermal conductivity [W/(m K)].
    specific_heat_JpkgK : float
        Specific heat [J/(kg K)].
    dow_corning_slope_K : float
        Slope B of the Dow Corning law [K]; 0 selects the thesis's viscosity-dependent
        slope ``722.5 + 3.2e-5 nu0[cSt]`` (eq. 5.2).
    """

    nu0_m2ps: float
    shear_rate_crit_1ps: float
    slope_m: float
    density_kgpm3: float
    expansion_1pK: float
    ref_temp_K: float
    temperature_law: int
    loglog_constant_A: float
    shift_critical_rate: bool
    bulk_modulus_Pa: float
    conductivity_WpmK: float
    specific_heat_JpkgK: float
    dow_corning_slope_K: float


def make_fluid(
    nu0_m2ps: float,
    shear_rate_crit_1ps: float,
    slope_m: float,
    density_kgpm3: float = 976.0,
    expansion_1pK: float = 0.00096,
    ref_temp_K: float = T_NOMINAL_K,
    temperature_law: int | str = LAW_LOGLOG,
    loglog_constant_A: float = 1.37,
    shift_critical_rate: bool = False,
    bulk_modulus_Pa: float = 6.25e8,
    conductivity_WpmK: float = 0.145,
    specific_heat_JpkgK: float = 1444.0,
    dow_corning_slope_K: float | None = None,
) -> FluidParams:
    """Build a checked :class:`FluidParams` (defaults: LSD II fluid of appendix A.2).

    Parameters
    ----------
    nu0_m2ps : float
        Nominal kinematic viscosity at 25 C [m^2/s].
    shear_rate_crit_1ps : float
        Critical shear rate [1/s], > 0.
    slope_m : float
        Slope m [-], -1 < m <= 0.
    density_kgpm3, expansion_1pK, bulk_modulus_Pa, conductivity_WpmK, specific_heat_JpkgK
        See :class:`FluidParams` [kg/m^3], [1/K], [Pa], [W/(m K)], [J/(kg K)].
    ref_temp_K : float
        Reference temperature T0 [K] (25 C in the thesis).
    temperature_law : int or str
        ``LAW_LOGLOG`` / ``"log_log"`` or ``LAW_DOW_CORNING`` / ``"dow_corning"``.
    loglog_constant_A : float
        Constant A of eq. 5.1 [-], >= 0.
    shift_critical_rate : bool
        Time-temperature shift of the critical shear rate.
    dow_corning_slope_K : float or None
        Own slope B of the Dow Corning law [K], > 0; None: the thesis's slope (eq. 5.2).

    Returns
    -------
    FluidParams

    Raises
    ------
    ValueError
        For a non-physical value (message names the field).
    """
    if isinstance(temperature_law, str):
        if temperature_law not in TEMPERATURE_LAWS:
            raise ValueError(
                f"temperature_law: unknown law {temperature_law!r} "
                f"(expected one of {', '.join(TEMPERATURE_LAWS)})"
            )
        temperature_law = TEMPERATURE_LAWS[temperature_law]
    checks = (
        ("nu0_m2ps", nu0_m2ps, nu0_m2ps > 0.0, "must be > 0"),
        ("shear_rate_crit_1ps", shear_rate_crit_1ps, shear_rate_crit_1ps > 0.0, "must be > 0"),
        ("slope_m", slope_m, -1.0 < slope_m <= 0.0, "must be in (-1, 0]"),
        ("density_kgpm3", density_kgpm3, density_kgpm3 > 0.0, "must be > 0"),
        ("expansion_1pK", expansion_1pK, 0.0 <= expansion_1pK < 0.01, "must be in [0, 0.01)"),
        ("ref_temp_K", ref_temp_K, ref_temp_K > 0.0, "must be > 0"),
        ("loglog_constant_A", loglog_constant_A, loglog_constant_A >= 0.0, "must be >= 0"),
        ("bulk_modulus_Pa", bulk_modulus_Pa, bulk_modulus_Pa > 0.0, "must be > 0"),
        ("conductivity_WpmK", conductivity_WpmK, conductivity_WpmK > 0.0, "must be > 0"),
        ("specific_heat_JpkgK", specific_heat_JpkgK, specific_heat_JpkgK > 0.0, "must be > 0"),
        ("dow_corning_slope_K", dow_corning_slope_K,
         dow_corning_slope_K is None or dow_corning_slope_K > 0.0, "must be > 0"),
    )
    for name, value, ok, problem in checks:
        if not (ok and (value is None or math.isfinite(float(value)))):
            raise ValueError(f"{name}: {problem}, got {value!r}")
    if temperature_law not in (LAW_LOGLOG, LAW_DOW_CORNING):
        raise ValueError(f"temperature_law: unknown law index {temperature_law!r}")
    if temperature_law == LAW_LOGLOG and nu0_m2ps <= KCST_M2PS:
        raise ValueError(
            f"temperature_law: the log-log law (eq. 5.1) needs nu0 > 1 kcSt (1e-3 m^2/s), "
            f"got {nu0_m2ps!r} m^2/s; use the Dow Corning law"
        )
    return FluidParams(
        float(nu0_m2ps),
        float(shear_rate_crit_1ps),
        float(slope_m),
        float(density_kgpm3),
        float(expansion_1pK),
        float(ref_temp_K),
        int(temperature_law),
        float(loglog_constant_A),
        bool(shift_critical_rate),
        float(bulk_modulus_Pa),
        float(conductivity_WpmK),
        float(specific_heat_JpkgK),
        0.0 if dow_corning_slope_K is None else float(dow_corning_slope_K),
    )


def from_config(fluid, shift_critical_rate: bool = False) -> FluidParams:
    """Build :class:`FluidParams` from a :class:`awdcli.config.schemas.fluid.FluidConfig`.

    Parameters
    ----------
    fluid : FluidConfig
        Validated fluid configuration (SI fields).
    shift_critical_rate : bool
        Time-temperature shift of the critical shear rate (see module docstring).

    Returns
    -------
    FluidParams

    Raises
    ------
    ValueError
        As :func:`make_fluid` (e.g. the log-log law for a fluid of 1 kcSt or less).
    """
    return make_fluid(
        nu0_m2ps=fluid.nominal_viscosity_m2_per_s,
        shear_rate_crit_1ps=fluid.critical_shear_rate_per_s,
        slope_m=fluid.slope_m,
        density_kgpm3=fluid.density_kg_per_m3,
        expansion_1pK=fluid.thermal_expansion_per_K,
        ref_temp_K=fluid.reference_temperature_K,
        temperature_law=fluid.temperature_law,
        loglog_constant_A=0.0 if fluid.temperature_constant_A is None else fluid.temperature_constant_A,
        shift_critical_rate=shift_critical_rate,
        bulk_modulus_Pa=fluid.bulk_modulus_Pa,
        conductivity_WpmK=fluid.thermal_conductivity_W_per_mK,
        specific_heat_JpkgK=fluid.specific_heat_J_per_kgK,
        dow_corning_slope_K=fluid.dow_corning_slope_K,
    )


# --------------------------------------------------------------------------------------
# scalar kernels
#
# Arguments shared by the kernels below: ``shear_rate_1ps`` shear rate [1/s] (sign kept
# where the result is signed, ignored otherwise), ``temp_K`` fluid temperature [K],
# ``p`` a :class:`FluidParams` tuple.
# --------------------------------------------------------------------------------------


@allocating_kernel  # also on arrays, returning a new one
def nu_loglog(temp_K, nu0_m2ps, loglog_constant_A, ref_temp_K):
    """Zero-shear kinematic viscosity by the one-constant log-log law [m^2/s].

    Works on a float or a float array ``temp_K`` [K]; ``nu0_m2ps`` is the nominal
    viscosity at ``ref_temp_K`` [K] (> 1e-3 m^2/s for a falling curve), ``loglog_constant_A``
    the constant A [-].
    """
    log_nu0 = math.log10(nu0_m2ps / KCST_M2PS)
    # eq. 5.1: log(nu_T) = log(nu_0) * 10^(-A log(T/T0)), nu in kcSt, T in K
    log_nu = log_nu0 * (temp_K / ref_temp_K) ** (-loglog_constant_A)
    return KCST_M2PS * 10.0**log_nu


@kernel
def dow_corning_slope(nu0_m2ps, slope_K):
    """Slope B of the Dow Corning law [K]: ``slope_K`` if > 0, else the thesis's.

    eq. 5.2: ``B = 722.5 + 3.2e-5 nu0`` with ``nu0`` [cSt].
    """
    if slope_K > 0.0:
        return slope_K
    return DOW_CORNING_SLOPE_K + DOW_CORNING_SLOPE_PER_CST_K * (nu0_m2ps / CST_M2PS)


@allocating_kernel  # also on arrays, returning a new one
def nu_dow_corning(temp_K, nu0_m2ps, ref_temp_K, slope_K):
    """Zero-shear kinematic viscosity by the Dow Corning law, normalised at T0 [m^2/s].

    Works on a float or a float array ``temp_K`` [K]; ``nu0_m2ps`` is the nominal
    viscosity at ``ref_temp_K`` [K]; ``slope_K`` the fluid's own slope B [K], or 0 for the
    thesis's (see :func:`dow_corning_slope`).
    """
    b_K = dow_corning_slope(nu0_m2ps, slope_K)
    # eq. 5.2 (normalised so that nu(T0) = nu0): log(nu_T) = log(nu0) + B (1/T - 1/T0)
    return nu0_m2ps * 10.0 ** (b_K * (1.0 / temp_K - 1.0 / ref_temp_K))


@kernel
def nu_zero_shear(temp_K, p):
    """Zero-shear kinematic viscosity at a temperature, by the fluid's law [m^2/s]."""
    if p.temperature_law == LAW_DOW_CORNING:
        return nu_dow_corning(temp_K, p.nu0_m2ps, p.ref_temp_K, p.dow_corning_slope_K)
    return nu_loglog(temp_K, p.nu0_m2ps, p.loglog_constant_A, p.ref_temp_K)


@kernel
def _critical_rate_at(nu_t_m2ps, p):
    """Critical shear rate [1/s] where the zero-shear viscosity is ``nu_t_m2ps`` [m^2/s]."""
    if p.shift_critical_rate:
        return p.shear_rate_crit_1ps * p.nu0_m2ps / nu_t_m2ps
    return p.shear_rate_crit_1ps


@kernel
def critical_shear_rate(temp_K, p):
    """Critical shear rate of eq. 5.4 at a temperature [1/s].

    The 25 C value, or shifted by ``nu0 / nu_T`` when ``p.shift_critical_rate``.
    """
    return _critical_rate_at(nu_zero_shear(temp_K, p), p)


@kernel
def shear_factor(shear_rate_1ps, shear_rate_crit_1ps, slope_m):
    """Tung-Linden shear-thinning factor nu/nu_T, eq. 5.4 [-].

    ``(1 + |gamma| / gc) ** m``, 1 at zero shear; ``shear_rate_crit_1ps`` gc [1/s],
    ``slope_m`` m [-].
    """
    # eq. 5.4 (eq. 5.3 divided by the density)
    return (1.0 + abs(shear_rate_1ps) / shear_rate_crit_1ps) ** slope_m


@kernel
def shear_factor_high_rate(shear_rate_1ps, shear_rate_crit_1ps, slope_m):
    """High-shear-rate asymptote of the shear factor, eq. 5.5 [-].

    ``(|gamma| / gc) ** m`` for ``|gamma| > 0`` [1/s]; gc [1/s], m [-].
    """
    # eq. 5.5: gamma >> gc
    return (abs(shear_rate_1ps) / shear_rate_crit_1ps) ** slope_m


@kernel
def kinematic_viscosity(shear_rate_1ps, temp_K, p):
    """Apparent kinematic viscosity (eq. 5.1/5.2 with 5.4) [m^2/s]."""
    nu_t = nu_zero_shear(temp_K, p)
    return nu_t * shear_factor(shear_rate_1ps, _critical_rate_at(nu_t, p), p.slope_m)


@kernel
def density(temp_K, p):
    """Fluid density ``rho0 * exp(-beta (T - T0))`` [kg/m^3]."""
    # eq. 5.66 integrated: the mass is constant while the volume grows
    return p.density_kgpm3 * math.exp(-p.expansion_1pK * (temp_K - p.ref_temp_K))


@kernel
def volume_ratio(temp_K, p):
    """Fluid volume relative to its volume at T0, ``exp(beta (T - T0))`` [-].

    The integral of dV = beta V dT (eq. 5.66).
    """
    # eq. 5.66: dV = beta V dT, integrated from T0
    return math.exp(p.expansion_1pK * (temp_K - p.ref_temp_K))


@kernel
def dynamic_viscosity(shear_rate_1ps, temp_K, p):
    """Apparent dynamic viscosity mu = rho nu [Pa s]."""
    return density(temp_K, p) * kinematic_viscosity(shear_rate_1ps, temp_K, p)


@kernel
def shear_stress(shear_rate_1ps, temp_K, p):
    """Shear stress tau = mu(gamma, T) gamma, signed like the shear rate [Pa]."""
    return dynamic_viscosity(shear_rate_1ps, temp_K, p) * shear_rate_1ps


# --------------------------------------------------------------------------------------
# vectorised wrappers
#
# Arguments: array_like ``shear_rate_1ps`` [1/s] and ``temp_K`` [K], broadcast against
# each other, and a :class:`FluidParams`.  Each returns a float for scalar input and an
# array of the broadcast shape otherwise.
# --------------------------------------------------------------------------------------

_NU, _NU0, _GC, _RHO, _TAU, _MU = range(6)
"""Property codes of :func:`_property`."""


@kernel
def _property(kind, rate, temp, p):
    if kind == _NU:
        return kinematic_viscosity(rate, temp, p)
    if kind == _NU0:
        return nu_zero_shear(temp, p)
    if kind == _GC:
        return critical_shear_rate(temp, p)
    if kind == _RHO:
        return density(temp, p)
    if kind == _TAU:
        return shear_stress(rate, temp, p)
    return dynamic_viscosity(rate, temp, p)


@kernel
def _property_loop(kind, rate, temp, p, out):
    for i in range(rate.size):
        out[i] = _property(kind, rate[i], temp[i], p)


def _evaluate(kind: int, shear_rate_1ps, temp_K, p: FluidParams):
    rate, temp = np.broadcast_arrays(
        np.asarray(shear_rate_1ps, dtype=np.float64), np.asarray(temp_K, dtype=np.float64)
    )
    out = np.empty(rate.size)
    _property_loop(
        kind, np.ascontiguousarray(rate).ravel(), np.ascontiguousarray(temp).ravel(), p, out
    )
    out = out.reshape(rate.shape)
    return float(out) if out.ndim == 0 else out


def kinematic_viscosity_array(shear_rate_1ps, temp_K, p: FluidParams):
    """Vectorised :func:`kinematic_viscosity` [m^2/s]."""
    return _evaluate(_NU, shear_rate_1ps, temp_K, p)


def dynamic_viscosity_array(shear_rate_1ps, temp_K, p: FluidParams):
    """Vectorised :func:`dynamic_viscosity` [Pa s]."""
    return _evaluate(_MU, shear_rate_1ps, temp_K, p)


def shear_stress_array(shear_rate_1ps, temp_K, p: FluidParams):
    """Vectorised :func:`shear_stress` [Pa]."""
    return _evaluate(_TAU, shear_rate_1ps, temp_K, p)


def nu_zero_shear_array(temp_K, p: FluidParams):
    """Vectorised :func:`nu_zero_shear` [m^2/s]; ``temp_K`` [K]."""
    return _evaluate(_NU0, 0.0, temp_K, p)


def critical_shear_rate_array(temp_K, p: FluidParams):
    """Vectorised :func:`critical_shear_rate` [1/s]; ``temp_K`` [K]."""
    return _evaluate(_GC, 0.0, temp_K, p)


def density_array(temp_K, p: FluidParams):
    """Vectorised :func:`density` [kg/m^3]; ``temp_K`` [K]."""
    return _evaluate(_RHO, 0.0, temp_K, p)


def nu_loglog_array(
    temp_K, nu0_m2ps: float, loglog_constant_A: float, ref_temp_K: float = T_NOMINAL_K
):
    """:func:`nu_loglog` (eq. 5.1) on array_like ``temp_K`` [K] -> [m^2/s]."""
    return nu_loglog(np.asarray(temp_K, dtype=np.float64), nu0_m2ps, loglog_constant_A, ref_temp_K)


def nu_dow_corning_array(
    temp_K, nu0_m2ps: float, ref_temp_K: float = T_NOMINAL_K, slope_K: float = 0.0
):
    """:func:`nu_dow_corning` (eq. 5.2, at T0) on array_like ``temp_K`` [K] -> [m^2/s].

    ``slope_K`` [K]: the fluid's own slope B, 0 for the thesis's.
    """
    return nu_dow_corning(
        np.asarray(temp_K, dtype=np.float64), nu0_m2ps, ref_temp_K, float(slope_K)
    )
