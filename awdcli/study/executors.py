"""Executors: run case tasks serially, in local processes or on a Dask cluster.

Each executor yields :class:`~awdcli.study.runner.CaseOutcome` objects as cases finish (in
completion order).  A worker that dies takes only its own case down: that case is reported as
failed and the others go on.  Local workers end with the process that started them (even when
it is killed with SIGKILL); a Dask run whose cluster has had no worker for
``lost_worker_timeout_s`` fails the cases still waiting, with that reason.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
import time
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Iterable, Iterator, Sequence

from awdcli.errors import InputError
from awdcli.study.runner import CaseOutcome, CaseTask, execute_case


def default_jobs() -> int:
    """The number of cores available to this process."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:  # pragma: no cover - not on Linux
        return max(os.cpu_count() or 1, 1)


def _lost(task: CaseTask, why: str) -> CaseOutcome:
    return CaseOutcome(task.case_id, task.case_hash, f"failed: {why}")


def _parent_watch(parent_pid: int, poll_s: float = 1.0) -> None:
    """Initializer of every worker process: end the worker when ``parent_pid`` ends, and
    leave Ctrl-C to the parent.

    On Linux the kernel delivers SIGKILL to the worker the moment its parent dies
    (``PR_SET_PDEATHSIG``; this works while compiled code holds the interpreter lock);
    elsewhere, and as a second line, a daemon thread polls the parent's PID. A terminal's
    Ctrl-C reaches the whole process group: the worker ignores it (an interrupt between two
    tasks would kill it and break the pool), and the parent stops the workers itself.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG = 1
        except (OSError, AttributeError):  # pragma: no cover - no libc prctl
            pass
    if os.getppid() != parent_pid:  # the parent died before the watch was in place
        os._exit(1)

    def watch() -> None:
        while True:
            time.sleep(poll_s)
            if os.getppid() != parent_pid:
                os._exit(1)

    threading.Thread(target=watch, name="awdcli-parent-watch", daemon=True).start()


def _pool(ctx, workers: int) -> ProcessPoolExecutor:
    """A process pool whose workers end with this process."""
    return ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_parent_watch,
                               initargs=(os.getpid(),))


class SerialExecutor:
    """Runs the cases one after the other in this process."""

    slots = 1
    name = "serial"

    def run(self, tasks: Sequence[CaseTask]) -> Iterator[CaseOutcome]:
        for t in tasks:
            yield execute_case(t)


class ProcessExecutor:
    """Runs the cases in ``jobs`` local worker processes (spawned, so any platform).

    With ``keep_pool`` the workers outlive a call of :meth:`run` and serve the next ones
    (also calls from several threads at once), until :meth:`close`: a search that runs many
    small studies pays the start of its workers once.
    """

    name = "local"

    def __init__(self, jobs: int, keep_pool: bool = False):
        if jobs < 1:
            raise InputError(f"must be >= 1, got {jobs}", "<command line>", "--jobs")
        self.slots = jobs
        self.keep_pool = keep_pool
        self._pool: ProcessPoolExecutor | None = None

    def _new_pool(self, n: int, ctx) -> ProcessPoolExecutor:
        if not self.keep_pool:
            return _pool(ctx, min(self.slots, n))
        if self._pool is None:
            self._pool = _pool(ctx, self.slots)
        return self._pool

    def close(self) -> None:
        """Stop the kept workers (a no-op without ``keep_pool``)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def run(self, tasks: Sequence[CaseTask]) -> Iterator[CaseOutcome]:
        if not tasks:
            return
        ctx = multiprocessing.get_context("spawn")
        pool = self._new_pool(len(tasks), ctx)
        pending: dict[Future, CaseTask] = {}
        queue = list(tasks)
        broken = False
        try:
            # keep at most 2 x slots tasks submitted, so an interrupt loses little
            def refill() -> None:
                while queue and len(pending) < 2 * self.slots and not broken:
                    t = queue.pop(0)
                    pending[pool.submit(execute_case, t)] = t

            refill()
            while pending:
                done, _ = wait(list(pending), return_when=FIRST_COMPLETED)
                suspects: list[CaseTask] = []
                for fut in done:
                    task = pending.pop(fut)
                    try:
                        outcome = fut.result()
                    except BrokenProcessPool:
                        broken = True
                        suspects.append(task)
                        continue
                    except Exception as exc:  # the pickled result could not be returned
                        outcome = _lost(task, f"internal error: {type(exc).__name__}: {exc}")
                    yield outcome
                if broken:
                    # a worker died: every case in flight is suspect; run each alone so only
                    # the one that kills its worker is failed, then go on in a fresh pool
                    pool.shutdown(wait=False, cancel_futures=True)
                    if self._pool is pool:
                        self._pool = None
                    suspects += [pending.pop(f) for f in list(pending)]
                    rest = list(queue)
                    queue.clear()
                    for task in suspects:
                        yield _isolated(task, ctx)
                    yield from (self if self.keep_pool else ProcessExecutor(self.slots)).run(rest)
                    return
                refill()
        except KeyboardInterrupt:
            _terminate(pool)
            broken = True
            raise
        finally:
            if not self.keep_pool or broken:
                pool.shutdown(wait=not broken, cancel_futures=True)
                if self._pool is pool:
                    self._pool = None
            else:
                for fut in pending:  # a consumer that stopped early: drop its queued cases
                    fut.cancel()


