"""A tune checked against its base study: variables, objectives, constraints, references.

:func:`build_problem` checks everything before a trial runs (exit code 2 on bad input):
every variable path at its bounds and choices builds every case of the study, every metric
is known, every case selection selects cases.  :func:`evaluate` turns a trial's summary
table into objective values and constraint violations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Sequence

import numpy as np
import pandas as pd

from awdcli.config.schemas.tune import ConstraintConfig, ObjectiveConfig, TuneConfig, VariableConfig
from awdcli.config.tuning import TuneSource
from awdcli.errors import InputError
from awdcli.study.paths import check_values
from awdcli.study.runner import DEFAULT_RUNNER, Runner
from awdcli.study.spec import PreparedStudy


@dataclass
class TuneProblem:
    """A validated tune."""

    name: str
    description: str
    source: TuneSource
    runner: Runner
    base: PreparedStudy  # the study without trial values (case ids, columns)
    rows: list[dict[str, str]] = field(default_factory=list)  # selection columns per case

    @property
    def tune(self) -> TuneConfig:
        return self.source.tune

    @property
    def variables(self) -> list[VariableConfig]:
        return self.tune.variables

    @property
    def objectives(self) -> list[ObjectiveConfig]:
        return self.tune.objectives

    @property
    def constraints(self) -> list[ConstraintConfig]:
        return self.tune.constraints

    @property
    def metrics(self) -> list[str]:
        """Metrics the objectives and constraints need."""
        out: list[str] = []
        for item in [*self.objectives, *self.constraints]:
            if item.metric not in out:
                out.append(item.metric)
        return out

    @property
    def file(self) -> Path:
        return self.source.file

    def case_ids(self) -> list[str]:
        return [c.case_id for c in self.base.cases]


def _rows(study: PreparedStudy) -> list[dict[str, str]]:
    rows = []
    for c in study.cases:
        row = {k: str(v) for k, v in c.descriptors.items()}
        row.update({k: str(v) for k, v in c.varied.items()})
        row["manoeuvre_type"] = c.manoeuvre_type
        row["case_id"] = c.case_id
        rows.append(row)
    return rows


def _matches(row: dict[str, str], where: dict[str, Any]) -> bool:
    for k, v in where.items():
        allowed = v if isinstance(v, list) else [v]
        if row.get(k) not in {_text(a) for a in allowed}:
            return False
    return True


def _text(v: Any) -> str:
    if isinstance(v, bool):
        return "on" if v else "off"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def selected(problem_rows: Sequence[dict[str, str]], where: dict[str, Any]) -> list[str]:
    """Case ids of the rows matching ``where`` (every case for an empty selection)."""
    return [r["case_id"] for r in problem_rows if _matches(r, where)]


def _variable_values(v: VariableConfig) -> list[Any]:
    if v.type == "categorical":
        return list(v.choices or [])
    if v.type == "int":
        return [int(v.low), int(v.high)]
    return [float(v.low), float(v.high)]


def build_problem(source: TuneSource, runner: Runner = DEFAULT_RUNNER) -> TuneProblem:
    """Check a tune against its study and prepare the base study.

    Raises
    ------
    InputError
        An unknown or impossible variable path or value, an unknown metric, a case
        selection or weight naming no case, a bad reference.
    """
    from awdcli.metrics.registry import group_of
    from awdcli.study.load import prepare_study
    from awdcli.study.tables import DIAGNOSTICS

    file = source.file
    tune = source.tune
    for i, var in enumerate(tune.variables):
        for value in _variable_values(var):
            check_values(source.study, {var.path: value}, file, f"tune.variables[{i}].path")
    by_name = {v.label: v for v in tune.variables} | {v.path: v for v in tune.variables}
    for i, point in enumerate(tune.start):
        for key, value in point.items():
            var = by_name[key]
            ok = (value in (var.choices or [])) if var.type == "categorical" else (
                isinstance(value, (int, float)) and not isinstance(value, bool) and var.low <= value <= var.high)
            if not ok:
                raise InputError(f"{value!r} is outside the variable's range or choices", file,
                                 f"tune.start[{i}].{key}")
    for what, items in (("objectives", tune.objectives), ("constraints", tune.constraints)):
        for i, item in enumerate(items):
            try:
                if item.metric not in DIAGNOSTICS:  # a run diagnostic is in every summary
                    group_of(item.metric)
            except ValueError as exc:
                raise InputError(str(exc), file, f"tune.{what}[{i}].metric") from None
    for name, values in tune.references.items():
        clash = sorted(set(values) & set(source.study.matrix))
        if clash:
            raise InputError(f"{clash[0]!r} is varied by the study's matrix", file, f"tune.references.{name}")
        check_values(source.study, values, file, f"tune.references.{name}")
    metrics = [m.metric for m in [*tune.objectives, *tune.constraints] if m.metric not in DIAGNOSTICS]
    base = prepare_study(source.study, runner=runner, metrics=metrics)
    problem = TuneProblem(source.name, source.description, source, runner, base, _rows(base))
    columns = set().union(*(r.keys() for r in problem.rows)) if problem.rows else {"case_id"}
    ids = set(problem.case_ids())
    for what, items in (("objectives", tune.objectives), ("constraints", tune.constraints)):
        for i, item in enumerate(items):
            bad = [k for k in item.where if k not in columns]
            if bad:
                raise InputError(f"{bad[0]!r} is not a column of the study's cases ({', '.join(sorted(columns))})",
                                 file, f"tune.{what}[{i}].where")
            chosen = selected(problem.rows, item.where)
            if not chosen:
                raise InputError("selects no case of the study", file, f"tune.{what}[{i}].where")
            if item.weights is not None:
                unknown = [k for k in item.weights if k not in ids]
                if unknown:
                    raise InputError(f"{unknown[0]!r} is not a case id (cases: {', '.join(sorted(ids))})",
                                     file, f"tune.{what}[{i}].weights")
                missing = [c for c in chosen if c not in item.weights]
                if missing:
                    raise InputError(f"no weight for the selected case {missing[0]!r}", file,
                                     f"tune.{what}[{i}].weights")
    return problem


# --- evaluation -------------------------------------------------------------------------------

def reduce_values(values: dict[str, float], how: str, weights: Optional[dict[str, float]] = None) -> float:
    """One number from per-case values [metric unit]: mean, min, max, sum, weighted_sum, spread."""
    x = np.array(list(values.values()), dtype=float)
    if how == "mean":
        return float(np.mean(x))
    if how == "min":
        return float(np.min(x))
    if how == "max":
        return float(np.max(x))
    if how == "sum":
        return float(np.sum(x))
    if how == "spread":
        return float(np.max(x) - np.min(x))
    if how == "weighted_sum":
        return float(sum(float((weights or {})[k]) * v for k, v in values.items()))
    raise ValueError(f"unknown reduction {how!r}")


@dataclass
class Evaluation:
    """A trial's objective values, constraint values and violations (<= 0 feasible)."""

    objectives: list[float]
    constraint_values: list[float]
    violations: list[float]
    error: Optional[str] = None

    @property
    def feasible(self) -> bool:
        return self.error is None and all(v <= 0.0 for v in self.violations)


