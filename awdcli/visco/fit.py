"""Silicone fluid parameters from rotational-rheometer flow sweeps (thesis 5.2, 5.5).

For each temperature step the Tung-Linden law (eq. 5.4)
``nu(gamma) = nu_T (1 + gamma/gc)^m`` is fitted to the measured kinematic viscosity by
nonlinear least squares on ``log10(nu)`` (relative errors: rheometer noise is a
percentage of the reading), giving the zero-shear viscosity ``nu_T``, the critical shear
rate ``gc`` and the slope ``m`` with standard errors from the Jacobian.  Across the steps,
the zero-shear viscosities give the temperature law: the log-log law eq. 5.1 (two
parameters: ``nu0`` at 25 C and the constant ``A``) or the Dow Corning law eq. 5.2 (one
parameter, ``nu0``), both in the readings of :mod:`awdcli.visco.rheology`.

Inputs and results are SI: shear rate [1/s], kinematic viscosity [m^2/s], temperature [K].
Pure numerics: no file I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize

from awdcli.fit_statistics import covariance, finite_or_none, r_squared, standard_error
from awdcli.visco import rheology

LN10 = math.log(10.0)


@dataclass(frozen=True)
class StepFit:
    """Tung-Linden fit of one temperature step (eq. 5.4).

    Attributes
    ----------
    temperature_K : float
        Mean temperature of the step [K].
    nu_m2ps, nu_se_m2ps : float
        Zero-shear kinematic viscosity and standard error [m^2/s].
    shear_rate_crit_1ps, shear_rate_crit_se_1ps : float
        Critical shear rate and standard error [1/s].
    slope_m, slope_m_se : float
        Slope m and standard error [-].
    r2 : float
        Coefficient of determination of log10(nu) [-].
    rmse_log10 : float
        Root-mean-square residual of log10(nu) [-].
    n_points : int
    shear_rate_1ps : numpy.ndarray
        Measured shear rates [1/s].
    nu_data_m2ps : numpy.ndarray
        Measured kinematic viscosities [m^2/s].
    residuals_log10 : numpy.ndarray
        log10(measured / fitted) [-].
    """

    temperature_K: float
    nu_m2ps: float
    nu_se_m2ps: float
    shear_rate_crit_1ps: float
    shear_rate_crit_se_1ps: float
    slope_m: float
    slope_m_se: float
    r2: float
    rmse_log10: float
    n_points: int
    shear_rate_1ps: np.ndarray = field(repr=False)
    nu_data_m2ps: np.ndarray = field(repr=False)
    residuals_log10: np.ndarray = field(repr=False)

    def nu(self, shear_rate_1ps):
        """Fitted kinematic viscosity [m^2/s] at ``shear_rate_1ps`` [1/s] (eq. 5.4)."""
        g = np.abs(np.asarray(shear_rate_1ps, dtype=float))
        # eq. 5.4
        return self.nu_m2ps * (1.0 + g / self.shear_rate_crit_1ps) ** self.slope_m


def fit_step(shear_rate_1ps, nu_m2ps, temperature_K: float) -> StepFit:
    """Fit eq. 5.4 to one flow sweep.

    Parameters
    ----------
    shear_rate_1ps : array_like
        Shear rates [1/s], > 0.
    nu_m2ps : array_like
        Kinematic viscosities [m^2/s], > 0.
    temperature_K : float
        Temperature of the step [K].

    Returns
    -------
    StepFit
        ``m`` is bounded to [-0.999, 0]; a step that shows no shear thinning returns m
        near 0 and a poorly determined critical shear rate (large standard error).

    Raises
    ------
    ValueError
        Fewer than four distinct shear rates or non-positive values.
    """
    g = np.asarray(shear_rate_1ps, dtype=float)
    nu = np.asarray(nu_m2ps, dtype=float)
    if np.any(g <= 0.0) or np.any(nu <= 0.0):
        raise ValueError("shear rates and viscosities must be > 0")
    if np.unique(g).size < 4:
        raise ValueError(
            f"need at least four points at different shear rates per temperature step, "
            f"got {np.unique(g).size}"
        )
    order = np.argsort(g)
    g, nu = g[order], nu[order]
    lg, ly = np.log10(g), np.log10(nu)
    # start: plateau from the lowest rates, slope from the highest, gc where they meet
    y0 = float(np.median(ly[: max(2, g.size // 5)]))
    k = max(2, g.size // 5)
    m0 = float(np.clip(np.polyfit(lg[-k:], ly[-k:], 1)[0], -0.95, -0.05))
    lgc0 = float(np.clip(lg[-1] - (ly[-1] - y0) / m0, lg[0] - 2.0, lg[-1] + 2.0))
    lo = np.array([y0 - 3.0, lg[0] - 4.0, -0.999])
    hi = np.array([y0 + 3.0, lg[-1] + 4.0, 0.0])

    def resid(theta):
        # eq. 5.4 in log10 form
        return theta[0] + theta[2] * np.log10(1.0 + g / 10.0 ** theta[1]) - ly

    theta0 = np.clip(np.array([y0, lgc0, m0]), lo + 1e-9, hi - 1e-9)
    sol = optimize.least_squares(resid, theta0, bounds=(lo, hi), method="trf", x_scale=[1, 1, 0.1])
    cov = covariance(sol)
    y_t, lgc, m = sol.x
    nu_t, gc = 10.0**y_t, 10.0**lgc
    res = -sol.fun
    return StepFit(
        temperature_K=float(temperature_K),
        nu_m2ps=float(nu_t),
        nu_se_m2ps=float(nu_t * LN10 * standard_error(cov, 0)),
        shear_rate_crit_1ps=float(gc),
        shear_rate_crit_se_1ps=float(gc * LN10 * standard_error(cov, 1)),
        slope_m=float(m),
        slope_m_se=standard_error(cov, 2),
        r2=r_squared(ly, ly - res),
        rmse_log10=float(np.sqrt(np.mean(res**2))),
        n_points=int(g.size),
        shear_rate_1ps=g,
        nu_data_m2ps=nu,
        residuals_log10=res,
    )


@dataclass(frozen=True)
class TemperatureFit:
    """Temperature law fitted across the steps' zero-shear viscosities (eq. 5.1 or 5.2).

    Attributes
    ----------
    law : str
        ``"log_log"`` (eq. 5.1) or ``"dow_corning"`` (eq. 5.2).
    nu0_m2ps, nu0_se_m2ps : float
        Nominal viscosity at 25 C and standard error [m^2/s].
    loglog_constant_A, loglog_constant_A_se : float or None
        Constant A of eq. 5.1 and standard error [-] (None for the Dow Corning law).
    dow_corning_slope_K, dow_corning_slope_K_se : float or None
        Fitted slope B of the Dow Corning law and standard error [K] (None for the log-log
        law, and for the thesis's fixed slope, whose value ``B(nu0)`` is then reported with
        a standard error of None).
    r2 : float
        Coefficient of determination of log10(nu_T) over the steps [-] (NaN for fewer
        than three steps).
    temperature_K : numpy.ndarray
        Step temperatures [K].
    nu_m2ps : numpy.ndarray
        Step zero-shear viscosities [m^2/s].
    residuals_log10 : numpy.ndarray
        log10(step / law) [-].
    """

    law: str
    nu0_m2ps: float
    nu0_se_m2ps: float
    loglog_constant_A: float | None
    loglog_constant_A_se: float | None
    r2: float
    temperature_K: np.ndarray = field(repr=False)
    nu_m2ps: np.ndarray = field(repr=False)
    residuals_log10: np.ndarray = field(repr=False)
    dow_corning_slope_K: float | None = None
    dow_corning_slope_K_se: float | None = None
    free_slope: bool = True

    def nu(self, temperature_K):
        """Zero-shear viscosity of the fitted law [m^2/s] at ``temperature_K`` [K]."""
        if self.law == "log_log":
            return rheology.nu_loglog_array(temperature_K, self.nu0_m2ps, self.loglog_constant_A)
        slope = self.dow_corning_slope_K if self.free_slope else 0.0
        return rheology.nu_dow_corning_array(temperature_K, self.nu0_m2ps, slope_K=slope)


DOW_CORNING_SLOPES = ("free", "thesis")
"""Dow Corning slope B: fitted (``free``) or the thesis's ``722.5 + 3.2e-5 nu0`` (eq. 5.2)."""


