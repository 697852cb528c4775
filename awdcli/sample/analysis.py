"""Evaluation of a sampled study per matrix cell: percentiles, probabilities of the pass
criteria, rating robustness, Sobol' indices and rank correlations, smoothed maps.

Every function takes the table of sampled cases (one row per case: the matrix values, the
design row ``sample``, the parameter values, ``weight_N``, ``status`` and the metrics) and
returns a table; cases that failed, or whose metric could not be evaluated, are left out and
counted in ``n_failed``.
"""

from __future__ import annotations

import math
import operator
import warnings
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats

from awdcli.config.schemas.sample import parse_criterion

#: Matrix key holding the design row of a sampled case.
SAMPLE_KEY = "sample"
OPS = {">": operator.gt, ">=": operator.ge, "<": operator.lt, "<=": operator.le}
#: Percentiles reported for every metric [%].
PERCENTILES = (5, 50, 95)


def cells(data: pd.DataFrame, cell_keys: Sequence[str]) -> list[tuple[dict, pd.DataFrame]]:
    """The matrix cells of ``data``: (``{key: value}``, rows sorted by design row)."""
    if not cell_keys:
        return [({}, data.sort_values(SAMPLE_KEY))]
    out = []
    for key, df in data.groupby(list(cell_keys), sort=False, dropna=False):
        key = key if isinstance(key, tuple) else (key,)
        out.append((dict(zip(cell_keys, key)), df.sort_values(SAMPLE_KEY)))
    return out


def _ok(df: pd.DataFrame) -> pd.Series:
    return df["status"].astype(str) == "ok" if "status" in df else pd.Series(True, index=df.index)


def uncertainty_table(data: pd.DataFrame, cell_keys: Sequence[str], metrics: Sequence[str]) -> pd.DataFrame:
    """Mean, standard deviation (ddof 1) and P5/P50/P95 of every metric in every cell."""
    rows = []
    for cell, df in cells(data, cell_keys):
        ok = _ok(df)
        for m in metrics:
            v = pd.to_numeric(df.loc[ok, m], errors="coerce").to_numpy(dtype=float) if m in df else np.array([])
            v = v[np.isfinite(v)]
            row = {**cell, "metric": m, "n": int(v.size), "n_failed": int(len(df) - v.size)}
            if v.size:
                row.update(mean=float(v.mean()), std=float(v.std(ddof=1)) if v.size > 1 else np.nan)
                for p, q in zip(PERCENTILES, np.percentile(v, PERCENTILES)):
                    row[f"p{p}"] = float(q)
            else:
                row.update(mean=np.nan, std=np.nan, **{f"p{p}": np.nan for p in PERCENTILES})
            rows.append(row)
    cols = [*cell_keys, "metric", "n", "n_failed", "mean", "std", *[f"p{p}" for p in PERCENTILES]]
    return pd.DataFrame(rows, columns=cols)


def criterion_passes(df: pd.DataFrame, text: str) -> pd.Series:
    """Whether each row passes criterion ``text`` (True/False; NaN where it cannot be told)."""
    metric, op, value, by_weight = parse_criterion(text)
    if metric not in df:
        return pd.Series(np.nan, index=df.index)
    v = pd.to_numeric(df[metric], errors="coerce").astype(float)
    limit = value * df["weight_N"].astype(float) if by_weight else value
    out = OPS[op](v, limit).astype(float)
    out[~np.isfinite(v) | ~_ok(df)] = np.nan
    if by_weight:
        out[~np.isfinite(df["weight_N"].astype(float))] = np.nan
    return out


def go_passes(df: pd.DataFrame, criteria: Sequence[str]) -> pd.Series:
    """Go (every criterion passes) for each row: 1.0, 0.0 or NaN."""
    parts = pd.concat([criterion_passes(df, c) for c in criteria], axis=1)
    out = parts.min(axis=1, skipna=False)
    return out