def _terminate(pool: ProcessPoolExecutor) -> None:
    """Stop the workers of ``pool`` at once (on Ctrl-C; finished cases are already stored)."""
    for proc in list((getattr(pool, "_processes", None) or {}).values()):
        try:
            proc.terminate()
        except (OSError, AttributeError):
            pass


def _isolated(task: CaseTask, ctx) -> CaseOutcome:
    """Run one case in its own worker process; a dying worker fails only this case."""
    with _pool(ctx, 1) as pool:
        try:
            return pool.submit(execute_case, task).result()
        except BrokenProcessPool:
            return _lost(task, "worker process terminated abruptly")
        except Exception as exc:
            return _lost(task, f"internal error: {type(exc).__name__}: {exc}")


class DaskExecutor:
    """Runs the cases on a Dask distributed cluster (``pip install awdcli[dask]``).

    ``address`` is the scheduler address (``tcp://host:8786``).  The workers need awdcli (and
    the runner's module) importable.  When the cluster has no worker for
    ``lost_worker_timeout_s`` seconds (every worker killed or gone), the cases not finished by
    then fail with that reason instead of waiting for ever.
    """

    name = "dask"

    def __init__(self, address: str, lost_worker_timeout_s: float = 60.0, poll_s: float = 0.5):
        try:
            from distributed import Client
        except ImportError:
            raise InputError("the dask executor needs the optional extra: pip install 'awdcli[dask]'",
                             "<command line>", "--executor") from None
        if not address:
            raise InputError("--executor dask needs --scheduler ADDRESS", "<command line>", "--scheduler")
        if not lost_worker_timeout_s > 0:
            raise InputError(f"must be > 0, got {lost_worker_timeout_s}", "<command line>",
                             "--worker-timeout")
        try:
            self.client = Client(address, timeout="10s", set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise InputError(f"cannot connect to the Dask scheduler {address}: {exc}",
                             "<command line>", "--scheduler") from None
        threads = self.client.nthreads()
        self.slots = max(sum(threads.values()), 1)
        self.lost_worker_timeout_s = float(lost_worker_timeout_s)
        self.poll_s = float(poll_s)

    def _workers(self) -> int:
        try:
            return len(self.client.nthreads())
        except Exception:  # scheduler unreachable: as good as no worker
            return 0

    def run(self, tasks: Sequence[CaseTask]) -> Iterator[CaseOutcome]:
        from distributed import wait as dask_wait

        futures = {}
        try:
            for t in tasks:
                f = self.client.submit(execute_case, t, pure=False, key=f"awdcli-case-{t.case_id}-{t.case_hash[:12]}")
                futures[f] = t
            no_worker_since: float | None = None
            while futures:
                try:
                    with self.client.as_current():
                        done = dask_wait(list(futures), timeout=self.poll_s, return_when="FIRST_COMPLETED").done
                except TimeoutError:
                    done = set()
                for fut in done:
                    task = futures.pop(fut)
                    try:
                        yield fut.result()
                    except Exception as exc:  # worker lost, or result not transferable
                        yield _lost(task, f"dask worker failed: {type(exc).__name__}: {exc}")
                if not futures:
                    break
                if self._workers():
                    no_worker_since = None
                    continue
                now = time.monotonic()
                no_worker_since = now if no_worker_since is None else no_worker_since
                if now - no_worker_since >= self.lost_worker_timeout_s:
                    why = (f"lost: the Dask cluster had no worker for {self.lost_worker_timeout_s:g} s "
                           "(workers killed or gone)")
                    for task in list(futures.values()):
                        yield _lost(task, why)
                    return  # the finally block cancels the futures
        finally:
            for f in futures:
                f.cancel()
            self.client.close()


def make_executor(kind: str, jobs: int | None, scheduler: str | None,
                  worker_timeout_s: float = 60.0):
    """An executor for ``--executor`` (``local`` or ``dask``), ``--jobs`` and
    ``--worker-timeout`` (seconds without any Dask worker before the waiting cases fail)."""
    if kind == "dask":
        return DaskExecutor(scheduler or "", lost_worker_timeout_s=worker_timeout_s)
    if kind != "local":
        raise InputError(f"unknown executor {kind!r} (use local or dask)", "<command line>", "--executor")
    jobs = default_jobs() if jobs is None else jobs
    if jobs == 1:
        return SerialExecutor()
    return ProcessExecutor(jobs)


def run_all(executor, tasks: Iterable[CaseTask]) -> Iterator[CaseOutcome]:
    """Convenience: the outcomes of ``tasks`` on ``executor``."""
    yield from executor.run(list(tasks))