def _log10_nu_t(t, p0, theta_t, law, free_slope, a_fixed, b_fixed):
    """log10 of the zero-shear viscosity [log10(m^2/s)] at ``t`` [K] (eq. 5.1 / 5.2).

    ``p0`` is log10(nu0 [m^2/s]); ``theta_t`` the fitted temperature constant (A or B) or
    None when it is held at ``a_fixed`` / ``b_fixed`` (``b_fixed`` 0: the thesis's slope).
    """
    if law == "log_log":
        a = a_fixed if theta_t is None else theta_t
        # eq. 5.1: log10(nu_T/kcSt) = log10(nu0/kcSt) (T/T0)^-A
        return LOG10_KCST + (p0 - LOG10_KCST) * (t / rheology.T_NOMINAL_K) ** (-a)
    if free_slope and theta_t is not None:
        b = theta_t
    else:
        b = float(rheology.dow_corning_slope(10.0**p0, b_fixed if free_slope else 0.0))
    # eq. 5.2 (normalised at T0): log10(nu_T) = log10(nu0) + B (1/T - 1/T0)
    return p0 + b * (1.0 / t - 1.0 / rheology.T_NOMINAL_K)


LOG10_KCST = math.log10(rheology.KCST_M2PS)


def fit_temperature_law(
    temperature_K, nu_m2ps, law: str = "log_log", dow_corning_slope: str = "free"
) -> TemperatureFit:
    """Fit eq. 5.1 (``nu0``, ``A``) or eq. 5.2 (``nu0``, ``B``) to zero-shear viscosities.

    Parameters
    ----------
    temperature_K : array_like
        Step temperatures [K].
    nu_m2ps : array_like
        Zero-shear kinematic viscosities [m^2/s], > 0.
    law : {"log_log", "dow_corning"}
    dow_corning_slope : {"free", "thesis"}
        Dow Corning law only: fit the slope B (``log10 nu_T = B/T + C + log10 nu_25``
        normalised at 25 C), or hold it at the thesis's ``722.5 + 3.2e-5 nu0[cSt]``.

    Returns
    -------
    TemperatureFit

    Raises
    ------
    ValueError
        Unknown law; fewer than two distinct temperatures for A or B; a log-log fit whose
        nu0 is not above 1 kcSt (the law's range, see rheology).
    """
    t = np.asarray(temperature_K, dtype=float)
    nu = np.asarray(nu_m2ps, dtype=float)
    if law not in rheology.TEMPERATURE_LAWS:
        raise ValueError(f"unknown temperature law {law!r}")
    if dow_corning_slope not in DOW_CORNING_SLOPES:
        raise ValueError(f"unknown Dow Corning slope {dow_corning_slope!r}")
    if np.any(nu <= 0.0):
        raise ValueError("viscosities must be > 0")
    ly = np.log10(nu)
    i_ref = int(np.argmin(np.abs(t - rheology.T_NOMINAL_K)))
    two_steps = np.unique(np.round(t, 6)).size >= 2
    free = law == "dow_corning" and dow_corning_slope == "free"
    b = b_se = None
    if law == "log_log":
        if not two_steps:
            raise ValueError(
                "the temperature constant A needs at least two temperature steps, got one"
            )
        lk = ly - LOG10_KCST  # log10 of nu in kcSt
        if np.any(lk <= 0.0):
            raise ValueError(
                "the log-log law (eq. 5.1) needs viscosities above 1 kcSt "
                "(use the Dow Corning law, --temperature-law dow_corning)"
            )

        def resid(theta):
            # eq. 5.1: log10(nu_T/kcSt) = log10(nu0/kcSt) (T/T0)^-A
            return theta[0] * (t / rheology.T_NOMINAL_K) ** (-theta[1]) - lk

        # start: A from the two extreme steps, nu0 from the step nearest 25 C
        i_lo, i_hi = int(np.argmin(t)), int(np.argmax(t))
        a0 = -math.log(lk[i_hi] / lk[i_lo]) / math.log(t[i_hi] / t[i_lo])
        a0 = float(np.clip(a0, 0.01, 10.0))
        l00 = lk[i_ref] * (t[i_ref] / rheology.T_NOMINAL_K) ** a0
        sol = optimize.least_squares(resid, [l00, a0], method="lm")
        cov = covariance(sol)
        l0, a = sol.x
        nu0 = rheology.KCST_M2PS * 10.0**l0
        nu0_se = nu0 * LN10 * standard_error(cov, 0)
        a_se = standard_error(cov, 1)
        fitted = rheology.nu_loglog_array(t, nu0, a)
    elif free:
        if not two_steps:
            raise ValueError(
                "the Dow Corning slope B needs at least two temperature steps, got one "
                "(or hold it at the thesis's value, --dow-corning-slope thesis)"
            )
        x = 1.0 / t - 1.0 / rheology.T_NOMINAL_K

        def resid_b(theta):
            # eq. 5.2 with its slope free: log10(nu_T) = log10(nu0) + B (1/T - 1/T0)
            return theta[0] + theta[1] * x - ly

        b0 = float(np.polyfit(x, ly, 1)[0]) if t.size >= 2 else rheology.DOW_CORNING_SLOPE_K
        sol = optimize.least_squares(resid_b, [ly[i_ref] - b0 * x[i_ref], b0], method="lm")
        cov = covariance(sol)
        nu0 = 10.0 ** sol.x[0]
        nu0_se = nu0 * LN10 * standard_error(cov, 0)
        b, b_se = float(sol.x[1]), standard_error(cov, 1)
        a = a_se = None
        fitted = rheology.nu_dow_corning_array(t, nu0, slope_K=b)
    else:
        def resid_dc(theta):
            # eq. 5.2 (normalised at T0): one parameter, log10 nu0
            return np.log10(rheology.nu_dow_corning_array(t, 10.0 ** theta[0])) - ly

        sol = optimize.least_squares(resid_dc, [ly[i_ref]], method="lm")
        cov = covariance(sol)
        nu0 = 10.0 ** sol.x[0]
        nu0_se = nu0 * LN10 * standard_error(cov, 0)
        a = a_se = None
        b = float(rheology.dow_corning_slope(nu0, 0.0))
        fitted = rheology.nu_dow_corning_array(t, nu0)
    res = ly - np.log10(fitted)
    r2 = r_squared(ly, np.log10(fitted)) if t.size >= 3 else float("nan")
    return TemperatureFit(
        law=law,
        nu0_m2ps=float(nu0),
        nu0_se_m2ps=float(nu0_se),
        loglog_constant_A=None if a is None else float(a),
        loglog_constant_A_se=None if a_se is None else float(a_se),
        r2=r2,
        temperature_K=t,
        nu_m2ps=nu,
        residuals_log10=res,
        dow_corning_slope_K=b,
        dow_corning_slope_K_se=b_se,
        free_slope=free,
    )


