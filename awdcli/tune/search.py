"""The search: an Optuna study in ``DIR/tune.sqlite3`` driving ordinary study runs.

Each trial asks Optuna for the variables, prepares the base study with them set on every
case (:func:`awdcli.study.load.prepare_study`), runs it with :func:`awdcli.study.engine.run_study`
in ``DIR/trials/<digest of the values>/`` (so equal values share their cached cases), and
tells Optuna the objectives; constraint violations go to the sampler through the trial's
user attributes (``violations``, <= 0 feasible).

Resuming: the Optuna study is loaded when it exists.  A trial left RUNNING by a process of
this host that no longer lives is marked failed (``interrupted``) and its values are queued
again, so its cases already computed come from the cache; finished trials are never
repeated.  Several ``awdcli tune`` processes on the same DIR share the study and its budget.
"""

from __future__ import annotations

import datetime
import json
import math
import os
import re
import socket
import threading
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Optional

from awdcli.errors import InputError
from awdcli.study.hashing import canonical
from awdcli.study.paths import value_at, values_digest
from awdcli.tune.problem import Evaluation, TuneProblem, evaluate

STORAGE = "tune.sqlite3"
#: Violation recorded for a constraint that could not be evaluated (treated as infeasible).
UNKNOWN_VIOLATION = 1.0e30


@dataclass
class TrialRecord:
    """One evaluated point (a trial or a reference)."""

    number: Optional[int]
    values: dict[str, Any]  # path -> value
    evaluation: Evaluation
    run_dir: Path
    case_ids: list[str]
    wall_time_s: float = 0.0
    name: str = ""
    at_paths: dict[str, Any] = field(default_factory=dict)  # variable path -> value in the first case


@dataclass
class TuneRun:
    """The result of :func:`run_tune`."""

    out: Path
    started: int = 0  # trials run by this command
    references: list[TrialRecord] = field(default_factory=list)
    stopped_by: str = "trials"


def _optuna():
    try:
        import optuna
    except ImportError:
        raise InputError("awdcli tune needs the optional extra: pip install 'awdcli[tune]'",
                         "<command line>", "tune") from None

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    return optuna


def distributions(problem: TuneProblem) -> dict[str, Any]:
    """Optuna distributions of the variables, by column label."""
    optuna = _optuna()
    out = {}
    for v in problem.variables:
        if v.type == "categorical":
            out[v.label] = optuna.distributions.CategoricalDistribution(list(v.choices or []))
        elif v.type == "int":
            out[v.label] = optuna.distributions.IntDistribution(int(v.low), int(v.high), log=v.scale == "log",
                                                                step=int(v.step or 1))
        else:
            out[v.label] = optuna.distributions.FloatDistribution(float(v.low), float(v.high),
                                                                  log=v.scale == "log", step=v.step)
    return out


def trial_values(problem: TuneProblem, params: dict[str, Any]) -> dict[str, Any]:
    """Path -> value of a trial's parameters (by label)."""
    out = {}
    for v in problem.variables:
        x = params[v.label]
        out[v.path] = int(x) if v.type == "int" else float(x) if v.type == "float" else x
    return out


def _violations(n: int) -> Callable:
    def constraints(trial) -> list[float]:
        return list((trial.user_attrs.get("result") or {}).get("violations") or [UNKNOWN_VIOLATION] * n)

    return constraints


def _new_constraint_api() -> bool:
    """Optuna >= 5 takes constraints per trial (``Trial.set_constraint``), not from a function."""
    import optuna

    return hasattr(optuna.trial.Trial, "set_constraint")


def make_sampler(problem: TuneProblem):
    """TPE for one objective, NSGA-II for several (or as the tune says), seeded."""
    optuna = _optuna()
    s = problem.tune.sampler
    seed = problem.tune.budget.seed
    kind = s.type or ("tpe" if len(problem.objectives) == 1 else "nsga2")
    cons = _violations(len(problem.constraints)) if problem.constraints and not _new_constraint_api() else None
    if kind == "tpe":
        startup = s.startup_trials or max(5, 2 * len(problem.variables))
        return optuna.samplers.TPESampler(seed=seed, n_startup_trials=startup, constraints_func=cons,
                                          multivariate=len(problem.variables) > 1)
    return optuna.samplers.NSGAIISampler(seed=seed, population_size=s.population_size or 10,
                                         constraints_func=cons)


