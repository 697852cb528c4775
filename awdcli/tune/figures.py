"""Tune charts: the Pareto front (``pareto.png``) and the convergence (``convergence.png``).

The Pareto chart plots the objectives against each other (two or more objectives: the
first two), or, for one objective, the objective against the first variable.  Feasible
trials are filled circles, infeasible ones red crosses, the front a line, the best trial a
star, and the references (library fluids, a reference layout) labelled black diamonds.
The convergence chart shows every trial's objective and the best feasible value so far,
with the references as dashed lines.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np
import pandas as pd

from awdcli.outputs import save_figure
from awdcli.study.figures import split_unit
from awdcli.tune.problem import TuneProblem


#: Units of variable paths that the metric names' suffixes do not cover.
_PATH_UNITS = [("_m2_per_s", "m²/s"), ("_per_s", "1/s"), ("_kg_per_m3", "kg/m³"), ("_per_K", "1/K")]


def _axis_label(name: str, goal: Optional[str] = None) -> str:
    text, unit = split_unit(name)
    for suffix, u in _PATH_UNITS:
        if name.endswith(suffix):
            text, unit = name[: -len(suffix)].replace("_", " "), u
            break
    lab = f"{text} [{unit}]"
    if goal:
        lab += "  (maximised)" if goal == "maximize" else "  (minimised)"
    return lab


def _objective_label(o) -> str:
    """``traction: mean max drawbar pull [N] (maximised)``."""
    text, unit = split_unit(o.metric)
    head = f"{o.name}: " if o.name else ""
    return f"{head}{o.reduce} {text} [{unit}]  ({'maximised' if o.goal == 'maximize' else 'minimised'})"


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _numeric(s: pd.Series) -> bool:
    return pd.to_numeric(s, errors="coerce").notna().all() and len(s) > 0


def pareto_figure(problem: TuneProblem, trials: pd.DataFrame, front: pd.DataFrame, refs: pd.DataFrame,
                  best: Optional[pd.Series], path: Path) -> Path:
    """Write the Pareto chart to ``path``."""
    plt = _plt()
    objs = problem.objectives
    done = trials[trials["state"] == "complete"]
    feas, infeas = done[done["feasible"]], done[~done["feasible"]]
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    if len(objs) >= 2:
        xname, yname = objs[0].label, objs[1].label
        ax.set_xlabel(_objective_label(objs[0]))
        ax.set_ylabel(_objective_label(objs[1]))
        title = "Pareto front"
    else:
        var = problem.variables[0]
        xname, yname = var.label, objs[0].label
        ax.set_xlabel(_axis_label(var.path.rsplit(".", 1)[-1]) + f"\n{var.label}")
        ax.set_ylabel(_objective_label(objs[0]))
        if var.scale == "log":
            ax.set_xscale("log")
        title = f"{objs[0].label} against {var.name or var.path.rsplit('.', 1)[-1]}"
    cat = not (_numeric(done[xname]) if len(done) else True)
    order: list[str] = []
    if cat:
        order = sorted({str(x) for x in done[xname]} | {str(x) for x in refs.get(xname, pd.Series([], dtype=object))
                                                          if x is not None and x == x})

    def xs(s: pd.Series):
        return [order.index(str(v)) for v in s] if cat else pd.to_numeric(s, errors="coerce")

    ax.scatter(xs(feas[xname]), feas[yname], s=28, color="tab:blue", label=f"feasible trial ({len(feas)})", zorder=3)
    if len(infeas):
        ax.scatter(xs(infeas[xname]), infeas[yname], s=30, color="tab:red", marker="x",
                   label=f"infeasible trial ({len(infeas)})", zorder=3)
    if len(objs) >= 2 and len(front) > 1:
        f = front.sort_values(xname)
        ax.plot(f[xname], f[yname], color="tab:blue", lw=1.2, alpha=0.7, label="Pareto front")
    if best is not None:
        ax.scatter(xs(pd.Series([best[xname]])), [best[yname]], s=200, marker="*", color="gold",
                   edgecolor="black", zorder=5, label=f"best feasible (trial {int(best['trial'])})")
    for _, r in refs.iterrows():
        x, y = r.get(xname), r.get(yname)
        if y is None or y != y:
            continue
        label = f"{r['reference']}" + ("" if r["feasible"] else " (infeasible)")
        if x is None or (isinstance(x, float) and x != x):
            ax.axhline(y, color="black", ls="--", lw=0.8)
            ax.annotate(label, (0.01, y), xycoords=("axes fraction", "data"), fontsize=8, va="bottom")
            continue
        xv = order.index(str(x)) if cat else float(x)
        ax.scatter([xv], [y], s=60, marker="D", color="black" if r["feasible"] else "white",
                   edgecolor="black", zorder=4)
        ax.annotate(label, (xv, y), textcoords="offset points", xytext=(6, 4), fontsize=9)
    if len(refs):
        ax.scatter([], [], s=60, marker="D", color="black", label="reference (hollow: infeasible)")
    if cat:
        ax.set_xticks(range(len(order)), order)
    ax.set_title(f"{problem.name}: {title}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    return save_figure(fig, path)


def convergence_figure(problem: TuneProblem, trials: pd.DataFrame, refs: pd.DataFrame, path: Path) -> Path:
    """Write the convergence chart (every objective against the trial number) to ``path``."""
    plt = _plt()
    objs = problem.objectives
    fig, axes = plt.subplots(len(objs), 1, figsize=(7.5, 3.2 * len(objs) + 0.6), squeeze=False, sharex=True)
    done = trials[trials["state"] == "complete"].sort_values("trial")
    for ax, o in zip(axes[:, 0], objs):
        feas = done[done["feasible"]]
        infeas = done[~done["feasible"]]
        ax.scatter(feas["trial"], feas[o.label], s=22, color="tab:blue", label="feasible trial", zorder=3)
        if len(infeas):
            ax.scatter(infeas["trial"], infeas[o.label], s=24, marker="x", color="tab:red",
                       label="infeasible trial", zorder=3)
        if len(feas):
            sign = 1.0 if o.goal == "maximize" else -1.0
            vals = np.where(done["feasible"], sign * done[o.label].to_numpy(dtype=float), -np.inf)
            run = sign * np.maximum.accumulate(vals)
            ok = np.isfinite(run)
            ax.step(done["trial"][ok], run[ok], where="post", color="tab:green", lw=1.6,
                    label="best feasible so far")
        for _, r in refs.iterrows():
            y = r.get(o.label)
            if y is None or y != y:
                continue
            ax.axhline(y, color="black", ls="--", lw=0.7, alpha=0.7)
            ax.annotate(str(r["reference"]) + ("" if r["feasible"] else " (infeasible)"), (1.0, y),
                        xycoords=("axes fraction", "data"), fontsize=8, ha="left", va="center")
        ax.set_title(_objective_label(o), fontsize=9)
        ax.set_ylabel(f"{o.reduce} [{split_unit(o.metric)[1]}]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    from matplotlib.ticker import MaxNLocator

    axes[-1, 0].xaxis.set_major_locator(MaxNLocator(integer=True))
    axes[-1, 0].set_xlabel("trial number [-]")
    fig.suptitle(f"{problem.name}: convergence ({len(done)} finished trials)")
    return save_figure(fig, path)