@dataclass(frozen=True)
class GlobalFit:
    """One fit of the whole law to every point of every step (eq. 5.4 with 5.1 or 5.2).

    ``log10 nu(gamma, T) = log10 nu_T(T) + m log10(1 + gamma / gc_T)`` with ``nu_T`` from
    the temperature law, one slope ``m`` and one critical shear rate ``gc`` for all steps
    (``gc_T = gc nu0 / nu_T`` with the time-temperature shift, else ``gc_T = gc``).  Each
    point's own temperature is used.  Standard errors from the Jacobian; None for a
    parameter held fixed.

    Attributes
    ----------
    law : str
    shift_critical_rate : bool
    nu0_m2ps, nu0_se_m2ps : float
        Nominal viscosity at 25 C [m^2/s].
    loglog_constant_A, loglog_constant_A_se : float or None
        Constant A of eq. 5.1 [-] (log-log law).
    dow_corning_slope_K, dow_corning_slope_K_se : float or None
        Slope B of eq. 5.2 [K] (Dow Corning law; the thesis's value when held).
    shear_rate_crit_1ps, shear_rate_crit_se_1ps : float
        Critical shear rate at 25 C [1/s].
    slope_m, slope_m_se : float
        Slope m [-].
    r2, rmse_log10 : float
        Of log10(nu) over all points [-].
    n_points : int
    slope_source : str
        Dow Corning law: where B comes from, ``"fitted"``, ``"held"`` (a given value) or
        ``"thesis"`` (``722.5 + 3.2e-5 nu0``); ``""`` for the log-log law.

    The standard errors treat the points as independent.  A systematic offset per step (a
    temperature reading off by 1 K, a sample change) correlates the points of a step; the
    step-level standard errors of nu0 and A or B are then those of the temperature law
    fitted to the steps (:class:`TemperatureFit`, steps - 2 degrees of freedom).
    """

    law: str
    shift_critical_rate: bool
    nu0_m2ps: float
    nu0_se_m2ps: float
    loglog_constant_A: float | None
    loglog_constant_A_se: float | None
    dow_corning_slope_K: float | None
    dow_corning_slope_K_se: float | None
    shear_rate_crit_1ps: float
    shear_rate_crit_se_1ps: float
    slope_m: float
    slope_m_se: float
    r2: float
    rmse_log10: float
    n_points: int
    slope_source: str = ""

    def nu_t(self, temperature_K):
        """Zero-shear viscosity of the fitted law [m^2/s] at ``temperature_K`` [K]."""
        if self.law == "log_log":
            return rheology.nu_loglog_array(temperature_K, self.nu0_m2ps, self.loglog_constant_A)
        return rheology.nu_dow_corning_array(
            temperature_K, self.nu0_m2ps, slope_K=self.dow_corning_slope_K
        )


