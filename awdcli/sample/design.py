"""Sampling designs in the unit hypercube: Latin hypercube, scrambled Sobol' points and the
Saltelli scheme of the Sobol' indices (SALib), with an optional Gaussian-copula correlation.
"""

from __future__ import annotations

import numpy as np
from scipy import stats
from scipy.stats import qmc

from awdcli.config.schemas.sample import SampleConfig, correlation_matrix


def rows_per_cell(cfg: SampleConfig) -> int:
    """Cases per matrix cell: ``n``, or ``n (D + 2)`` (``n (2 D + 2)`` with second order) for
    the Saltelli design with ``D`` parameters."""
    d = len(cfg.parameters)
    if cfg.design == "saltelli":
        return cfg.n * ((2 * d + 2) if cfg.second_order else (d + 2))
    return cfg.n


def salib_problem(names: list[str]) -> dict:
    """The SALib problem of the unit hypercube over ``names``."""
    return {"num_vars": len(names), "names": list(names), "bounds": [[0.0, 1.0]] * len(names)}


def unit_points(cfg: SampleConfig) -> np.ndarray:
    """The design's points ``u`` in [0, 1)^D, one row per case of a cell, columns in the
    order of ``cfg.parameters``.

    Saltelli rows come in SALib's order (A, AB_1..AB_D, [BA_1..BA_D,] B per base point), the
    order :func:`SALib.analyze.sobol.analyze` expects.  A correlation maps the points to
    normal scores, mixes them with the Cholesky factor of the correlation matrix and maps
    them back (Gaussian copula; the marginals are unchanged).
    """
    names = list(cfg.parameters)
    d = len(names)
    if cfg.design == "lhs":
        u = qmc.LatinHypercube(d, rng=np.random.default_rng(cfg.seed)).random(cfg.n)
    elif cfg.design == "sobol":
        u = qmc.Sobol(d, scramble=True, rng=np.random.default_rng(cfg.seed)).random(cfg.n)
    else:
        from SALib.sample import sobol as saltelli

        u = saltelli.sample(salib_problem(names), cfg.n, calc_second_order=cfg.second_order,
                            scramble=True, seed=cfg.seed)
    if cfg.correlation:
        c = correlation_matrix(names, cfg.correlation)
        z = stats.norm.ppf(np.clip(u, 1e-12, 1 - 1e-12)) @ np.linalg.cholesky(c).T
        u = stats.norm.cdf(z)
    return np.asarray(u, dtype=float)
