"""Marginal distributions of sampled parameters: unit-interval points to values.

Every design yields points ``u`` in the open unit hypercube; a parameter's value is its
distribution's quantile function at ``u`` (inverse-transform sampling), so Latin hypercube
strata and Sobol' balance carry over to the parameters.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

from awdcli.config.schemas.sample import Distribution
from awdcli.config.units import convert, field_unit

#: Points are kept this far inside (0, 1): the quantiles of unbounded laws stay finite.
U_EPS = 1e-12


def quantile(dist: Distribution, u: np.ndarray) -> np.ndarray:
    """Values of ``dist`` at cumulative probabilities ``u`` [-] (in the distribution's unit).

    lognormal: ``median * exp(sigma_ln * z)`` with ``sigma_ln = sqrt(ln(1 + cv^2))``, so
    ``cv`` is the coefficient of variation of the value itself; truncnormal: the normal of
    ``mean`` and ``std`` restricted to ``[low, high]`` (open ends where a bound is absent).
    """
    u = np.clip(np.asarray(u, dtype=float), U_EPS, 1.0 - U_EPS)
    if dist.dist == "normal":
        return stats.norm.ppf(u, loc=dist.mean, scale=dist.std)
    if dist.dist == "lognormal":
        return float(dist.median) * np.exp(dist.log_sigma * stats.norm.ppf(u))
    if dist.dist == "uniform":
        return float(dist.low) + (float(dist.high) - float(dist.low)) * u
    a = -np.inf if dist.low is None else (float(dist.low) - dist.mean) / dist.std
    b = np.inf if dist.high is None else (float(dist.high) - dist.mean) / dist.std
    return stats.truncnorm.ppf(u, a, b, loc=dist.mean, scale=dist.std)


def mean_std(dist: Distribution) -> tuple[float, float]:
    """Mean and standard deviation of ``dist`` (in its unit), for checks and documentation."""
    if dist.dist == "normal":
        return float(dist.mean), float(dist.std)
    if dist.dist == "lognormal":
        s2 = dist.log_sigma**2
        m = float(dist.median) * np.exp(0.5 * s2)
        return float(m), float(m * np.sqrt(np.expm1(s2)))
    if dist.dist == "uniform":
        lo, hi = float(dist.low), float(dist.high)
        return 0.5 * (lo + hi), (hi - lo) / np.sqrt(12.0)
    a = -np.inf if dist.low is None else (float(dist.low) - dist.mean) / dist.std
    b = np.inf if dist.high is None else (float(dist.high) - dist.mean) / dist.std
    m, v = stats.truncnorm.stats(a, b, loc=dist.mean, scale=dist.std, moments="mv")
    return float(m), float(np.sqrt(v))


def to_field_unit(values: np.ndarray, dist: Distribution, path: str) -> np.ndarray:
    """Sampled values converted from ``dist.unit`` to the unit the field's name declares.

    Raises
    ------
    ValueError
        When ``dist.unit`` is given but the field declares no known unit, or a unit of
        another dimension.
    """
    if dist.unit is None or dist.relative:
        return np.asarray(values, dtype=float)
    target = field_unit(path)
    if target is None:
        raise ValueError(f"the unit of {path.rsplit('.', 1)[-1]!r} is not one awdcli converts; "
                         "write the numbers in the field's own unit and leave out unit")
    return np.asarray([convert(float(v), dist.unit, target) for v in np.atleast_1d(values)])
