"""Writing the results of a tune into DIR: tables, figures and ``best/``.

Rewritten from the Optuna study (every worker's trials) after each trial and at the end, so
the files always describe the trials finished so far.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional, Sequence

import pandas as pd

from awdcli.outputs import write_table
from awdcli.tune.best import write_best
from awdcli.tune.problem import TuneProblem
from awdcli.tune.tables import best_trial, pareto_table, references_table, trials_table


@dataclass
class TuneResults:
    """What the tables say."""

    trials: pd.DataFrame
    references: pd.DataFrame
    front: pd.DataFrame
    best: Optional[pd.Series]
    figures: list[Path] = field(default_factory=list)
    best_dir: Optional[Path] = None


def write_tables(problem: TuneProblem, study, out: Path, refs: Sequence) -> TuneResults:
    """``trials.csv``/``.parquet``, ``references.csv`` and ``pareto.csv``."""
    trials = trials_table(problem, study, out)
    write_table(trials, out / "trials.csv")
    write_table(trials, out / "trials.parquet")
    rtab = references_table(problem, refs, out)
    if len(rtab):
        write_table(rtab, out / "references.csv")
    front = pareto_table(problem, trials)
    write_table(front if len(front) else trials.iloc[0:0], out / "pareto.csv")
    return TuneResults(trials, rtab, front, best_trial(problem, front))


def write_all(problem: TuneProblem, study, out: Path, refs: Sequence, figures: bool = True) -> TuneResults:
    """The tables, the figures and ``best/`` (when a feasible trial exists)."""
    res = write_tables(problem, study, out, refs)
    if figures and len(res.trials):
        from awdcli.tune.figures import convergence_figure, pareto_figure

        res.figures.append(pareto_figure(problem, res.trials, res.front, res.references, res.best,
                                         out / "figures" / "pareto.png"))
        res.figures.append(convergence_figure(problem, res.trials, res.references, out / "figures" / "convergence.png"))
    if res.best is not None:
        res.best_dir = write_best(problem, res.best, out)
    return res