def fit_global(
    points,
    law: str,
    start: dict,
    fit_temperature: bool = True,
    dow_corning_slope: str = "free",
    loglog_constant_A: float = 1.37,
    dow_corning_slope_K: float | None = None,
    shift_critical_rate: bool = False,
) -> GlobalFit:
    """Fit eq. 5.4 with the temperature law to all points at once.

    Parameters
    ----------
    points : sequence of (shear_rate_1ps, nu_m2ps, temperature_K)
        Arrays per step: shear rate [1/s], kinematic viscosity [m^2/s], temperature of each
        point [K].
    law : {"log_log", "dow_corning"}
    start : dict
        Start values: ``nu0_m2ps``, ``A`` or ``B`` (when fitted), ``gc_1ps``, ``m``.
    fit_temperature : bool
        Fit the temperature constant (A, or B with the free Dow Corning slope); else hold it
        at ``loglog_constant_A`` / ``dow_corning_slope_K`` (None: the thesis's slope).
    dow_corning_slope : {"free", "thesis"}
    shift_critical_rate : bool

    Returns
    -------
    GlobalFit
    """
    g = np.concatenate([np.asarray(p[0], dtype=float) for p in points])
    ly = np.log10(np.concatenate([np.asarray(p[1], dtype=float) for p in points]))
    t = np.concatenate([np.asarray(p[2], dtype=float) for p in points])
    thesis = law == "dow_corning" and dow_corning_slope == "thesis"
    fit_t = fit_temperature and not thesis
    b_fixed = 0.0 if (thesis or dow_corning_slope_K is None) else float(dow_corning_slope_K)
    free_slope = law == "dow_corning" and not thesis
    lg = np.log10(g)
    p00 = math.log10(start["nu0_m2ps"])
    lo, hi, theta0 = [p00 - 3.0], [p00 + 3.0], [p00]
    if law == "log_log":
        lo[0] = max(lo[0], LOG10_KCST + 1e-6)
    if fit_t:
        tk = start["A"] if law == "log_log" else start["B"]
        theta0.append(tk)
        lo.append(0.0 if law == "log_log" else 1.0)
        hi.append(20.0 if law == "log_log" else 1.0e5)
    theta0 += [math.log10(start["gc_1ps"]), start["m"]]
    lo += [lg.min() - 4.0, -0.999]
    hi += [lg.max() + 4.0, 0.0]
    lo, hi = np.array(lo), np.array(hi)
    theta0 = np.clip(np.array(theta0, dtype=float), lo + 1e-9, hi - 1e-9)

    def model(theta):
        p0 = theta[0]
        tk = theta[1] if fit_t else None
        lgc, m = theta[-2], theta[-1]
        lnu_t = _log10_nu_t(t, p0, tk, law, free_slope, loglog_constant_A, b_fixed)
        # time-temperature shift: gc_T = gc nu0 / nu_T
        lgc_t = lgc + (p0 - lnu_t) if shift_critical_rate else lgc
        # eq. 5.4 in log10 form
        return lnu_t + m * np.log10(1.0 + g / 10.0**lgc_t)

    x_scale = np.array([1.0] + ([0.1 if law == "log_log" else 100.0] if fit_t else []) + [1.0, 0.1])
    sol = optimize.least_squares(
        lambda th: model(th) - ly, theta0, bounds=(lo, hi), method="trf", x_scale=x_scale
    )
    cov = covariance(sol)
    p0 = sol.x[0]
    nu0 = 10.0**p0
    k = 1 if fit_t else 0
    a = a_se = b = b_se = None
    if law == "log_log":
        a = float(sol.x[1]) if fit_t else float(loglog_constant_A)
        a_se = standard_error(cov, 1) if fit_t else None
    elif fit_t:
        b, b_se = float(sol.x[1]), standard_error(cov, 1)
    else:
        b = float(rheology.dow_corning_slope(nu0, b_fixed))
    source = ""
    if law == "dow_corning":
        source = "fitted" if fit_t else ("held" if b_fixed > 0.0 else "thesis")
    gc = 10.0 ** sol.x[1 + k]
    res = -sol.fun
    return GlobalFit(
        law=law,
        shift_critical_rate=bool(shift_critical_rate),
        nu0_m2ps=float(nu0),
        nu0_se_m2ps=float(nu0 * LN10 * standard_error(cov, 0)),
        loglog_constant_A=a,
        loglog_constant_A_se=a_se,
        dow_corning_slope_K=b,
        dow_corning_slope_K_se=b_se,
        shear_rate_crit_1ps=float(gc),
        shear_rate_crit_se_1ps=float(gc * LN10 * standard_error(cov, 1 + k)),
        slope_m=float(sol.x[2 + k]),
        slope_m_se=standard_error(cov, 2 + k),
        r2=r_squared(ly, ly - res),
        rmse_log10=float(np.sqrt(np.mean(res**2))),
        n_points=int(g.size),
        slope_source=source,
    )