def signature(problem: TuneProblem) -> str:
    """Digest of what the search depends on: the tune block and the base study's cases."""
    doc = {"tune": canonical(problem.tune), "cases": [c.case_hash for c in problem.base.cases]}
    return values_digest({"doc": json.dumps(doc, sort_keys=True)}, 16)


def open_study(problem: TuneProblem, out: Path):
    """Create or load the Optuna study of ``out`` (an InputError when it holds another tune).

    Workers starting together create it one after the other (a lock file in ``out``).
    """
    with _creation_lock(out):
        return _open_study(problem, out)


class _creation_lock:
    """An exclusive lock on ``DIR/tune.lock`` while the storage is created (POSIX only)."""

    def __init__(self, out: Path):
        self.path = out / "tune.lock"
        self.fh = None

    def __enter__(self):
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not POSIX
            return self
        self.fh = open(self.path, "a+")
        fcntl.flock(self.fh, fcntl.LOCK_EX)
        return self

    def __exit__(self, *exc) -> None:
        if self.fh is not None:
            import fcntl

            fcntl.flock(self.fh, fcntl.LOCK_UN)
            self.fh.close()


def _open_study(problem: TuneProblem, out: Path):
    optuna = _optuna()
    db = (out / STORAGE).resolve()
    storage = optuna.storages.RDBStorage(f"sqlite:///{db}", engine_kwargs={"creator": lambda: _connect(db)})
    directions = [o.goal for o in problem.objectives]
    study = optuna.create_study(study_name=problem.name, storage=storage, load_if_exists=True,
                                directions=directions, sampler=make_sampler(problem))
    sig = signature(problem)
    found = study.user_attrs.get("signature")
    if found is None:
        study.set_user_attr("signature", sig)
        for point in start_points(problem):
            study.enqueue_trial(point, user_attrs={"start": True})
    elif found != sig:
        raise InputError("holds a search of a different tune or base study (use another --out)",
                         out / STORAGE, "tune")
    return study


def start_points(problem: TuneProblem) -> list[dict[str, Any]]:
    """The tune's start points as Optuna parameters (by label; a variable not given takes the
    middle of its range, or its first choice)."""
    out = []
    for point in problem.tune.start:
        params = {}
        for v in problem.variables:
            x = point.get(v.label, point.get(v.path))
            if x is None:
                if v.type == "categorical":
                    x = (v.choices or [None])[0]
                else:
                    x = math.sqrt(v.low * v.high) if v.scale == "log" else 0.5 * (v.low + v.high)
                    x = int(round(x)) if v.type == "int" else x
            params[v.label] = x
        out.append(params)
    return out


def _connect(db: Path):
    """A SQLite connection in write-ahead-log mode: several workers read while one writes, and a
    commit survives the kill of its process without a disk flush per commit."""
    import sqlite3

    con = sqlite3.connect(str(db), timeout=120.0, check_same_thread=False)
    con.execute("PRAGMA journal_mode=WAL")
    con.execute("PRAGMA synchronous=NORMAL")
    return con


def _worker_id() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


def _alive(worker: str) -> bool:
    host, _, pid = worker.rpartition(":")
    if host != socket.gethostname():
        return True  # another machine's worker: cannot tell, leave it
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except (PermissionError, ValueError):
        return True
    return True


#: A running trial without a worker after this long was created by a process that died before
#: it could claim it [s] (claiming takes milliseconds).
UNCLAIMED_AGE_S = 60.0


