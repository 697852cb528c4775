"""Charts of a sampled study: rated bars and metric bars with P5-P95 whiskers, probabilities
of go, Sobol' index bars, rank-correlation tornados and mobility maps (one panel per matrix
cell).  Every chart has a title, axis labels with units and a legend or colour bar.
"""

from __future__ import annotations

import math
from typing import Mapping, Optional, Sequence

import numpy as np
import pandas as pd

from awdcli.config.schemas.sample import parse_criterion
from awdcli.config.units import field_unit
from awdcli.sample.analysis import cells, go_passes, kernel_map
from awdcli.study.figures import axis_label, split_unit


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def cell_label(cell: Mapping, keys: Optional[Sequence[str]] = None) -> str:
    """``{layout: O-L-O, soil: loam} -> 'O-L-O, loam'`` (dotted keys keep their last part)."""
    keys = list(cell) if keys is None else keys
    parts = [(f"{k.rsplit('.', 1)[-1]} {cell[k]}" if "." in k else str(cell[k])) for k in keys if k in cell]
    return ", ".join(parts) or "all cases"


#: Field-name suffixes whose unit awdcli shows but does not convert (Bekker moduli).
_SHOWN_UNITS = (("_N_per_cm_n1", "N/cm^(n+1)"), ("_N_per_cm_n2", "N/cm^(n+2)"))
_SUFFIXES = ("_g_per_cm3", "_N_per_cm2", "_N_per_cm3", "_kmh", "_mps", "_kPa", "_bar", "_Pa",
             "_deg", "_rad", "_mm", "_cm", "_kg", "_pct", "_kN", "_N", "_m")


def parameter_label(path: str) -> str:
    """Axis label of a sampled parameter: ``'soil.cohesion_N_per_cm2' -> 'soil cohesion [N/cm^2]'``."""
    unit = field_unit(path)
    head, last = path.rsplit(".", 1) if "." in path else ("", path)
    text = last
    for suffix, shown in _SHOWN_UNITS:
        if last.endswith(suffix):
            text, unit = last[: -len(suffix)], shown
    if unit and text == last:
        text = next((last[: -len(x)] for x in _SUFFIXES if last.endswith(x)), last)
    text = f"{head.split('.')[0]} {text.replace('_', ' ')}".strip()
    return f"{text} [{unit or '-'}]"


def _title(study: str, text: str) -> str:
    return f"{study}: {text}" if study else text


def _varying(cell_keys: Sequence[str], frame: pd.DataFrame) -> list[str]:
    return [k for k in cell_keys if k in frame and frame[k].astype(str).nunique() > 1] or list(cell_keys)


def _bars(ax, labels, mid, lo, hi, colour="tab:blue", texts=None, inside=False):
    x = np.arange(len(labels))
    mid, lo, hi = (np.asarray(v, dtype=float) for v in (mid, lo, hi))
    err = np.vstack([np.maximum(mid - lo, 0), np.maximum(hi - mid, 0)])
    ax.bar(x, np.nan_to_num(mid), 0.7, color=colour, alpha=0.85)
    ax.errorbar(x, mid, yerr=np.nan_to_num(err), fmt="none", ecolor="black", capsize=4, lw=1.2)
    for i, t in enumerate(texts or []):
        if inside:  # along the bar, so that neighbouring labels never overlap
            ax.annotate(t, (x[i], 0.5 * np.nan_to_num(mid[i])), ha="center", va="center", fontsize=8,
                        rotation=90, color="white")
            continue
        top = hi[i] if np.isfinite(hi[i]) else (mid[i] if np.isfinite(mid[i]) else 0.0)
        ax.annotate(t, (x[i], top), ha="center", va="bottom", fontsize=8, xytext=(0, 3),
                    textcoords="offset points")
    ax.set_xticks(x)
    ax.set_xticklabels(labels, rotation=30 if max((len(s) for s in labels), default=0) > 8 else 0, ha="right"
                       if max((len(s) for s in labels), default=0) > 8 else "center")
    ax.grid(axis="y", alpha=0.3)


def rating_bars_figure(rob: pd.DataFrame, metric: str, cell_keys: Sequence[str], study: str = ""):
    """Median rating [%] of every cell against its reference, P5-P95 whiskers, P(beats) labels."""
    plt = _plt()
    r = rob[rob["metric"] == metric]
    keys = _varying(cell_keys, r)
    labels = [cell_label(rec, keys) for rec in r.to_dict(orient="records")]
    fig, ax = plt.subplots(figsize=(max(6.0, 1.0 + 0.8 * len(labels)), 4.8))
    texts = ["reference" if not np.isfinite(p) else f"P(beats) {p:.2f}" for p in r["p_beats"].astype(float)]
    _bars(ax, labels, r["rating_p50_pct"].astype(float), r["rating_p5_pct"].astype(float),
          r["rating_p95_pct"].astype(float), texts=texts, inside=True)
    ax.axhline(100.0, color="grey", ls="--", lw=1)
    ref = r["reference"].iloc[0] if len(r) else "the reference"
    ax.set_ylabel(f"Rating of {split_unit(metric)[0]} [%]")
    ax.set_title(_title(study, f"{split_unit(metric)[0].capitalize()} rated against {ref} = 100 %\n"
                        "bar: median of the paired ratings, whiskers: P5-P95"))
    return fig


