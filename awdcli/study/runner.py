"""Running one case: the case runner, metric evaluation and failure capture.

:func:`execute_case` is what an executor calls (in a worker process or on a Dask worker).  It
never raises for a failing case: solver failures (:class:`awdcli.errors.SimulationError`),
invalid combinations (:class:`awdcli.errors.InputError`) and internal errors are returned as a
failed :class:`CaseOutcome` with the reason, so the study completes.
"""

from __future__ import annotations

import importlib
import inspect
import os
import time
import traceback
from dataclasses import dataclass, field
from typing import Any, Callable, Optional, Union

import numpy as np
import pandas as pd

from awdcli.errors import InputError, SimulationError
from awdcli.metrics import MetricContext, compute_metrics
from awdcli.metrics.registry import MetricRequest

#: The default case runner: the integrated simulator.
DEFAULT_RUNNER = "awdcli.manoeuvres.simulate:run_case"

Runner = Union[str, Callable[[Any], Any]]


def runner_name(runner: Runner) -> str:
    """``module:function`` of a runner given as a string or a callable."""
    if isinstance(runner, str):
        return runner
    return f"{runner.__module__}:{getattr(runner, '__qualname__', runner.__name__)}"


def load_runner(runner: Runner) -> Callable[[Any], Any]:
    """Import a ``module:function`` runner (or return a callable as is).

    Raises
    ------
    InputError
        When the module or function cannot be found.
    """
    if callable(runner):
        return runner
    mod_name, sep, func_name = str(runner).partition(":")
    if not sep or not mod_name or not func_name:
        raise InputError(f"runner must look like module:function, got {runner!r}", "<command line>", "--runner")
    try:
        mod = importlib.import_module(mod_name)
    except ImportError as exc:
        raise InputError(f"cannot import runner module {mod_name!r}: {exc}", "<command line>", "--runner") from None
    obj: Any = mod
    for part in func_name.split("."):
        obj = getattr(obj, part, None)
        if obj is None:
            raise InputError(f"module {mod_name!r} has no {func_name!r}", "<command line>", "--runner")
    return obj


def runner_check(runner: Runner) -> Optional[Callable[[Any], None]]:
    """The pre-check of a runner: its ``check`` attribute, a callable that raises
    :class:`InputError` for a resolved case the runner cannot run, without running it (None
    when the runner has none)."""
    check = getattr(load_runner(runner), "check", None)
    return check if callable(check) else None


@dataclass
class CaseTask:
    """Everything a worker needs for one case (picklable)."""

    case_id: str
    case_hash: str
    case: Any  # the resolved case configuration
    runner: Runner
    request: MetricRequest
    context: MetricContext
    progress_file: Optional[str] = None  # where the worker reports simulated seconds


