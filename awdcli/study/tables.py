"""The summary table (one row per case) and the ratings table."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
import pandas as pd

from awdcli.metrics import rate
from awdcli.sim.limits import describe_limit_events
from awdcli.study.runner import CaseOutcome

#: Numeric run diagnostics of the summary beside the metrics: column -> key of the run's meta.
DIAGNOSTICS = {"energy_residual_pct": "energy_residual_pct"}


def summary_table(study, outcomes: Sequence[CaseOutcome]) -> pd.DataFrame:
    """``case_id``, the varied values, layout/soil/manoeuvre, the metrics, the run's
    ``energy_residual_pct`` (:mod:`awdcli.sim.energy`), ``status``, ``limit_events`` (the
    visco-lock limits the case crossed, empty if none), ``wall_time_s`` and ``hash``; rows in
    case order."""
    varied = list(study.spec.matrix)
    desc = [d for d in ("layout", "soil", "manoeuvre") if d not in varied]
    metric_cols: list[str] = []
    for o in outcomes:
        for k in o.metrics:
            if k not in metric_cols:
                metric_cols.append(k)
    rows = []
    for case, o in zip(study.cases, outcomes):
        row: dict[str, Any] = {"case_id": case.case_id}
        row.update({k: case.varied.get(k) for k in varied})
        row.update({d: case.descriptors.get(d) for d in desc})
        row.update({m: o.metrics.get(m, np.nan) for m in metric_cols})
        row.update({c: (o.meta or {}).get(k, np.nan) for c, k in DIAGNOSTICS.items()})
        row["status"] = o.status
        row["limit_events"] = describe_limit_events(o.meta.get("limit_events"))
        row["wall_time_s"] = round(float(o.wall_time_s), 3)
        row["hash"] = case.case_hash[:16]
        rows.append(row)
    cols = ["case_id", *varied, *desc, *metric_cols, *DIAGNOSTICS, "status", "limit_events",
            "wall_time_s", "hash"]
    df = pd.DataFrame(rows, columns=cols)
    for k in varied:  # one type per column (Parquet): mixed values become their labels
        kinds = {type(v) for v in df[k] if v is not None}
        if len(kinds) > 1 and not kinds <= {int, float}:
            df[k] = df[k].map(lambda v: None if v is None else str(v))
    for m in [*metric_cols, *DIAGNOSTICS]:
        df[m] = pd.to_numeric(df[m], errors="coerce").astype(float)
    return df


def ratings_table(summary: pd.DataFrame, ratings: Sequence[dict]) -> pd.DataFrame:
    """All rating entries stacked; group columns that an entry does not use are empty."""
    frames = []
    for r in ratings:
        if r["metric"] not in summary.columns:
            df = summary[["case_id", *r["group_by"]]].copy()
            df["metric"] = r["metric"]
            df["value"] = np.nan
            df["reference_case_id"] = None
            df["reference_value"] = np.nan
            df["rating_pct"] = np.nan
        else:
            df = rate(summary, r["metric"], r["reference"], r["group_by"])
        frames.append(df)
    base = ["case_id", "metric", "value", "reference_case_id", "reference_value", "rating_pct"]
    if not frames:
        return pd.DataFrame(columns=base)
    out = pd.concat(frames, ignore_index=True)
    groups = [c for c in out.columns if c not in base]
    return out[[*groups, *base]]