@dataclass(frozen=True)
class RheologyFit:
    """Complete fit of a rheometer file.

    Attributes
    ----------
    steps : list of StepFit
        One per temperature step, by rising temperature (each fitted on its own).
    temperature : TemperatureFit or None
        The temperature law across the steps' zero-shear viscosities (None when not asked
        for, or with one step).
    global_fit : GlobalFit
        One fit of the whole law to every point; the fluid takes its values.
    reference_step : int
        Index of the step nearest 25 C.
    nu0_m2ps : float
        Nominal viscosity at 25 C [m^2/s] (global fit).
    shear_rate_crit_1ps : float
        Critical shear rate at 25 C [1/s] (global fit).
    slope_m : float
        Slope m [-] (global fit).
    other_shift : GlobalFit
        The same global fit with the other choice of the time-temperature shift of the
        critical rate, to tell which model the data support.
    """

    steps: list
    temperature: TemperatureFit | None
    global_fit: GlobalFit
    reference_step: int
    nu0_m2ps: float
    shear_rate_crit_1ps: float
    slope_m: float
    other_shift: GlobalFit | None = None

    def better_shift(self, margin: float = 0.9) -> bool | None:
        """The shift choice the data clearly support, when it is not the one fitted.

        Returns the other choice (True: shifted) when its rmse of log10(nu) is below
        ``margin`` times the fitted one's, else None.
        """
        o = self.other_shift
        if o is not None and o.rmse_log10 < margin * self.global_fit.rmse_log10:
            return o.shift_critical_rate
        return None


