"""Execution of a prepared study: cache look-up, running, storing, summaries, ratings, figures."""

from __future__ import annotations

import datetime as _dt
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import pandas as pd
import yaml

from awdcli import __version__
from awdcli.metrics import compute_metrics
from awdcli.outputs import write_table, write_text
from awdcli.study.hashing import canonical
from awdcli.study.progress import StudyProgress, compile_notice
from awdcli.study.runner import CaseOutcome, CaseTask, runner_name, warm_up_all
from awdcli.study.spec import PreparedCase, PreparedStudy
from awdcli.study.store import RunDir
from awdcli.sim.limits import describe_limit_events
from awdcli.study.tables import ratings_table, summary_table

RESOLVED = "study.resolved.yaml"
#: The YAML writer of the resolved inputs (libyaml's when installed: the file holds every case).
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


@dataclass
class StudyRun:
    """The result of :func:`run_study`."""

    out: Path
    summary: pd.DataFrame
    ratings: pd.DataFrame
    figures: list[Path] = field(default_factory=list)
    computed: int = 0
    cached: int = 0
    failed: int = 0
    figure_errors: list[str] = field(default_factory=list)

    @property
    def exit_code(self) -> int:
        """0 when every case succeeded, 1 when some failed."""
        return 1 if self.failed else 0


def _request_key(case: PreparedCase) -> dict:
    return {"groups": list(case.request.groups), "singles": list(case.request.singles),
            "computed_by": [case.request.group_for(m) for m in case.request.singles],
            "context": canonical(case.context.__dict__)}


def context_dict(case: PreparedCase) -> dict[str, Any]:
    """The metric context of a case as plain data (for the resolved study file)."""
    d = dict(case.context.__dict__)
    for k, v in list(d.items()):
        if isinstance(v, tuple):
            d[k] = list(v)
    return canonical(d)


def resolved_document(study: PreparedStudy) -> dict[str, Any]:
    """The content of ``study.resolved.yaml``."""
    s = study.spec
    return {
        "awdcli_version": __version__,
        "created_utc": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "study": {"name": s.name, "description": s.description, "file": s.file},
        "runner": runner_name(study.runner),
        "matrix": canonical(dict(s.matrix)),
        "zip": [list(z) for z in s.zip],
        "exclude": canonical(list(s.exclude)),
        "metrics": list(s.metrics),
        "ratings": canonical(study.ratings),
        "figures": canonical(study.figures),
        "output": {"format": s.output_format, "figure_format": s.figure_format},
        "cases": [
            {
                "id": c.case_id,
                "hash": c.case_hash,
                "varied": canonical(c.varied),
                "descriptors": dict(c.descriptors),
                "manoeuvre": c.manoeuvre_type,
                "metric_context": context_dict(c),
                "case": canonical(c.resolved),
            }
            for c in study.cases
        ],
    }


def _from_cache(run: RunDir, case: PreparedCase) -> Optional[CaseOutcome]:
    doc = run.read_result(case.case_id)
    if not doc or doc.get("hash") != case.case_hash or doc.get("status") != "ok":
        return None
    if run.timeseries_path(case.case_id) is None:
        return None
    metrics = doc.get("metrics") or {}
    notes = list(doc.get("notes") or [])
    if doc.get("metric_request") != _request_key(case):
        ch = run.load_timeseries(case.case_id)
        metrics, notes = compute_metrics(ch, case.context, case.request)
    metrics = {k: (float("nan") if v is None else float(v)) for k, v in metrics.items()}
    return CaseOutcome(case.case_id, case.case_hash, "ok", metrics=metrics, notes=notes,
                       meta=doc.get("meta") or {}, wall_time_s=float(doc.get("wall_time_s") or 0.0),
                       cached=True)


def run_study(
    study: PreparedStudy,
    out: str | Path,
    executor,
    force: bool = False,
    progress: bool = True,
    figures: bool = True,
    wait_for_lock: bool = False,
) -> StudyRun:
    """Run every case of ``study`` not already in the cache of ``out`` and write all outputs.

    Parameters
    ----------
    study : PreparedStudy
        From :func:`awdcli.study.spec.prepare`.
    out : path
        The run directory (created).
    executor
        A :mod:`awdcli.study.executors` executor.
    force : bool
        Recompute cached cases too.
    progress : bool
        Show progress on stderr.
    figures : bool
        Render the figures.
    wait_for_lock : bool
        Wait for another process writing into ``out`` instead of refusing (identical tuning
        trials of two workers share one run directory).
    """
    run = RunDir(out)
    with run.lock(wait=wait_for_lock):
        return _run_locked(study, run, executor, force, progress, figures)


def _same_study(old: Optional[dict], new: dict) -> bool:
    """True when two resolved study documents describe the same study (creation time aside)."""
    if not isinstance(old, dict):
        return False
    old, new = ({k: v for k, v in d.items() if k != "created_utc"} for d in (old, new))
    return canonical(old) == canonical(new)


