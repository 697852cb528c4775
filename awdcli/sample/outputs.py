"""The sampled study's tables and figures, computed from the stored results of a run.

The same function serves ``awdcli run`` (after the cases) and ``awdcli report`` (re-rendering
without simulating): it reads ``summary.parquet``, ``samples.csv`` and
``sample.resolved.yaml`` and writes ``uncertainty.csv``, ``go.csv``, ``robustness.csv``,
``sensitivity.csv`` and the charts in ``figures/``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from awdcli.errors import InputError
from awdcli.outputs import save_figure, write_table
from awdcli.sample import figures as charts
from awdcli.sample.analysis import (SAMPLE_KEY, go_table, robustness_table, sensitivity_table,
                                    uncertainty_table)
from awdcli.sample.plan import PLAN_FILE, SAMPLES_FILE, TABLES
from awdcli.study.report import read_resolved, read_run_document, read_summary
from awdcli.study.tables import DIAGNOSTICS

_NOT_METRICS = {"case_id", "status", "wall_time_s", "hash", SAMPLE_KEY, "layout", "soil", "manoeuvre",
                *DIAGNOSTICS, "limit_events"}  # run diagnostics, not metrics


@dataclass
class SampleReport:
    """What :func:`evaluate` wrote."""

    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    figures: list[Path] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)


def is_sampled(run_dir: str | Path) -> bool:
    """True when ``run_dir`` holds a sampled study."""
    return (Path(run_dir) / PLAN_FILE).is_file()


def read_plan(run_dir: str | Path) -> dict[str, Any]:
    """The ``sample.resolved.yaml`` of a run directory."""
    return read_run_document(run_dir, PLAN_FILE, "names", f"not a sampled run (no {PLAN_FILE})",
                             "not a resolved sample file")


def sampled_data(run_dir: str | Path, plan: dict[str, Any]) -> tuple[pd.DataFrame, list[str]]:
    """The summary joined with the parameter values of each case, and the metric columns."""
    root = Path(run_dir)
    summary = read_summary(root)
    try:
        samples = pd.read_csv(root / SAMPLES_FILE)
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read {SAMPLES_FILE}: {exc}", file=root) from None
    names = list(plan["names"])
    skip = _NOT_METRICS | set(plan["cell_keys"]) | set(names)
    metrics = [c for c in summary.columns if c not in skip and pd.api.types.is_numeric_dtype(summary[c])]
    data = summary.merge(samples[["case_id", *names, "weight_N"]], on="case_id", how="left")
    return data, metrics


def evaluate(run_dir: str | Path, figures: bool = True) -> SampleReport:
    """Write the sampled study's tables (and figures) of ``run_dir`` from its stored results."""
    root = Path(run_dir)
    plan = read_plan(root)
    study = (read_resolved(root).get("study") or {}).get("name") or ""
    data, metrics = sampled_data(root, plan)
    keys = list(plan["cell_keys"])
    names = list(plan["names"])
    rep = SampleReport()
    rep.tables["uncertainty.csv"] = uncertainty_table(data, keys, metrics)
    if plan.get("go"):
        rep.tables["go.csv"] = go_table(data, keys, plan["go"])
    if plan.get("robustness"):
        rep.tables["robustness.csv"] = robustness_table(data, keys, plan["robustness"])
    rep.tables["sensitivity.csv"] = sensitivity_table(
        data, keys, metrics, names, saltelli=plan["design"] == "saltelli",
        second_order=bool(plan.get("second_order")), seed=int(plan.get("seed") or 0))
    for name in TABLES:
        stale = root / name
        if name not in rep.tables and stale.exists():
            stale.unlink()
    for name, table in rep.tables.items():
        write_table(table, root / name)
    if figures:
        rep.figures, rep.errors = _render(root, plan, data, rep.tables, study)
    return rep


def _render(root: Path, plan: dict, data: pd.DataFrame, tables: dict[str, pd.DataFrame],
            study: str) -> tuple[list[Path], list[str]]:
    keys = list(plan.get("label_keys") or plan["cell_keys"])
    out, errors = [], []
    (root / "figures").mkdir(parents=True, exist_ok=True)
    weight = data["weight_N"].astype(float)
    weight_N = float(np.nanmedian(weight)) if np.isfinite(weight).any() else None
    for spec in plan.get("figures") or []:
        t = spec["type"]
        try:
            if t == "rating_bars":
                fig = charts.rating_bars_figure(tables["robustness.csv"], spec["metric"], keys, study)
            elif t == "uncertainty_bars":
                fig = charts.uncertainty_bars_figure(tables["uncertainty.csv"], spec["metric"], keys,
                                                     plan.get("go") or [], weight_N, study)
            elif t == "go_probability":
                fig = charts.go_probability_figure(tables["go.csv"], keys, study)
            elif t == "sobol":
                fig = charts.sobol_figure(tables["sensitivity.csv"], spec["metric"], keys, study)
            elif t == "tornado":
                fig = charts.tornado_figure(tables["sensitivity.csv"], spec["metric"], keys, study)
            else:
                fig = charts.mobility_map_figure(data, spec["x"], spec["y"], spec["z"], keys,
                                                 plan.get("go") or [], study)
            out.append(save_figure(fig, root / "figures" / f"{spec['name']}.png"))
        except Exception as exc:  # a chart that cannot be drawn is reported, the tables stand
            errors.append(f"figure {spec['name']}: {type(exc).__name__}: {exc}")
    return out, errors