def recover_interrupted(study, now: Optional[datetime.datetime] = None) -> int:
    """Mark trials left running by dead local processes (or never claimed by a worker for
    :data:`UNCLAIMED_AGE_S`, at the local time ``now``) as failed and queue their values again."""
    optuna = _optuna()
    n = 0
    now = now or datetime.datetime.now()
    for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        worker = t.user_attrs.get("worker")
        if worker is None:  # created, never claimed: its process died at once (or is claiming it now)
            start = t.datetime_start
            if start is not None and (now - start).total_seconds() < UNCLAIMED_AGE_S:
                continue
        elif _alive(str(worker)):
            continue
        study._storage.set_trial_user_attr(t._trial_id, "interrupted", True)
        study._storage.set_trial_state_values(t._trial_id, optuna.trial.TrialState.FAIL)
        if t.params:
            study.enqueue_trial(dict(t.params), user_attrs={"retry_of": t.number}, skip_if_exists=False)
        n += 1
    return n


def counted(study) -> int:
    """Trials that use up the budget: finished, failed (not interrupted) and running.

    A running trial counts once a worker has claimed it (its ``worker`` attribute, set right
    after Optuna created it): a process killed between the two leaves a running trial that no
    worker evaluates, and it must not hold a place of the budget.
    """
    optuna = _optuna()
    S = optuna.trial.TrialState
    n = 0
    for t in study.get_trials(deepcopy=False, states=(S.COMPLETE, S.FAIL, S.RUNNING, S.PRUNED)):
        if t.state == S.FAIL and t.user_attrs.get("interrupted"):
            continue
        if t.state == S.RUNNING and t.user_attrs.get("worker") is None:
            continue
        n += 1
    return n


def evaluate_point(problem: TuneProblem, values: dict[str, Any], run_dir: Path, executor) -> TrialRecord:
    """Run the base study with ``values`` on every case in ``run_dir``; its evaluation.

    A combination of values that does not build a case is a failed point (its reason kept).
    """
    from awdcli.study.engine import run_study
    from awdcli.study.load import prepare_study

    t0 = time.perf_counter()
    try:
        prepared = prepare_study(problem.source.study, runner=problem.runner, values=values,
                                 metrics=problem.metrics)
    except InputError as exc:
        ev = Evaluation([math.nan] * len(problem.objectives), [math.nan] * len(problem.constraints),
                        [UNKNOWN_VIOLATION] * len(problem.constraints), f"invalid case: {exc.one_line()}")
        return TrialRecord(None, values, ev, run_dir, [], time.perf_counter() - t0)
    share_cached_cases(prepared, run_dir, run_dir.parent.parent)
    res = run_study(prepared, run_dir, executor, progress=False, figures=False, wait_for_lock=True)
    ev = evaluate(problem, res.summary)
    first = prepared.cases[0].resolved
    at = {v.path: values.get(v.path, value_at(first, v.path)) for v in problem.variables}
    return TrialRecord(None, values, ev, run_dir, [c.case_id for c in prepared.cases],
                       time.perf_counter() - t0, at_paths=at)