def fit_rheometer(
    step_temperature_K,
    steps,
    law: str = "log_log",
    fit_temperature: bool = True,
    loglog_constant_A: float = 1.37,
    shift_critical_rate: bool = False,
    dow_corning_slope: str = "free",
    dow_corning_slope_K: float | None = None,
) -> RheologyFit:
    """Fit every step (eq. 5.4), the temperature law across steps and the whole law at once.

    Parameters
    ----------
    step_temperature_K : array_like
        Temperature of each step [K].
    steps : sequence of (shear_rate_1ps, nu_m2ps) or (shear_rate_1ps, nu_m2ps, temperature_K)
        Measured shear rates [1/s], kinematic viscosities [m^2/s] and, optionally, each
        point's temperature [K] (else the step temperature).
    law : {"log_log", "dow_corning"}
        Temperature law.
    fit_temperature : bool
        Fit the temperature constant; when False, ``loglog_constant_A`` (log-log law) or
        ``dow_corning_slope_K`` (Dow Corning law; None: the thesis's slope) is held.
    loglog_constant_A : float
        A [-] held when ``fit_temperature`` is False and ``law`` is ``"log_log"``.
    shift_critical_rate : bool
        Whether the fluid's critical shear rate follows time-temperature superposition.
    dow_corning_slope : {"free", "thesis"}
        Dow Corning law: fit its slope B, or hold the thesis's ``722.5 + 3.2e-5 nu0``.
    dow_corning_slope_K : float or None
        B [K] held when ``fit_temperature`` is False (None: the thesis's slope).

    Returns
    -------
    RheologyFit

    Raises
    ------
    ValueError
        From :func:`fit_step` and :func:`fit_temperature_law`.
    """
    temps = np.asarray(step_temperature_K, dtype=float)
    if temps.size == 0:
        raise ValueError("no temperature steps")
    order = np.argsort(temps)
    fits, points = [], []
    for i in order:
        g, nu = steps[i][0], steps[i][1]
        t_pts = steps[i][2] if len(steps[i]) > 2 else np.full(np.size(g), temps[i])
        try:
            fits.append(fit_step(g, nu, temps[i]))
        except ValueError as exc:
            raise ValueError(f"step at {temps[i] - 273.15:.1f} C: {exc}") from None
        points.append((g, nu, t_pts))
    t_sorted = temps[order]
    nu_t = np.array([f.nu_m2ps for f in fits])
    i_ref = int(np.argmin(np.abs(t_sorted - rheology.T_NOMINAL_K)))
    ref = fits[i_ref]
    tfit = None
    free_b = law == "dow_corning" and dow_corning_slope == "free"
    if fit_temperature:
        tfit = fit_temperature_law(t_sorted, nu_t, law, dow_corning_slope)
        nu0 = tfit.nu0_m2ps
    elif law == "log_log":
        # invert eq. 5.1 for nu0 from the reference step
        lk = math.log10(ref.nu_m2ps / rheology.KCST_M2PS)
        nu0 = rheology.KCST_M2PS * 10.0 ** (
            lk * (ref.temperature_K / rheology.T_NOMINAL_K) ** loglog_constant_A
        )
    else:
        # invert eq. 5.2; the thesis's slope depends weakly on nu0: fixed-point passes
        b_held = dow_corning_slope_K if (free_b and dow_corning_slope_K) else 0.0
        nu0 = ref.nu_m2ps
        for _ in range(6):
            nu0 = ref.nu_m2ps * nu0 / float(
                rheology.nu_dow_corning_array(ref.temperature_K, nu0, slope_K=b_held)
            )
    gc = ref.shear_rate_crit_1ps
    if shift_critical_rate:
        # gc_T = gc0 nu0 / nu_T  ->  gc0 = gc_T nu_T / nu0
        gc = gc * ref.nu_m2ps / nu0
    start = {"nu0_m2ps": nu0, "gc_1ps": gc, "m": ref.slope_m}
    if tfit is not None:
        start["A"] = tfit.loglog_constant_A
        start["B"] = tfit.dow_corning_slope_K
    def run(shift):
        st = dict(start)
        if shift != shift_critical_rate:  # start gc carried the other way
            st["gc_1ps"] = ref.shear_rate_crit_1ps * (ref.nu_m2ps / nu0 if shift else 1.0)
        return fit_global(
            points, law, st, fit_temperature=fit_temperature,
            dow_corning_slope=dow_corning_slope, loglog_constant_A=loglog_constant_A,
            dow_corning_slope_K=dow_corning_slope_K, shift_critical_rate=shift,
        )

    glob = run(shift_critical_rate)
    other = run(not shift_critical_rate)
    return RheologyFit(
        steps=fits,
        temperature=tfit,
        global_fit=glob,
        reference_step=i_ref,
        nu0_m2ps=glob.nu0_m2ps,
        shear_rate_crit_1ps=glob.shear_rate_crit_1ps,
        slope_m=glob.slope_m,
        other_shift=other,
    )


