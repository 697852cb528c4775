"""Re-rendering a run's ratings and figures from its stored results (no simulation), and
merging the summaries of several runs for rated comparisons."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Sequence

import pandas as pd
import yaml

from awdcli.errors import InputError
from awdcli.metrics import MetricContext, rate
from awdcli.outputs import save_figure, write_table
from awdcli.study.engine import RESOLVED
from awdcli.study.figures import rating_chart, render_all
from awdcli.study.store import RunDir
from awdcli.study.tables import ratings_table


def read_summary(run_dir: str | Path) -> pd.DataFrame:
    """The summary of a run directory (Parquet preferred, else CSV)."""
    root = Path(run_dir)
    if not root.is_dir():
        raise InputError("no such run directory", file=root)
    for name in ("summary.parquet", "summary.csv"):
        p = root / name
        if p.exists():
            try:
                return pd.read_parquet(p) if p.suffix == ".parquet" else pd.read_csv(p)
            except Exception as exc:  # unreadable table
                raise InputError(f"cannot read the summary: {exc}", file=p) from None
    if (root / RESOLVED).exists():
        raise InputError("the run has no summary yet: it was interrupted or is still running "
                         "(run the study again to complete it)", file=root)
    raise InputError("not a run directory (no summary.parquet or summary.csv)", file=root)


def read_run_document(run_dir: str | Path, name: str, key: str, missing: str, wrong: str) -> dict[str, Any]:
    """The YAML mapping ``name`` of a run directory, which must hold ``key``.

    Raises
    ------
    InputError
        ``missing`` (naming the run directory) when the file cannot be read, ``wrong`` (naming
        the file) when it is not such a mapping, or the YAML error.
    """
    p = Path(run_dir) / name
    try:
        doc = yaml.safe_load(p.read_text(encoding="utf-8"))
    except OSError:
        raise InputError(missing, file=Path(run_dir)) from None
    except yaml.YAMLError as exc:
        raise InputError(f"unreadable: {exc}", file=p) from None
    if not isinstance(doc, dict) or key not in doc:
        raise InputError(wrong, file=p)
    return doc


def read_resolved(run_dir: str | Path) -> dict[str, Any]:
    """The ``study.resolved.yaml`` of a run directory."""
    return read_run_document(run_dir, RESOLVED, "cases", f"not a run directory (no {RESOLVED})",
                             "not a resolved study file")


@dataclass
class Report:
    figures: list[Path] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    ratings: Optional[pd.DataFrame] = None


def _context(d: dict) -> MetricContext:
    fields = set(MetricContext.__dataclass_fields__)
    kw = {k: v for k, v in (d or {}).items() if k in fields}
    for k in ("rolling_radius_m", "speeds_kmh", "pull_levels_N"):
        if isinstance(kw.get(k), list):
            kw[k] = tuple(kw[k])
    kw.pop("extra", None)
    return MetricContext(**kw)


def rerender(run_dir: str | Path) -> Report:
    """Write ``ratings.csv`` and ``figures/`` again from the stored summary and time histories."""
    doc = read_resolved(run_dir)
    summary = read_summary(run_dir)
    run = RunDir(run_dir)
    with run.lock():
        return _rerender_locked(run, doc, summary)


def _rerender_locked(run: RunDir, doc: dict[str, Any], summary: pd.DataFrame) -> Report:
    ratings_spec = doc.get("ratings") or []
    ratings = ratings_table(summary, ratings_spec)
    write_table(ratings, run.root / "ratings.csv")
    contexts = {c["id"]: _context(c.get("metric_context")) for c in doc["cases"]}
    varied = list((doc.get("matrix") or {}).keys())
    name = (doc.get("study") or {}).get("name") or ""
    figure_format = (doc.get("output") or {}).get("figure_format") or "png"
    figs, errors = render_all(run, summary, ratings, ratings_spec, doc.get("figures") or [], contexts, varied,
                              name, figure_format)
    return Report(figs, errors, ratings)


def compare_runs(run_dirs: Sequence[str | Path], metric: str, reference: str,
                 group_by: Sequence[str] = ()) -> pd.DataFrame:
    """Merge the summaries of ``run_dirs`` and rate ``metric`` against ``reference``.

    ``reference`` is a case id (``RUN:CASE`` to pick a run, when ids repeat across runs) or
    ``column=value``.  A ``run`` column names the directory each row comes from.

    Raises
    ------
    InputError
        Unknown metric, reference or grouping column.
    """
    frames = []
    for d in run_dirs:
        s = read_summary(d).copy()
        s.insert(0, "run", Path(d).name)
        frames.append(s)
    merged = pd.concat(frames, ignore_index=True, sort=False)
    merged.insert(0, "key", merged["run"].astype(str) + ":" + merged["case_id"].astype(str))
    if metric not in merged.columns:
        metrics = [c for c in merged.columns if c not in ("key", "run", "case_id", "status", "wall_time_s", "hash")]
        raise InputError(f"unknown metric {metric!r} (the summaries hold: {', '.join(metrics)})",
                         "<command line>", "--metric")
    for g in group_by:
        if g not in merged.columns:
            raise InputError(f"no column {g!r} in the summaries", "<command line>", "--group-by")
    ref: Any
    if "=" in reference:
        k, _, v = reference.partition("=")
        if k not in merged.columns:
            raise InputError(f"no column {k!r} in the summaries", "<command line>", "--reference")
        ref = {k: v}
        if not (merged[k].astype(str) == v).any():
            raise InputError(f"no case has {k} = {v}", "<command line>", "--reference")
    elif reference in set(merged["key"]):
        ref = reference
    else:
        hits = merged.loc[merged["case_id"].astype(str) == reference, "key"].tolist()
        if not hits:
            raise InputError(f"no case {reference!r} in the runs", "<command line>", "--reference")
        if len(hits) > 1:
            raise InputError(f"case {reference!r} is in several runs; write RUN:CASE ({', '.join(hits)})",
                             "<command line>", "--reference")
        ref = hits[0]
    rated = rate(merged, metric, ref, list(group_by), id_column="key")
    extra = [c for c in ("run", "case_id", "layout", "soil", "manoeuvre", "status") if c in merged.columns]
    info = merged[["key", *[c for c in extra if c not in group_by]]]
    out = rated.merge(info, on="key", how="left")
    front = [*group_by, "run", "case_id"]
    rest = [c for c in out.columns if c not in front and c != "key"]
    return out[[*front, *rest]]


def compare_chart(table: pd.DataFrame, metric: str, group_by: Sequence[str], path: str | Path,
                  reference: str = "") -> Path:
    """Bar chart of a compare table (percentage labels), saved to ``path``.

    Bars are labelled by run and case id without the group values (``clay_O-L-O`` in the
    ``soil: clay`` cluster shows as ``O-L-O``), so a case keeps its colour across clusters.
    """
    t = table.rename(columns={"case_id": "case"}).copy()
    t["case_id"] = t["run"].astype(str) + ":" + t["case"].astype(str)

    def short(row) -> str:
        drop = {str(row[g]) for g in group_by}
        parts = [p for p in str(row["case"]).split("_") if p not in drop]
        return "_".join(parts) or str(row["case"])

    t["case_label"] = t.apply(short, axis=1) if len(t) else []
    summary = t[["case_id", "run", "case_label"]].copy()
    label = ["run", "case_label"] if t["run"].nunique() > 1 else ["case_label"]
    per = f" per {', '.join(group_by)}" if group_by else ""
    title = f"{metric}: rating against {reference} = 100 %{per}" if reference else None
    fig = rating_chart(t, metric, group_by, label, summary, title)
    return save_figure(fig, path)