def share_cached_cases(prepared, run_dir: Path, out: Path) -> int:
    """Copy into ``run_dir`` the stored cases of other trials and references of ``out`` with
    the same content hash (a trial at a reference's values computes nothing); returns how many.

    A case is taken only when complete (``result.json`` with status ok, and its time history);
    the study engine then finds it in its cache as usual.
    """
    import shutil

    from awdcli.study.store import RESULT, RunDir

    here = RunDir(run_dir)
    wanted = {}
    for c in prepared.cases:
        doc = here.read_result(c.case_id)
        if not (doc and doc.get("hash") == c.case_hash and doc.get("status") == "ok"):
            wanted[c.case_hash] = c.case_id
    if not wanted:
        return 0
    n = 0
    for result in list(out.glob(f"trials/*/cases/*/{RESULT}")) + list(out.glob(f"references/*/cases/*/{RESULT}")):
        if result.parent.parent.parent == run_dir:
            continue
        try:
            doc = json.loads(result.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        cid = wanted.get(doc.get("hash"))
        if cid is None or doc.get("status") != "ok" or RunDir(result.parent.parent.parent).timeseries_path(
                result.parent.name) is None:
            continue
        target = here.case_dir(cid)
        shutil.rmtree(target, ignore_errors=True)
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(f".{cid}.part")
        shutil.rmtree(tmp, ignore_errors=True)
        shutil.copytree(result.parent, tmp)
        tmp.rename(target)
        del wanted[doc["hash"]]
        n += 1
        if not wanted:
            break
    return n


def run_tune(problem: TuneProblem, out: Path, make_executor: Callable[[int], Any], slots: int,
             progress=None, on_trial: Optional[Callable[[TuneRun], None]] = None, study=None) -> TuneRun:
    """Search until the budget is used (trials over every worker, or this command's wall time).

    Parameters
    ----------
    make_executor : callable
        ``make_executor(slots)`` returns a fresh study executor with that many slots.
    slots : int
        Cases that may run at once; trials run side by side when a trial has fewer cases.
    progress : TuneProgress, optional
        Receives every finished trial.
    on_trial : callable, optional
        ``on_trial(run)`` is called (under a lock) after every finished trial, e.g. to
        rewrite the tables (``run.references`` holds the evaluated references).
    study : optuna.Study, optional
        The study of ``out`` when already opened (:func:`open_study`).
    """
    optuna = _optuna()
    t0 = time.monotonic()  # the wall-time budget counts from here (references included)
    out.mkdir(parents=True, exist_ok=True)
    study = study if study is not None else open_study(problem, out)
    recover_interrupted(study)
    result = TuneRun(out)
    for name, values in problem.tune.references.items():
        folder = re.sub(r"[^A-Za-z0-9.@+-]+", "-", name).strip("-") or "reference"
        rec = evaluate_point(problem, dict(values), out / "references" / folder, make_executor(slots))
        rec.name = name
        result.references.append(rec)
        if progress is not None:
            progress.reference(rec)
    n_cases = max(len(problem.base.cases), 1)
    side_by_side = max(1, slots // n_cases)
    per_trial = max(1, slots // side_by_side)
    budget = problem.tune.budget
    dists = distributions(problem)
    lock = threading.Lock()
    stop = {"why": None}

    def claim():
        with lock:
            if stop["why"]:
                return None
            if budget.wall_time_s is not None and time.monotonic() - t0 > budget.wall_time_s:
                stop["why"] = "wall time"
                return None
            if counted(study) >= budget.trials:
                stop["why"] = "trials"
                return None
            trial = study.ask(dists)
            trial.set_user_attr("worker", _worker_id())
            result.started += 1
            return trial

    def worker() -> None:
        while True:
            trial = claim()
            if trial is None:
                return
            values = trial_values(problem, trial.params)
            rec = evaluate_point(problem, values, out / "trials" / values_digest(values),
                                 make_executor(per_trial))
            rec.number = trial.number
            _tell(study, trial, problem, rec, optuna)
            with lock:
                if progress is not None:
                    progress.trial_done(rec, study)
                if on_trial is not None:
                    on_trial(result)

    if side_by_side == 1:
        worker()
    else:
        threads = [threading.Thread(target=worker, daemon=True) for _ in range(side_by_side)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
    result.stopped_by = stop["why"] or "trials"
    return result


def _tell(study, trial, problem: TuneProblem, rec: TrialRecord, optuna) -> None:
    """Store the trial's result (one user attribute: few database commits) and tell Optuna."""
    ev = rec.evaluation
    violations = [v if math.isfinite(v) else UNKNOWN_VIOLATION for v in ev.violations]
    result = {
        "values": canonical(rec.values),
        "run_dir": str(rec.run_dir),
        "case_ids": rec.case_ids,
        "objectives": ev.objectives,
        "constraint_values": ev.constraint_values,
        "violations": violations,
        "feasible": ev.feasible,
        "wall_time_s": rec.wall_time_s,
        "error": ev.error,
    }
    trial.set_user_attr("result", _finite_or_none(result))
    failed = ev.error is not None or not all(math.isfinite(x) for x in ev.objectives)
    if problem.constraints and not failed and _new_constraint_api():
        for c, v in zip(problem.constraints, violations):
            trial.set_constraint(c.label, v)
    if failed:
        study.tell(trial, state=optuna.trial.TrialState.FAIL)
    else:
        study.tell(trial, ev.objectives)


def _finite_or_none(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _finite_or_none(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_finite_or_none(x) for x in v]
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v