def report(result: RheologyFit) -> dict:
    """The fit as a JSON-ready dict (SI values, temperatures also in C, NaN -> None)."""
    steps = []
    for s in result.steps:
        steps.append(
            {
                "temperature_C": s.temperature_K - 273.15,
                "n_points": s.n_points,
                "nominal_viscosity_m2_per_s": finite_or_none(s.nu_m2ps),
                "nominal_viscosity_se_m2_per_s": finite_or_none(s.nu_se_m2ps),
                "critical_shear_rate_per_s": finite_or_none(s.shear_rate_crit_1ps),
                "critical_shear_rate_se_per_s": finite_or_none(s.shear_rate_crit_se_1ps),
                "slope_m": finite_or_none(s.slope_m),
                "slope_m_se": finite_or_none(s.slope_m_se),
                "r2": finite_or_none(s.r2),
                "rmse_log10": finite_or_none(s.rmse_log10),
                "residuals_log10": [finite_or_none(r) for r in s.residuals_log10],
            }
        )
    out = {"steps": steps, "reference_step": result.reference_step, "temperature_fit": None}
    t = result.temperature
    if t is not None:
        out["temperature_fit"] = {
            "law": t.law,
            "nominal_viscosity_m2_per_s": finite_or_none(t.nu0_m2ps),
            "nominal_viscosity_se_m2_per_s": finite_or_none(t.nu0_se_m2ps),
            "temperature_constant_A": finite_or_none(t.loglog_constant_A),
            "temperature_constant_A_se": finite_or_none(t.loglog_constant_A_se),
            "dow_corning_slope_K": finite_or_none(t.dow_corning_slope_K),
            "dow_corning_slope_K_se": finite_or_none(t.dow_corning_slope_K_se),
            "r2": finite_or_none(t.r2),
            "residuals_log10": [finite_or_none(r) for r in t.residuals_log10],
        }
    gf = result.global_fit
    out["global_fit"] = {
        "law": gf.law,
        "shift_critical_rate": gf.shift_critical_rate,
        "n_points": gf.n_points,
        "nominal_viscosity_m2_per_s": finite_or_none(gf.nu0_m2ps),
        "nominal_viscosity_se_m2_per_s": finite_or_none(gf.nu0_se_m2ps),
        "temperature_constant_A": finite_or_none(gf.loglog_constant_A),
        "temperature_constant_A_se": finite_or_none(gf.loglog_constant_A_se),
        "dow_corning_slope_K": finite_or_none(gf.dow_corning_slope_K),
        "dow_corning_slope_K_se": finite_or_none(gf.dow_corning_slope_K_se),
        "critical_shear_rate_per_s": finite_or_none(gf.shear_rate_crit_1ps),
        "critical_shear_rate_se_per_s": finite_or_none(gf.shear_rate_crit_se_1ps),
        "slope_m": finite_or_none(gf.slope_m),
        "slope_m_se": finite_or_none(gf.slope_m_se),
        "dow_corning_slope_source": gf.slope_source or None,
        "r2": finite_or_none(gf.r2),
        "rmse_log10": finite_or_none(gf.rmse_log10),
        # standard errors robust to a systematic offset per step: the steps' law
        "step_level_se": None if t is None else {
            "nominal_viscosity_se_m2_per_s": finite_or_none(t.nu0_se_m2ps),
            "temperature_constant_A_se": finite_or_none(t.loglog_constant_A_se),
            "dow_corning_slope_K_se": finite_or_none(t.dow_corning_slope_K_se),
        },
    }
    out["nominal_viscosity_m2_per_s"] = result.nu0_m2ps
    out["critical_shear_rate_per_s"] = result.shear_rate_crit_1ps
    out["slope_m"] = result.slope_m
    return out


