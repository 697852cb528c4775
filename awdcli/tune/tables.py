"""Tables of a tune: trials, references, the Pareto front, and the choice of the best trial.

``trials.csv`` / ``trials.parquet`` hold one row per Optuna trial (every worker's): its
number and state, the variables (by label), the objectives, the constraint values, the
violations (``violation_<name>``, <= 0 within the bounds), ``feasible``, the case ids and
the run directory of the trial (relative to DIR).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pandas as pd

from awdcli.tune.problem import TuneProblem


def _rel(path: Any, out: Path) -> str:
    try:
        return str(Path(path).resolve().relative_to(out.resolve()))
    except (ValueError, TypeError):
        return str(path)


def _num(v: Any) -> float:
    return math.nan if v is None else float(v)


def trials_table(problem: TuneProblem, study, out: Path) -> pd.DataFrame:
    """One row per trial of the Optuna study, in trial order."""
    vlabels = [v.label for v in problem.variables]
    olabels = [o.label for o in problem.objectives]
    clabels = [c.label for c in problem.constraints]
    rows = []
    for t in study.get_trials(deepcopy=False):
        ua = {**t.user_attrs, **(t.user_attrs.get("result") or {})}
        row: dict[str, Any] = {"trial": t.number, "state": t.state.name.lower()}
        for lab in vlabels:
            row[lab] = t.params.get(lab)
        objs = ua.get("objectives") or [None] * len(olabels)
        for lab, v in zip(olabels, objs):
            row[lab] = _num(v)
        cv = ua.get("constraint_values") or [None] * len(clabels)
        viol = ua.get("violations") or [None] * len(clabels)
        for lab, v in zip(clabels, cv):
            row[lab] = _num(v)
        for lab, v in zip(clabels, viol):
            row[f"violation_{lab}"] = _num(v)
        row["feasible"] = bool(ua.get("feasible", False)) and t.state.name == "COMPLETE"
        row["error"] = ua.get("error") or ("interrupted" if ua.get("interrupted") else "")
        row["case_ids"] = ";".join(ua.get("case_ids") or [])
        row["run_dir"] = _rel(ua["run_dir"], out) if ua.get("run_dir") else ""
        row["wall_time_s"] = _num(ua.get("wall_time_s"))
        row["worker"] = ua.get("worker", "")
        row["retry_of"] = ua.get("retry_of")
        rows.append(row)
    cols = ["trial", "state", *vlabels, *olabels, *clabels, *[f"violation_{c}" for c in clabels],
            "feasible", "error", "case_ids", "run_dir", "wall_time_s", "worker", "retry_of"]
    df = pd.DataFrame(rows, columns=cols)
    for lab in [*olabels, *clabels, *[f"violation_{c}" for c in clabels], "wall_time_s"]:
        df[lab] = pd.to_numeric(df[lab], errors="coerce").astype(float)
    df["retry_of"] = pd.array(df["retry_of"], dtype="Int64")
    for v in problem.variables:  # one type per column (Parquet)
        if v.type == "categorical":
            df[v.label] = df[v.label].map(lambda x: None if x is None else str(x))
        else:
            df[v.label] = pd.to_numeric(df[v.label], errors="coerce")
    return df


def references_table(problem: TuneProblem, refs: Sequence, out: Path) -> pd.DataFrame:
    """One row per reference: its name, the variables' values in its cases, objectives, constraints."""
    rows = []
    for r in refs:
        ev = r.evaluation
        row: dict[str, Any] = {"reference": r.name}
        for v in problem.variables:
            x = r.at_paths.get(v.path)
            row[v.label] = None if x is None else (str(x) if v.type == "categorical" else x)
        row.update({o.label: x for o, x in zip(problem.objectives, ev.objectives)})
        row.update({c.label: x for c, x in zip(problem.constraints, ev.constraint_values)})
        row.update({f"violation_{c.label}": x for c, x in zip(problem.constraints, ev.violations)})
        row["feasible"] = ev.feasible
        row["error"] = ev.error or ""
        row["case_ids"] = ";".join(r.case_ids)
        row["run_dir"] = _rel(r.run_dir, out)
        rows.append(row)
    return pd.DataFrame(rows)


def pareto_mask(values: np.ndarray, goals: Sequence[str]) -> np.ndarray:
    """Rows of ``values`` (n x m) not dominated by another row, for the goals per column."""
    if len(values) == 0:
        return np.zeros(0, dtype=bool)
    sign = np.array([-1.0 if g == "maximize" else 1.0 for g in goals])
    x = values * sign  # all minimised
    keep = np.ones(len(x), dtype=bool)
    for i in range(len(x)):
        dominated = np.all(x <= x[i], axis=1) & np.any(x < x[i], axis=1)
        keep[i] = not dominated.any()
    return keep


def pareto_table(problem: TuneProblem, trials: pd.DataFrame) -> pd.DataFrame:
    """The feasible, non-dominated trials (for one objective: the best ones), best first."""
    goals = [o.goal for o in problem.objectives]
    olabels = [o.label for o in problem.objectives]
    ok = trials[(trials["state"] == "complete") & trials["feasible"]].copy()
    ok = ok.dropna(subset=olabels)
    if ok.empty:
        return ok
    mask = pareto_mask(ok[olabels].to_numpy(dtype=float), goals)
    front = ok[mask].copy()
    front = front.drop_duplicates(subset=olabels + [v.label for v in problem.variables])
    return front.sort_values(olabels[0], ascending=goals[0] == "minimize").reset_index(drop=True)


def best_trial(problem: TuneProblem, front: pd.DataFrame) -> pd.Series | None:
    """The best feasible trial: the optimum of one objective; of several, the front's trial
    nearest the ideal point (each objective scaled to [0, 1] over the front)."""
    if front.empty:
        return None
    olabels = [o.label for o in problem.objectives]
    if len(olabels) == 1:
        return front.iloc[0]
    x = front[olabels].to_numpy(dtype=float)
    span = x.max(axis=0) - x.min(axis=0)
    span[span == 0] = 1.0
    score = np.empty_like(x)
    for j, o in enumerate(problem.objectives):
        best = x[:, j].max() if o.goal == "maximize" else x[:, j].min()
        score[:, j] = np.abs(best - x[:, j]) / span[j]
    return front.iloc[int(np.argmin(np.linalg.norm(score, axis=1)))]