def wilson_interval(p: float, n: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion ``p`` from ``n`` trials (95 % for the
    default ``z``); unlike ``p +- z se`` it does not collapse at ``p`` = 0 or 1."""
    if n <= 0 or not np.isfinite(p):
        return float("nan"), float("nan")
    d = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / d
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, centre - half), min(1.0, centre + half)


def go_table(data: pd.DataFrame, cell_keys: Sequence[str], criteria: Sequence[str]) -> pd.DataFrame:
    """Probability of each criterion and of go (all of them) per cell, with its binomial
    standard error ``sqrt(p (1 - p) / n)`` and 95 % Wilson interval ``ci95_low``-``ci95_high``."""
    rows = []
    for cell, df in cells(data, cell_keys):
        series = [(c, criterion_passes(df, c)) for c in criteria]
        if len(criteria) > 1:
            series.append(("go", go_passes(df, criteria)))
        for name, s in series:
            v = s.to_numpy(dtype=float)
            v = v[np.isfinite(v)]
            p = float(v.mean()) if v.size else np.nan
            se = float(np.sqrt(p * (1 - p) / v.size)) if v.size else np.nan
            lo, hi = wilson_interval(p, int(v.size))
            rows.append({**cell, "criterion": name, "probability": p, "stderr": se, "ci95_low": lo,
                         "ci95_high": hi, "n": int(v.size), "n_failed": int(len(df) - v.size)})
    return pd.DataFrame(rows, columns=[*cell_keys, "criterion", "probability", "stderr", "ci95_low",
                                       "ci95_high", "n", "n_failed"])


def _matches(cell: Mapping, selector: Mapping) -> bool:
    return all(str(cell.get(k)) == str(v) for k, v in selector.items())


def robustness_table(data: pd.DataFrame, cell_keys: Sequence[str], entries: Sequence[Mapping]) -> pd.DataFrame:
    """Rating of every cell against the reference cell of its group, design row by design row.

    The group of a cell is its values of the entry's ``group_by`` keys (default: the matrix
    keys the reference does not select).  Both
    cells share each design row (the same parameter values), so the rating
    ``100 * value / reference value`` and the event "beats the reference" are evaluated pair
    by pair; ``p_beats`` is the fraction of pairs where the cell is better (strictly).
    """
    rows = []
    for e in entries:
        metric, ref, better = e["metric"], dict(e["reference"]), e.get("better", "higher")
        group_keys = list(e.get("group_by", [k for k in cell_keys if k not in ref]))
        all_cells = cells(data, cell_keys)
        for cell, df in all_cells:
            ref_df = next((d for c, d in all_cells if _matches(c, ref)
                           and all(str(c[g]) == str(cell[g]) for g in group_keys)), None)
            row = {**cell, "metric": metric, "reference": ", ".join(f"{k}={v}" for k, v in ref.items()),
                   "better": better}
            if ref_df is None or metric not in df:
                rows.append({**row, "n": 0})
                continue
            a = df.loc[_ok(df)].set_index(SAMPLE_KEY)[metric].astype(float)
            b = ref_df.loc[_ok(ref_df)].set_index(SAMPLE_KEY)[metric].astype(float)
            a, b = a.align(b, join="inner")
            keep = np.isfinite(a.to_numpy()) & np.isfinite(b.to_numpy()) & (b.to_numpy() != 0)
            a, b = a.to_numpy()[keep], b.to_numpy()[keep]
            rating = 100.0 * a / b
            wins = a > b if better == "higher" else a < b
            is_ref = _matches(cell, ref)
            row.update(n=int(a.size), p_beats=np.nan if is_ref or not a.size else float(wins.mean()))
            if a.size:
                row.update(rating_mean_pct=float(rating.mean()),
                           **{f"rating_p{p}_pct": float(q) for p, q in zip(PERCENTILES, np.percentile(rating, PERCENTILES))})
            rows.append(row)
    cols = [*cell_keys, "metric", "reference", "better", "p_beats", "n", "rating_mean_pct",
            *[f"rating_p{p}_pct" for p in PERCENTILES]]
    return pd.DataFrame(rows).reindex(columns=cols)


def sobol_indices(y: np.ndarray, names: Sequence[str], second_order: bool = False, seed: int = 0) -> pd.DataFrame:
    """First-order and total Sobol' indices (SALib) of ``y`` evaluated on the Saltelli design
    over ``names``, with their 95 % bootstrap confidence half-widths.

    Returns a table ``parameter, S1, S1_conf, ST, ST_conf`` (NaN when ``y`` has non-finite
    values or no variance).
    """
    from SALib.analyze import sobol

    from awdcli.sample.design import salib_problem

    y = np.asarray(y, dtype=float)
    out = pd.DataFrame({"parameter": list(names)})
    if not np.all(np.isfinite(y)) or np.std(y) <= 1e-12 * max(1.0, float(np.abs(y).max(initial=0.0))):
        for c in ("S1", "S1_conf", "ST", "ST_conf"):
            out[c] = np.nan
        return out
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = sobol.analyze(salib_problem(list(names)), y, calc_second_order=second_order,
                            num_resamples=200, conf_level=0.95, print_to_console=False, seed=seed)
    for c in ("S1", "S1_conf", "ST", "ST_conf"):
        out[c] = np.asarray(res[c], dtype=float)
    return out


def rank_correlations(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Spearman rank correlation of each column of ``x`` with ``y`` (NaN without variance)."""
    out = np.full(x.shape[1], np.nan)
    keep = np.isfinite(y)
    if keep.sum() < 3 or np.ptp(y[keep]) == 0:
        return out
    for j in range(x.shape[1]):
        if np.ptp(x[keep, j]) > 0:
            out[j] = stats.spearmanr(x[keep, j], y[keep]).statistic
    return out