def uncertainty_bars_figure(unc: pd.DataFrame, metric: str, cell_keys: Sequence[str],
                            criteria: Sequence[str] = (), weight_N: Optional[float] = None, study: str = ""):
    """Median of ``metric`` per cell with P5-P95 whiskers and the go thresholds of the metric."""
    plt = _plt()
    u = unc[unc["metric"] == metric]
    keys = _varying(cell_keys, u)
    labels = [cell_label(rec, keys) for rec in u.to_dict(orient="records")]
    fig, ax = plt.subplots(figsize=(max(6.0, 1.0 + 0.8 * len(labels)), 4.8))
    _bars(ax, labels, u["p50"].astype(float), u["p5"].astype(float), u["p95"].astype(float))
    for text in criteria:
        m, op, value, by_weight = parse_criterion(text)
        if m != metric:
            continue
        limit = value * weight_N if by_weight and weight_N else (None if by_weight else value)
        if limit is not None:
            ax.axhline(limit, color="tab:red", ls="--", lw=1.2, label=f"go: {text}")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12))
    ax.set_ylabel(axis_label(metric))
    ax.set_title(_title(study, f"{split_unit(metric)[0].capitalize()}: median, whiskers P5-P95"))
    return fig


def go_probability_figure(go: pd.DataFrame, cell_keys: Sequence[str], study: str = ""):
    """Probability of each criterion (and of go) per cell, with 95 % binomial whiskers."""
    plt = _plt()
    crits = list(dict.fromkeys(go["criterion"]))
    frame = go[go["criterion"] == crits[0]] if crits else go
    keys = _varying(cell_keys, frame)
    cell_list = [dict(zip(cell_keys, k if isinstance(k, tuple) else (k,)))
                 for k in dict.fromkeys(map(tuple, frame[list(cell_keys)].astype(str).to_numpy()))] \
        if cell_keys else [{}]
    labels = [cell_label(c, keys) for c in cell_list]
    fig, ax = plt.subplots(figsize=(max(6.0, 1.0 + 0.9 * len(labels) * max(1, len(crits)) ** 0.5), 4.8))
    width = 0.8 / max(len(crits), 1)
    colours = plt.get_cmap("tab10")
    for j, c in enumerate(crits):
        g = go[go["criterion"] == c]
        ps, los, his = [], [], []
        for cell in cell_list:
            hit = g
            for k, v in cell.items():
                hit = hit[hit[k].astype(str) == str(v)]
            for out, col in ((ps, "probability"), (los, "ci95_low"), (his, "ci95_high")):
                out.append(float(hit[col].iloc[0]) if len(hit) else np.nan)
        x = np.arange(len(cell_list)) + (j - (len(crits) - 1) / 2) * width
        p, lo, hi = np.asarray(ps), np.asarray(los), np.asarray(his)
        ax.bar(x, np.nan_to_num(p), width * 0.92, color=colours(j % 10), label=c)
        ax.errorbar(x, p, yerr=np.nan_to_num(np.vstack([p - lo, hi - p])), fmt="none", ecolor="black", capsize=3)
        for xi, pi, top in zip(x, p, hi):
            ax.annotate("n/a" if not np.isfinite(pi) else f"{pi:.2f}", (xi, np.nan_to_num(top)),
                        ha="center", va="bottom", fontsize=7, xytext=(0, 2), textcoords="offset points")
    ax.set_xticks(np.arange(len(cell_list)))
    ax.set_xticklabels(labels, rotation=30 if max(map(len, labels), default=0) > 8 else 0)
    ax.set_ylim(0, 1.12)
    ax.set_ylabel("Probability [-]")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=min(3, len(crits)))
    ax.grid(axis="y", alpha=0.3)
    ax.set_title(_title(study, "Probability of go (whiskers: 95 % Wilson interval)"))
    return fig