def _previous_resolved(run: RunDir) -> Optional[dict]:
    try:
        return yaml.safe_load((run.root / RESOLVED).read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError):
        return None


def _run_locked(study: PreparedStudy, run: RunDir, executor, force: bool, progress: bool,
                figures: bool) -> StudyRun:
    run.remove_partial_files()
    text = yaml.dump(resolved_document(study), Dumper=_DUMPER, sort_keys=False, allow_unicode=True)
    if not _same_study(_previous_resolved(run), yaml.safe_load(text)):
        run.remove_aggregates()  # tables and charts of another study: stale from now on
    write_text(run.root / RESOLVED, text)
    outcomes: dict[str, CaseOutcome] = {}
    todo: list[CaseTask] = []
    by_id = {c.case_id: c for c in study.cases}
    for c in study.cases:
        hit = None if force else _from_cache(run, c)
        if hit is not None:
            outcomes[c.case_id] = hit
        else:
            todo.append(CaseTask(c.case_id, c.case_hash, c.resolved, study.runner, c.request, c.context))
    n_cached = len(outcomes)
    if todo:
        # the kernels are compiled (first use) or loaded here, once per kind of case and
        # visibly, not by every worker in silence inside its cases
        parallel = getattr(executor, "slots", 1) if getattr(executor, "name", "") == "local" else 1
        with compile_notice(enabled=progress):
            warm_up_all(study.runner, [t.case for t in todo], parallel,
                        say=(lambda msg: print(msg, file=sys.stderr, flush=True)) if progress else None)
    files: dict[str, str] = {}
    progress_dir = tempfile.mkdtemp(prefix="awdcli-progress-") if progress and todo else None
    if progress_dir is not None:
        for i, t in enumerate(todo):
            t.progress_file = files[t.case_id] = os.path.join(progress_dir, f"{i}.txt")
    prog = StudyProgress(len(todo), getattr(executor, "slots", 1), cached=n_cached, enabled=progress,
                         progress_files=files)
    fmt = study.spec.output_format
    runs = executor.run(todo)
    try:
        for oc in runs:
            case = by_id[oc.case_id]
            run.write_outcome(oc, fmt, {"metric_request": _request_key(case), "varied": canonical(case.varied)})
            oc.channels = None  # stored; free the memory
            outcomes[oc.case_id] = oc
            prog.case_done(oc.case_id, oc.status, oc.wall_time_s)
    except KeyboardInterrupt:
        # Ctrl-C while an outcome was being stored: hand it to the executor, which stops its
        # workers at once (closing the generator later would wait for the running cases)
        throw = getattr(runs, "throw", None)
        if throw is not None:
            try:
                throw(KeyboardInterrupt)
            except (KeyboardInterrupt, StopIteration):
                pass
        raise
    finally:
        prog.close()
        if progress_dir is not None:
            shutil.rmtree(progress_dir, ignore_errors=True)
    ordered = [outcomes[c.case_id] for c in study.cases]
    for o in ordered:
        if o.meta.get("limit_events"):
            print(f"warning: case {o.case_id}: device limit crossed: {describe_limit_events(o.meta['limit_events'])}",
                  file=sys.stderr)
    if progress:
        _print_notes(ordered)
    summary = summary_table(study, ordered)
    write_table(summary, run.root / "summary.csv")
    write_table(summary, run.root / "summary.parquet")
    ratings = ratings_table(summary, study.ratings)
    write_table(ratings, run.root / "ratings.csv")
    result = StudyRun(run.root, summary, ratings, computed=len(todo), cached=n_cached,
                      failed=sum(1 for o in ordered if not o.ok))
    if figures:
        from awdcli.study.figures import render_all

        result.figures, result.figure_errors = render_all(run, summary, ratings, study.ratings,
                                                          study.figures, _contexts(study),
                                                          study.varied_keys, study.spec.name,
                                                          study.spec.figure_format)
        for msg in result.figure_errors:
            print(f"warning: {msg}", file=sys.stderr)
    return result


def _print_notes(outcomes, limit: int = 10) -> None:
    """Metric groups that could not be evaluated (missing channels), once per message."""
    seen: dict[str, list[str]] = {}
    for o in outcomes:
        for n in o.notes:
            seen.setdefault(n, []).append(o.case_id)
    for i, (note, ids) in enumerate(seen.items()):
        if i == limit:
            print(f"note: {len(seen) - limit} more metric notes in cases/*/result.json", file=sys.stderr)
            break
        more = f" and {len(ids) - 1} more" if len(ids) > 1 else ""
        print(f"note: metrics {note} ({ids[0]}{more})", file=sys.stderr)


def _contexts(study: PreparedStudy) -> dict:
    return {c.case_id: c.context for c in study.cases}