def fluid_config(
    result: RheologyFit, base, name: str, description: str, law: str, notes: list | None = None
):
    """A :class:`~awdcli.config.schemas.fluid.FluidConfig` from a fit.

    The globally fitted nominal viscosity, critical shear rate, slope m and (when fitted)
    the constant A or the Dow Corning slope B replace those of ``base``; density, thermal
    expansion, bulk modulus, conductivity and specific heat are the base fluid's (pass a
    ``base`` with the measured density to change them).

    Parameters
    ----------
    result : RheologyFit
    base : FluidConfig
        Fluid supplying the properties a rheometer does not measure.
    name, description : str
    law : {"log_log", "dow_corning"}
    notes : list of str, optional
        Notes written into the fluid (the base fluid's notes are not carried over).

    Returns
    -------
    FluidConfig

    Raises
    ------
    pydantic.ValidationError
        When a fitted value falls outside the schema's range.
    """
    from awdcli.config.schemas.fluid import FluidConfig

    gf = result.global_fit
    a = base.temperature_constant_A if gf.loglog_constant_A is None else gf.loglog_constant_A
    # the fluid keeps its own slope when it was fitted or held at a given value; the
    # thesis's slope is the law's default (no field)
    b = gf.dow_corning_slope_K if gf.slope_source in ("fitted", "held") else None
    values = base.model_dump(include=set(FluidConfig.model_fields))
    values.update(
        name=name,
        description=description,
        nominal_viscosity_m2_per_s=result.nu0_m2ps,
        critical_shear_rate_per_s=result.shear_rate_crit_1ps,
        slope_m=result.slope_m,
        reference_temperature_C=rheology.T_NOMINAL_K - 273.15,
        temperature_constant_A=a,
        temperature_law=law,
        dow_corning_slope_K=b,
        notes=list(notes or []),
    )
    return FluidConfig(**values)


def kinematic_from_measured(quantity: str, shear_rate_1ps, values, temperature_K, fluid):
    """Kinematic viscosity [m^2/s] from what a rheometer reports.

    Parameters
    ----------
    quantity : {"dynamic_viscosity_Pas", "kinematic_viscosity_m2ps", "shear_stress_Pa"}
    shear_rate_1ps : array_like
        Shear rate [1/s].
    values : array_like
        Dynamic viscosity [Pa s], kinematic viscosity [m^2/s] or shear stress [Pa].
    temperature_K : array_like
        Temperature of each point [K].
    fluid : rheology.FluidParams
        Supplies the density and thermal expansion: ``nu = mu / rho(T)``,
        ``nu = tau / (rho(T) gamma)``.

    Returns
    -------
    numpy.ndarray
    """
    v = np.asarray(values, dtype=float)
    if quantity == "kinematic_viscosity_m2ps":
        return v
    rho = rheology.density_array(np.asarray(temperature_K, dtype=float), fluid)
    if quantity == "dynamic_viscosity_Pas":
        return v / rho
    if quantity == "shear_stress_Pa":
        return v / (rho * np.asarray(shear_rate_1ps, dtype=float))
    raise ValueError(f"unknown measured quantity {quantity!r}")
