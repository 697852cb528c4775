"""Progress of a study on stderr: the kernel compilation of a first run, cases done, running
(each in simulated seconds), failed, elapsed and time left.

On a terminal a live rich display; otherwise lines (for logs): one when the cases start, one per
finished case and, while cases run, one every :data:`LOG_EVERY_S` with the simulated seconds of
each running case.

Running cases report their simulated seconds through small files in a folder the study
creates (:class:`awdcli.study.runner.ProgressFile`); a thread of the display reads them.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from contextlib import contextmanager
from typing import Iterator, Optional

#: Seconds between the progress lines of running cases when stderr is not a terminal.
LOG_EVERY_S = 15.0

#: Seconds between two readings of the running cases' progress files.
POLL_S = 0.5

COMPILING = "compiling numerical kernels (first use only)"


def _console(stream):
    from rich.console import Console

    return Console(file=stream, stderr=stream is sys.stderr, highlight=False)


def _fmt(seconds: Optional[float]) -> str:
    if seconds is None:
        return "?"
    seconds = int(round(seconds))
    return f"{seconds // 60}:{seconds % 60:02d}"


#: Notices open (an inner one leaves the live display to the outer one), the compilations
#: already reported by a closed inner notice, the live displays of a study running (a
#: notice does not start a second live display over one), and whether the outermost notice
#: has shown itself.
_OPEN = {"notices": 0, "reported": 0, "reported_s": 0.0, "live": 0, "shown": False}


#: Seconds of compiling before the notice shows (a few small kernels, such as those compiled
#: when the package is first imported, take well under this and are not announced).
NOTICE_DELAY_S = 1.0


@contextmanager
def compile_notice(enabled: bool = True, stream=None, delay_s: float | None = None) -> Iterator[None]:
    """Show the compilation of numerical kernels that happens inside the block, if any.

    Nothing is shown when every kernel comes from the cache, or when compiling takes less
    than ``delay_s`` seconds in all (default :data:`NOTICE_DELAY_S`). Otherwise, once it has
    taken that long: on a terminal a live line while kernels compile (kernels compiled, the
    one compiling, elapsed time); in a log a line that compiling has started. When the block
    ends, one line says how many kernels were compiled in how long, unless it ends with an
    error (the error's own line is then the last word). Blocks may nest: the outermost one
    shows the live line, each says at its end what was compiled inside it and not yet said.
    While a study's live display is open, kernels compiled are only counted.
    """
    if not enabled:
        yield
        return
    from awdcli.sim.compile_watch import CompileWatch

    stream = stream or sys.stderr
    delay = NOTICE_DELAY_S if delay_s is None else float(delay_s)
    state: dict = {}
    lock = threading.Lock()
    nested = _OPEN["notices"] > 0

    def show() -> None:
        """Announce the compiling (at once, or from the delay's timer)."""
        with lock:
            if _OPEN["shown"] or state.get("idle", True) or _OPEN["live"]:
                return
            _OPEN["shown"] = True
            console = _console(stream)
            if not console.is_terminal:
                print(f"{COMPILING}: about 85 s of CPU time, cached for later runs ...",
                      file=stream, flush=True)
                return
            from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

            bar = Progress(SpinnerColumn(), TextColumn(COMPILING), TimeElapsedColumn(),
                           TextColumn("{task.completed} kernels  {task.fields[name]}"),
                           console=console, transient=True)
            bar.start()
            state["bar"] = bar
            state["task"] = bar.add_task(COMPILING, total=None, completed=state.get("count", 0),
                                         name=state.get("name", ""))

    def on_compile(name: str, count: int) -> None:
        if _OPEN["live"]:
            return
        with lock:
            state["count"], state["name"] = count, name.rsplit(".", 1)[-1]
            was_idle = state.get("idle", True)
            state["idle"] = False
            bar = state.get("bar")
            if bar is not None:
                bar.update(state["task"], completed=count, name=state["name"])
        if _OPEN["shown"] or not was_idle:
            return
        remaining = delay - watch.seconds
        if remaining <= 0.0:
            show()
        else:
            timer = threading.Timer(remaining, show)
            timer.daemon = True
            state["timer"] = timer
            timer.start()

    def on_idle() -> None:
        with lock:
            state["idle"] = True
            timer = state.pop("timer", None)
            bar = state.pop("bar", None)
        if timer is not None:
            timer.cancel()
        if bar is not None:
            bar.stop()

    watch = CompileWatch(None if nested else on_compile, None if nested else on_idle)
    said, said_s = _OPEN["reported"], _OPEN["reported_s"]
    _OPEN["notices"] += 1
    failed = False
    try:
        with watch:
            yield
    except BaseException as exc:
        # an exit with code 0 (typer.Exit(), SystemExit(0)) is not an error
        failed = getattr(exc, "exit_code", getattr(exc, "code", 1)) not in (0, None)
        raise
    finally:
        _OPEN["notices"] -= 1
        on_idle()
        count = watch.count - (_OPEN["reported"] - said)
        seconds = max(watch.seconds - (_OPEN["reported_s"] - said_s), 0.0)
        shown = _OPEN["shown"]  # by the outermost notice, the only one that shows
        if _OPEN["notices"] == 0:
            _OPEN["shown"] = False
        if count > 0 and not failed and (shown or seconds >= delay):
            kernels = "kernel" if count == 1 else "kernels"
            print(f"compiled {count} numerical {kernels} in {seconds:.0f} s (cached for later runs)",
                  file=stream, flush=True)
            _OPEN["reported"] += count
            _OPEN["reported_s"] += seconds


class StudyProgress:
    """Progress display of one study run.

    Parameters
    ----------
    total : int
        Cases to compute (cached cases excluded).
    slots : int
        Cases that can run at the same time (workers).
    cached : int
        Cases taken from the cache (shown once).
    enabled : bool
        False for no output at all.
    progress_files : dict, optional
        Case id -> file in which the running case reports ``done_s total_s`` (simulated
        seconds); read by a thread while the display is open.
    """

    def __init__(self, total: int, slots: int, cached: int = 0, enabled: bool = True,
                 stream=None, progress_files: Optional[dict[str, str]] = None):
        self.total = total
        self.slots = max(slots, 1)
        self.cached = cached
        self.done = 0
        self.failed = 0
        self.enabled = enabled
        self.stream = stream or sys.stderr
        self.t0 = time.monotonic()
        self.files = dict(progress_files or {})
        self.sim: dict[str, tuple[float, float]] = {}  # running case -> (done_s, total_s)
        self._finished: set[str] = set()
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self._progress = None
        self._task = None
        self._rows: dict[str, int] = {}
        if not enabled:
            return
        console = _console(self.stream)
        if cached:
            console.print(f"{cached} case(s) up to date in the cache")
        if total and not console.is_terminal:
            print(f"{total} case(s) to compute, {min(self.slots, total)} at a time", file=self.stream,
                  flush=True)
        if console.is_terminal and total:
            from rich.progress import BarColumn, Progress, TextColumn

            self._progress = Progress(
                TextColumn("{task.description}"), BarColumn(), TextColumn("{task.fields[count]}"),
                TextColumn("{task.fields[info]}"), console=console, transient=False,
            )
            self._progress.start()
            _OPEN["live"] += 1
            self._task = self._progress.add_task("cases", total=total, count=f"0/{total}",
                                                 info=self._summary())
        if self.files and total:
            self._thread = threading.Thread(target=self._poll, name="awdcli-progress", daemon=True)
            self._thread.start()

    @property
    def running(self) -> int:
        return min(self.slots, self.total - self.done)

    def time_left_s(self) -> Optional[float]:
        """Estimated seconds to finish: elapsed time per case (finished cases plus the
        simulated fraction of the running ones) times the cases left."""
        with self._lock:
            partial = sum(d / t for d, t in self.sim.values() if t > 0)
        work = self.done + min(partial, float(self.total - self.done))
        if work <= 0:
            return None
        rate = (time.monotonic() - self.t0) / work
        return max(rate * (self.total - work), 0.0)

    def _summary(self) -> str:
        return (f"running {self.running}  failed {self.failed}  {_fmt(time.monotonic() - self.t0)}"
                f"  left {_fmt(self.time_left_s())}")

    def _read(self) -> None:
        for case_id, path in self.files.items():
            if case_id in self._finished:
                continue
            try:
                with open(path, encoding="utf-8") as fh:
                    done_s, total_s = (float(v) for v in fh.read().split()[:2])
            except (OSError, ValueError):
                continue
            with self._lock:
                if case_id not in self._finished:
                    self.sim[case_id] = (done_s, total_s)

    def _poll(self) -> None:
        last_log = time.monotonic()
        while not self._stop.wait(POLL_S):
            self._read()
            if self._progress is not None:
                self._refresh_rows()
            elif time.monotonic() - last_log >= LOG_EVERY_S:
                last_log = time.monotonic()
                line = self.running_line()
                if line:
                    print(line, file=self.stream, flush=True)

    def running_line(self) -> str:
        """``running: clay 4.0/8.0 s, loam 3.5/8.0 s (simulated)``, or empty."""
        with self._lock:
            parts = [f"{cid} {d:.1f}/{t:.1f} s" for cid, (d, t) in self.sim.items()]
        return f"running: {', '.join(parts)} (simulated)" if parts else ""

    def _refresh_rows(self) -> None:
        with self._lock:
            items = list(self.sim.items())
        for case_id, (d, t) in items:
            row = self._rows.get(case_id)
            if row is None:
                row = self._progress.add_task(f"  {case_id}", total=max(t, 1e-9), count="", info="")
                self._rows[case_id] = row
            self._progress.update(row, completed=min(d, t), total=max(t, 1e-9),
                                  count=f"{d:.1f}/{t:.1f} s", info="simulated")
        self._progress.update(self._task, info=self._summary())

    def case_done(self, case_id: str, status: str, wall_time_s: float) -> None:
        """Record one finished case."""
        self.done += 1
        if status != "ok":
            self.failed += 1
        with self._lock:
            self._finished.add(case_id)
            self.sim.pop(case_id, None)
        path = self.files.get(case_id)
        if path:
            try:
                os.remove(path)
            except OSError:
                pass
        if not self.enabled:
            return
        left = _fmt(self.time_left_s())
        if self._progress is not None:
            row = self._rows.pop(case_id, None)
            if row is not None:
                self._progress.remove_task(row)
            self._progress.update(self._task, completed=self.done, count=f"{self.done}/{self.total}",
                                  info=self._summary())
            if status != "ok":
                from rich.markup import escape

                self._progress.console.print(f"[red]{escape(case_id)}: {escape(status)}[/red]")
        else:
            print(f"[{self.done}/{self.total}] {case_id}: {status} ({wall_time_s:.1f} s; "
                  f"running {self.running}, failed {self.failed}, left {left})",
                  file=self.stream, flush=True)

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
            self._thread = None
        if self._progress is not None:
            self._progress.stop()
            self._progress = None
            _OPEN["live"] -= 1
