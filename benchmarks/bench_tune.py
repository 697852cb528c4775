"""Tune benchmark: trials per minute of ``awdcli tune`` with ``--jobs 2`` (and 1 for comparison).

Usage::

    python benchmarks/bench_tune.py                     # 16 trials, 2 cases each, 1 s per case
    python benchmarks/bench_tune.py --trials 8 --case-s 3
    python benchmarks/bench_tune.py --case-s 0 --trials 30
    python benchmarks/bench_tune.py --cases 1 --jobs 1 2

The case runner is synthetic (``synthetic_run_case`` below): it sleeps ``--case-s`` seconds,
standing in for the simulator's cost of a case, and returns a constant time history with a
known optimum. So the figures show what the tune adds per trial (Optuna's sampler and its
SQLite storage, preparing the trial's study, the study engine writing its run directory, the
worker processes) and how well ``--jobs`` overlaps the cases. Each run is a fresh
``awdcli tune`` subprocess; the rate counts from the first to the last finished trial, so
start-up (imports) is reported apart.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def synthetic_run_case(case):
    """A constant time history: max speed peaks at manoeuvre speed 20 km/h (after a sleep)."""
    time.sleep(float(os.environ.get("AWDCLI_BENCH_CASE_S", "0")))
    x = float(case.manoeuvre.speed_kmh)
    f = 50.0 - (x - 20.0) ** 2 / 4.0
    t = np.linspace(0.0, 1.0, 11)
    return pd.DataFrame({"time_s": t, "speed_kmh": np.full(11, f), "ax_mps2": np.full(11, x / 10.0)})


STUDY = """\
kind: study
name: bench-tune
base:
  vehicle: defender110
  soil: clay
  layout: O-L-O
  manoeuvre: {{type: drawbar_pull}}
matrix:
  soil: {soils}
tune:
  variables:
    - {{path: manoeuvre.speed_kmh, low: 2, high: 30}}
  objectives:
    - {{metric: max_speed_kmh, goal: maximize}}
  constraints:
    - {{metric: max_acceleration_mps2, max: 2.5}}
  budget: {{trials: {trials}, seed: 0}}
"""


def bench(jobs: int, trials: int, cases: int, case_s: float, work: Path) -> dict:
    soils = ["clay", "loam", "sand"][:cases] if cases <= 3 else None
    if soils is None:
        raise SystemExit("--cases is 1, 2 or 3")
    study = work / f"bench_{jobs}.yaml"
    study.write_text(STUDY.format(soils="[" + ", ".join(soils) + "]", trials=trials))
    out = work / f"out_{jobs}"
    env = dict(os.environ, AWDCLI_BENCH_CASE_S=str(case_s),
               PYTHONPATH=os.pathsep.join([str(HERE), str(ROOT), os.environ.get("PYTHONPATH", "")]))
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "awdcli", "tune", str(study), "--out", str(out), "-j", str(jobs),
                           "--runner", "bench_tune:synthetic_run_case", "--no-figures", "-q"],
                          env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(proc.stderr)
    df = pd.read_csv(out / "trials.csv")
    import optuna

    st = optuna.load_study(study_name="bench-tune", storage=f"sqlite:///{out / 'tune.sqlite3'}")
    starts = [t.datetime_start for t in st.trials]
    ends = [t.datetime_complete for t in st.trials if t.datetime_complete]
    span = (max(ends) - min(starts)).total_seconds()
    return {"jobs": jobs, "trials": len(df), "cases_per_trial": cases, "case_s": case_s,
            "command_wall_s": wall, "search_s": span, "startup_s": wall - span,
            "trials_per_min": 60.0 * len(df) / span if span > 0 else math.inf,
            "feasible": int(df["feasible"].sum())}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, nargs="+", default=[2, 1])
    ap.add_argument("--trials", type=int, default=16)
    ap.add_argument("--cases", type=int, default=2, help="cases per trial (soils of the study)")
    ap.add_argument("--case-s", type=float, default=1.0, help="synthetic cost of a case [s]")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        print(f"{'jobs':>4} {'trials':>6} {'cases':>5} {'case s':>6} {'startup s':>9} {'search s':>8} "
              f"{'trials/min':>10}")
        for j in args.jobs:
            r = bench(j, args.trials, args.cases, args.case_s, Path(tmp))
            print(f"{r['jobs']:>4} {r['trials']:>6} {r['cases_per_trial']:>5} {r['case_s']:>6.2f} "
                  f"{r['startup_s']:>9.1f} {r['search_s']:>8.1f} {r['trials_per_min']:>10.1f}", flush=True)


if __name__ == "__main__":
    main()