def _per_case(summary: pd.DataFrame, ids: Sequence[str], metric: str) -> tuple[dict[str, float], Optional[str]]:
    rows = summary.set_index("case_id")
    out: dict[str, float] = {}
    for cid in ids:
        if cid not in rows.index:
            return out, f"case {cid} is missing"
        status = str(rows.at[cid, "status"])
        if status != "ok":
            return out, f"case {cid} {status}"
        v = float(rows.at[cid, metric]) if metric in rows.columns else math.nan
        if not math.isfinite(v):
            return out, f"{metric} is not available for case {cid}"
        out[cid] = v
    return out, None


def evaluate(problem: TuneProblem, summary: pd.DataFrame) -> Evaluation:
    """Objectives and constraints of one trial from its summary table (one row per case)."""
    objs: list[float] = []
    error = None
    for o in problem.objectives:
        vals, why = _per_case(summary, selected(problem.rows, o.where), o.metric)
        error = error or why
        objs.append(reduce_values(vals, o.reduce, o.weights) if why is None else math.nan)
    cvals: list[float] = []
    viol: list[float] = []
    for c in problem.constraints:
        vals, why = _per_case(summary, selected(problem.rows, c.where), c.metric)
        error = error or why
        if why is not None:
            cvals.append(math.nan)
            viol.append(math.inf)
            continue
        xs = list(vals.values()) if c.reduce == "all" else [reduce_values(vals, c.reduce, c.weights)]
        pairs = [(x - c.max, x) for x in xs if c.max is not None]
        pairs += [(c.min - x, x) for x in xs if c.min is not None]
        worst = max(pairs)  # reported: the reduced value, or for "all" the case farthest out
        cvals.append(float(worst[1]))
        viol.append(float(worst[0]))
    return Evaluation(objs, cvals, viol, error)