@dataclass
class CaseOutcome:
    """What one case produced."""

    case_id: str
    case_hash: str
    status: str  # "ok" or "failed: reason"
    metrics: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    meta: dict[str, Any] = field(default_factory=dict)
    wall_time_s: float = 0.0
    channels: Optional[pd.DataFrame] = None
    cached: bool = False

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def jsonable(obj: Any) -> Any:
    """A JSON-serialisable copy of simulation metadata (numpy values, NaN to None)."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    return str(obj)


def _reason(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    if isinstance(exc, (SimulationError, InputError)):
        return text or type(exc).__name__
    return f"internal error: {type(exc).__name__}: {text}"


#: (runner, kernel key) pairs whose kernels this process has loaded (:func:`warm_up`).
_WARM: set = set()


def warm_up_key(runner: Runner, case: Any) -> Any:
    """What the compiled kernels of ``case`` depend on, as the runner's ``warm_up_key``
    attribute says (cases with equal keys use the same kernels); None when it says nothing."""
    key = getattr(load_runner(runner), "warm_up_key", None)
    if not callable(key):
        return None
    try:
        return key(case)
    except Exception:  # noqa: BLE001 - the case run reports its own problems
        return None


def warm_up(runner: Runner, case: Any) -> None:
    """Let ``runner`` load (or, on their first use, compile) the compiled kernels of ``case``.

    Calls the runner's ``warm_up`` attribute when it has one, once per process and kernel key
    (:func:`warm_up_key`). A failure is left to the case itself to report.
    """
    try:
        name = (runner_name(runner), warm_up_key(runner, case))
        if name in _WARM:
            return
        _WARM.add(name)
        warm = getattr(load_runner(runner), "warm_up", None)
        if callable(warm):
            warm(case)
    except Exception:  # noqa: BLE001 - the case run reports its own failure (a bad runner too)
        pass


def warm_up_part(runner: Runner, case: Any, part: str) -> None:
    """Let ``runner`` compile one part of the kernels of ``case`` (its ``warm_up_part``
    attribute), once per process, kernel key and part. A failure is left to the case."""
    try:
        name = (runner_name(runner), warm_up_key(runner, case), part)
        if name in _WARM:
            return
        _WARM.add(name)
        getattr(load_runner(runner), "warm_up_part")(case, part)
    except Exception:  # noqa: BLE001 - the case run reports its own failure
        pass


def warm_up_parts(runner: Runner) -> tuple:
    """The parts of a kind's kernels that ``runner`` compiles on their own (its
    ``warm_up_parts`` attribute, with a callable ``warm_up_part``); empty when it has none."""
    try:
        fn = load_runner(runner)
    except Exception:  # noqa: BLE001 - the case run reports a bad runner
        return ()
    parts = getattr(fn, "warm_up_parts", ())
    return tuple(parts) if callable(getattr(fn, "warm_up_part", None)) else ()


def _warm_up_child(runner: Runner, tasks: list) -> None:  # pragma: no cover - another process
    for case, part in tasks:
        if part is None:
            warm_up(runner, case)
        else:
            warm_up_part(runner, case, part)


def warm_up_all(runner: Runner, cases: list, processes: int = 1,
                say: Optional[Callable[[str], None]] = None) -> int:
    """Warm up one case of each kind of ``cases`` (:func:`warm_up_key`) in this process.

    When the first kind turns out to need compiling and ``processes`` > 1, helper processes
    (up to ``processes - 1``) compile at the same time and leave their kernels in the cache for
    this process to load: the next kinds, one per helper, or, while a helper would have no kind
    of its own, the parts of the first kind's kernels that compile on their own
    (:func:`warm_up_parts`: this process compiles the first part, the helpers the others, and
    it waits for them before it warms up the kind). ``say`` is told so. Returns the number of
    kinds.
    """
    from awdcli.sim.compile_watch import CompileWatch

    kinds: dict[str, Any] = {}
    for case in cases:
        kinds.setdefault(repr(warm_up_key(runner, case)), case)
    first, *rest = list(kinds.values()) or [None]
    if first is None:
        return 0
    # the helpers' work, planned once: the next kinds, one per helper, then the first kind's
    # own parts on the helpers left free (this process compiles the first part)
    n_help = max(processes - 1, 0)
    kind_tasks = [[(case, None)] for case in rest[:n_help]]
    free = n_help - len(kind_tasks)
    parts = warm_up_parts(runner) if free else ()
    own, theirs = parts[:1], [(first, part) for part in parts[1:]]
    tasks = kind_tasks + [theirs[j::free] for j in range(min(free, len(theirs)))]
    helpers: list = []

    def start_helpers(name: str, count: int) -> None:
        if helpers or not tasks:
            return
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")
        for task in tasks:
            proc = ctx.Process(target=_warm_up_child, args=(runner, task), daemon=True)
            proc.start()
            helpers.append(proc)
        if say is not None:
            what = [f"{len(kind_tasks)} more kind(s) of case"] if kind_tasks else []
            if theirs:
                what.append(f"{len(theirs)} part(s) of the first kind's")
            say(f"compiling the numerical kernels of {' and '.join(what)} in parallel ...")

    with CompileWatch(start_helpers):
        for part in own:  # this process's part, while the helpers compile theirs
            warm_up_part(runner, first, part)
        if own:
            for proc in helpers:
                proc.join()
        warm_up(runner, first)
    for proc in helpers:
        proc.join()
    for case in rest:
        warm_up(runner, case)
    return len(kinds)


class ProgressFile:
    """``progress(done_s, total_s)`` callback writing the simulated seconds of a running case
    to a small file (at most every ``interval_s``), which the study's display reads."""

    def __init__(self, path: str, interval_s: float = 0.5):
        self.path = path
        self.interval_s = interval_s
        self._last = 0.0
        self._ok = True

    def __call__(self, done_s: float, total_s: float) -> None:
        now = time.monotonic()
        if not self._ok or now - self._last < self.interval_s:
            return
        self._last = now
        tmp = f"{self.path}.tmp"
        try:
            with open(tmp, "w", encoding="utf-8") as fh:
                fh.write(f"{float(done_s):.6g} {float(total_s):.6g}\n")
            os.replace(tmp, self.path)
        except OSError:  # e.g. a Dask worker on another machine: no display, the case goes on
            self._ok = False


def _takes_progress(func: Callable[..., Any]) -> bool:
    try:
        return "progress" in inspect.signature(func).parameters
    except (TypeError, ValueError):
        return False


def execute_case(task: CaseTask) -> CaseOutcome:
    """Run one case and evaluate its metrics; failures become a failed outcome.

    The runner's kernels are loaded first (:func:`warm_up`), and kernels compiled while the
    case runs are timed apart, so that ``wall_time_s`` is the time of the case itself.
    """
    from awdcli.sim.compile_watch import CompileWatch

    warm_up(task.runner, task.case)
    t0 = time.perf_counter()
    compiling = CompileWatch()
    try:
        func = load_runner(task.runner)
        kwargs = {}
        if task.progress_file and _takes_progress(func):
            kwargs["progress"] = ProgressFile(task.progress_file)
        with compiling:
            result = func(task.case, **kwargs)
        channels = result if isinstance(result, pd.DataFrame) else result.channels
        meta = {} if isinstance(result, pd.DataFrame) else dict(getattr(result, "meta", {}) or {})
        if not isinstance(channels, pd.DataFrame) or "time_s" not in channels.columns:
            raise SimulationError("the case runner returned no time history with a time_s column")
        metrics, notes = compute_metrics(channels, task.context, task.request)
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # failure isolation: every case failure is recorded
        detail = {}
        if isinstance(exc, SimulationError):
            detail = {"time_s": exc.time_s, "channel": exc.channel}
        elif not isinstance(exc, InputError):
            detail = {"traceback": traceback.format_exc(limit=8)}
        return CaseOutcome(task.case_id, task.case_hash, f"failed: {_reason(exc)}",
                           meta=jsonable(detail), wall_time_s=_wall(t0, compiling))
    return CaseOutcome(task.case_id, task.case_hash, "ok", metrics=metrics, notes=notes,
                       meta=jsonable(meta), wall_time_s=_wall(t0, compiling), channels=channels)


def _wall(t0: float, compiling) -> float:
    """Seconds since ``t0`` without the kernel compilation in between."""
    return max(time.perf_counter() - t0 - compiling.seconds, 0.0)
