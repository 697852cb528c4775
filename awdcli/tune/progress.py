"""Progress of a tune on stderr: trials done of the budget, best value, feasible share, time left.

On a terminal a live rich bar; otherwise one line per finished trial (for logs).
"""

from __future__ import annotations

import math
import sys
import time
from typing import Optional


class TuneProgress:
    """Progress display of one tune command.

    Parameters
    ----------
    problem : TuneProblem
        The tune (objective names and goals, budget).
    already : int
        Trials of the budget finished before this command (resumed or other workers).
    enabled : bool
        False for no output at all.
    """

    def __init__(self, problem, already: int = 0, enabled: bool = True, stream=None):
        self.problem = problem
        self.budget = problem.tune.budget.trials
        self.already = already
        self.done = 0
        self.feasible = 0
        self.finished = 0
        self.best: Optional[float] = None
        self.enabled = enabled
        self.stream = stream or sys.stderr
        self.t0 = time.monotonic()  # start of the trials (after the references)
        self.t_start = self.t0  # start of the command (the wall-time budget)
        self._progress = None
        self._task = None
        if not enabled:
            return
        from rich.console import Console

        self.console = Console(file=self.stream, stderr=self.stream is sys.stderr)
        if already:
            self.console.print(f"{already} trial(s) of {self.budget} already in the study")
        if self.console.is_terminal:
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

            self._progress = Progress(
                TextColumn("trials"), BarColumn(), MofNCompleteColumn(),
                TextColumn("best {task.fields[best]}  feasible {task.fields[feasible]}"),
                TimeElapsedColumn(), TextColumn("left {task.fields[left]}"),
                console=self.console, transient=False)
            self._progress.start()
            self._task = self._progress.add_task("trials", total=self.budget, completed=already,
                                                 best="-", feasible="-", left="?")

    def time_left_s(self) -> Optional[float]:
        """Elapsed per trial finished by this command times the trials left of the budget."""
        if not self.done:
            return None
        left = max(self.budget - self.already - self.done, 0)
        wall = self.problem.tune.budget.wall_time_s
        est = (time.monotonic() - self.t0) / self.done * left
        if wall is not None:
            est = min(est, max(wall - (time.monotonic() - self.t_start), 0.0))
        return est

    @staticmethod
    def _fmt(seconds: Optional[float]) -> str:
        if seconds is None:
            return "?"
        s = int(round(seconds))
        return f"{s // 60}:{s % 60:02d}"

    def _best_text(self) -> str:
        if self.best is None:
            return "-"
        return f"{self.best:.6g}" if len(self.problem.objectives) == 1 else f"front of {int(self.best)}"

    def reference(self, rec) -> None:
        """Report an evaluated reference (the time per trial counts from the last one)."""
        self.t0 = time.monotonic()
        if not self.enabled:
            return
        objs = ", ".join(f"{o.label} {v:.6g}" for o, v in zip(self.problem.objectives, rec.evaluation.objectives))
        state = "feasible" if rec.evaluation.feasible else f"infeasible{': ' + rec.evaluation.error if rec.evaluation.error else ''}"
        msg = f"reference {rec.name}: {objs} ({state})"
        if self._progress is not None:
            self._progress.console.print(msg, highlight=False)
        else:
            print(msg, file=self.stream, flush=True)

    def trial_done(self, rec, study) -> None:
        """Record one finished trial (``study``: the Optuna study, for the best value)."""
        self.done += 1
        ev = rec.evaluation
        if ev.error is None:
            self.finished += 1
            self.feasible += int(ev.feasible)
        if ev.feasible:
            objs = self.problem.objectives
            if len(objs) == 1:
                v = ev.objectives[0]
                better = self.best is None or (v > self.best if objs[0].goal == "maximize" else v < self.best)
                self.best = v if better else self.best
            else:
                try:
                    self.best = float(len(study.best_trials))  # the feasible Pareto front
                except (ValueError, RuntimeError):
                    self.best = None
        if not self.enabled:
            return
        share = f"{self.feasible}/{self.finished}" if self.finished else "-"
        left = self._fmt(self.time_left_s())
        n = self.already + self.done
        if self._progress is not None:
            self._progress.update(self._task, completed=min(n, self.budget), best=self._best_text(),
                                  feasible=share, left=left)
            if ev.error:
                self._progress.console.print(f"[red]trial {rec.number}: {ev.error}[/red]", highlight=False)
        else:
            objs = ", ".join("nan" if not math.isfinite(v) else f"{v:.6g}" for v in ev.objectives)
            status = "feasible" if ev.feasible else (ev.error or "infeasible")
            print(f"[{n}/{self.budget}] trial {rec.number}: {objs} ({status}; {rec.wall_time_s:.1f} s; "
                  f"best {self._best_text()}, feasible {share}, left {left})", file=self.stream, flush=True)

    def close(self) -> None:
        if self._progress is not None:
            self._progress.stop()
            self._progress = None