def sensitivity_table(data: pd.DataFrame, cell_keys: Sequence[str], metrics: Sequence[str],
                      names: Sequence[str], saltelli: bool, second_order: bool = False,
                      seed: int = 0) -> pd.DataFrame:
    """Per cell, metric and parameter: the rank correlation and (Saltelli) the Sobol' indices.

    The Sobol' indices need every case of the cell: a cell with a failed case gets NaN.
    """
    rows = []
    for cell, df in cells(data, cell_keys):
        ok = _ok(df).to_numpy()
        x = df[list(names)].to_numpy(dtype=float)
        for m in metrics:
            if m not in df:
                continue
            y = pd.to_numeric(df[m], errors="coerce").to_numpy(dtype=float)
            y_ok = np.where(ok, y, np.nan)
            rho = rank_correlations(x, y_ok)
            part = pd.DataFrame({"parameter": list(names), "rank_correlation": rho})
            if saltelli:
                s = sobol_indices(y_ok, names, second_order, seed)
                part = part.merge(s, on="parameter")
            for rec in part.to_dict(orient="records"):
                rows.append({**cell, "metric": m, **rec})
    cols = [*cell_keys, "metric", "parameter", "rank_correlation"]
    if saltelli:
        cols += ["S1", "S1_conf", "ST", "ST_conf"]
    return pd.DataFrame(rows, columns=cols)


def kernel_map(x: np.ndarray, y: np.ndarray, z: np.ndarray, nx: int = 41, ny: int = 41,
               sparse: float = 0.02) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``E[z | x, y]`` on a grid over the range of the points (Nadaraya-Watson, Gaussian kernel).

    The bandwidth in each coordinate is Scott's rule for two dimensions, ``sigma n^(-1/6)``;
    every other sampled parameter is averaged out, so with ``z`` a pass indicator the map is
    the probability of passing at given ``x`` and ``y``.  Grid points whose kernel weight is
    below ``sparse`` times the largest (no samples near) are NaN.

    Returns
    -------
    X, Y, Z : 2-D arrays (``ny`` by ``nx``)
    """
    keep = np.isfinite(x) & np.isfinite(y) & np.isfinite(z)
    x, y, z = x[keep], y[keep], z[keep]
    gx = np.linspace(x.min(), x.max(), nx)
    gy = np.linspace(y.min(), y.max(), ny)
    X, Y = np.meshgrid(gx, gy)
    n = max(x.size, 2)
    hx = max(float(np.std(x)), 1e-300) * n ** (-1.0 / 6.0)
    hy = max(float(np.std(y)), 1e-300) * n ** (-1.0 / 6.0)
    w = np.exp(-0.5 * (((X[..., None] - x) / hx) ** 2 + ((Y[..., None] - y) / hy) ** 2))
    density = w.sum(axis=-1)
    Z = (w * z).sum(axis=-1) / np.maximum(density, 1e-300)
    Z[density < sparse * density.max()] = np.nan  # no samples near: no estimate
    return X, Y, Z