def _panels(n: int, width: float = 4.0, height: float = 3.2):
    plt = _plt()
    ncol = min(n, 4)
    nrow = math.ceil(n / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(width * ncol, height * nrow + 0.6), squeeze=False,
                             layout="constrained")
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def sobol_figure(sens: pd.DataFrame, metric: str, cell_keys: Sequence[str], study: str = ""):
    """First-order (S1) and total (ST) Sobol' indices per parameter, one panel per cell."""
    s = sens[sens["metric"] == metric]
    groups = cells(s.assign(sample=0), cell_keys)
    keys = _varying(cell_keys, s)
    fig, axes = _panels(len(groups))
    for ax, (cell, df) in zip(axes, groups):
        names = list(df["parameter"])
        x = np.arange(len(names))
        for off, col, colour in ((-0.2, "S1", "tab:blue"), (0.2, "ST", "tab:orange")):
            v = df[col].to_numpy(dtype=float)
            ax.bar(x + off, np.nan_to_num(v), 0.38, color=colour, label="first order S1" if col == "S1"
                   else "total ST")
            ax.errorbar(x + off, v, yerr=np.nan_to_num(df[f"{col}_conf"].to_numpy(dtype=float)), fmt="none",
                        ecolor="black", capsize=3, lw=1)
        ax.set_xticks(x)
        ax.set_xticklabels([parameter_label(n).split(" [")[0] for n in names], rotation=30, ha="right", fontsize=8)
        ax.set_ylim(min(0.0, np.nanmin(df[["S1", "ST"]].to_numpy(dtype=float), initial=0.0) - 0.05), 1.1)
        ax.set_ylabel("Sobol' index [-]")
        ax.set_title(cell_label(cell, keys), fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper left")
    fig.suptitle(_title(study, f"Sobol' indices of {split_unit(metric)[0]} (whiskers: 95 % bootstrap)"))
    return fig


def tornado_figure(sens: pd.DataFrame, metric: str, cell_keys: Sequence[str], study: str = ""):
    """Spearman rank correlation of ``metric`` with each parameter, largest first, per cell."""
    s = sens[sens["metric"] == metric]
    groups = cells(s.assign(sample=0), cell_keys)
    keys = _varying(cell_keys, s)
    fig, axes = _panels(len(groups), 4.2, 0.5 + 0.45 * s["parameter"].nunique())
    for ax, (cell, df) in zip(axes, groups):
        df = df.assign(a=df["rank_correlation"].abs()).sort_values("a")
        v = df["rank_correlation"].to_numpy(dtype=float)
        ax.barh(np.arange(len(v)), np.nan_to_num(v), color=np.where(v >= 0, "tab:blue", "tab:red"))
        ax.set_yticks(np.arange(len(v)))
        ax.set_yticklabels([parameter_label(n).split(" [")[0] for n in df["parameter"]], fontsize=8)
        ax.axvline(0, color="black", lw=0.8)
        ax.set_xlim(-1, 1)
        ax.set_xlabel("Rank correlation [-]")
        ax.set_title(cell_label(cell, keys), fontsize=10)
        ax.grid(axis="x", alpha=0.3)
    fig.suptitle(_title(study, f"Rank correlation of {split_unit(metric)[0]} with the sampled parameters"))
    return fig


def mobility_map_figure(data: pd.DataFrame, x: str, y: str, z: str, cell_keys: Sequence[str],
                        criteria: Sequence[str] = (), study: str = ""):
    """Contours of ``E[z | x, y]`` (``z = 'go'``: the probability of go) per cell, with the
    sampled points (filled: go, open: no go)."""
    plt = _plt()
    groups = cells(data, cell_keys)
    keys = _varying(cell_keys, data)
    fig, axes = _panels(len(groups), 4.0, 3.4)
    is_go = z == "go"
    levels = np.linspace(0, 1, 11) if is_go else None
    if not is_go:
        allz = pd.to_numeric(data[z], errors="coerce").to_numpy(dtype=float) if z in data else np.array([0.0])
        allz = allz[np.isfinite(allz)]
        lo, hi = (allz.min(), allz.max()) if allz.size else (0.0, 1.0)
        levels = np.linspace(lo, hi if hi > lo else lo + 1.0, 11)
    cs = None
    for ax, (cell, df) in zip(axes, groups):
        xs, ys = df[x].to_numpy(dtype=float), df[y].to_numpy(dtype=float)
        if is_go:
            zs = go_passes(df, criteria).to_numpy(dtype=float)
        else:
            zs = np.array(pd.to_numeric(df[z], errors="coerce"), dtype=float)
            zs[df["status"].astype(str).to_numpy() != "ok"] = np.nan
        if np.isfinite(zs).sum() >= 3 and np.ptp(xs) > 0 and np.ptp(ys) > 0:
            X, Y, Z = kernel_map(xs, ys, zs)
            cs = ax.contourf(X, Y, Z, levels=levels, cmap="RdYlGn", extend="neither")
            ax.contour(X, Y, Z, levels=[0.5] if is_go else levels[::2], colors="black", linewidths=0.6)
        if is_go:
            go = zs == 1.0
            ax.scatter(xs[go], ys[go], s=10, c="black", marker="o", label="go")
            ax.scatter(xs[~go], ys[~go], s=10, facecolors="none", edgecolors="black", marker="o",
                       label="no go / failed")
        else:
            ax.scatter(xs, ys, s=6, c="black", label="samples")
        ax.set_xlabel(parameter_label(x), fontsize=9)
        ax.set_ylabel(parameter_label(y), fontsize=9)
        ax.set_title(cell_label(cell, keys), fontsize=10)
    axes[0].legend(fontsize=7, loc="lower right")
    if cs is not None:
        cb = fig.colorbar(cs, ax=axes, shrink=0.9)
        cb.set_label("P(go) [-]" if is_go else axis_label(z))
    what = "Probability of go" if is_go else split_unit(z)[0].capitalize()
    fig.suptitle(_title(study, f"Mobility map: {what} over {parameter_label(x).split(' [')[0]} and "
                        f"{parameter_label(y).split(' [')[0]} (kernel-smoothed, others averaged)"))
    return fig

