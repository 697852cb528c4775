"""Study machinery benchmark: preparation, execution, cache and metric evaluation.

Usage::

    python benchmarks/bench_study.py                 # quick-start study, 2 jobs
    python benchmarks/bench_study.py --layouts       # also the 21-case layout study (fig. 6.13)
    python benchmarks/bench_study.py --uncertainty   # also the 140-case uncertainty example
    python benchmarks/bench_study.py --jobs 1 --out /tmp/bench

Reports wall times [s]: preparing (resolving and hashing) each study, running it with the
local executor, re-running it from the cache, and evaluating the metrics of one stored case.
The uncertainty example (``studies/uncertainty/layouts_loam.yaml``) should run in under
15 minutes with two jobs; measured 11 min 36 s of wall time (``awdcli run``, 2 cores, nothing
else running; docs/uncertainty.md).
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def bench(study: Path, out: Path, jobs: int) -> dict:
    from awdcli.metrics import compute_metrics
    from awdcli.study.engine import run_study
    from awdcli.study.executors import make_executor
    from awdcli.study.load import prepare_study_file
    from awdcli.study.store import RunDir

    shutil.rmtree(out, ignore_errors=True)
    t0 = time.perf_counter()
    st = prepare_study_file(study)
    t_prep = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = run_study(st, out, make_executor("local", jobs, None), progress=False)
    t_run = time.perf_counter() - t0
    t0 = time.perf_counter()
    again = run_study(st, out, make_executor("local", jobs, None), progress=False)
    t_cached = time.perf_counter() - t0
    case = st.cases[0]
    ch = RunDir(out).load_timeseries(case.case_id)
    t0 = time.perf_counter()
    if ch is not None:
        compute_metrics(ch, case.context, case.request)
    t_metrics = time.perf_counter() - t0
    return {
        "study": st.spec.name, "cases": len(st.cases), "failed": res.failed, "prepare_s": t_prep,
        "run_s": t_run, "cached_rerun_s": t_cached, "cached_cases": again.cached,
        "metrics_one_case_s": t_metrics, "rows_one_case": 0 if ch is None else len(ch),
        "mean_case_wall_s": float(res.summary["wall_time_s"].mean()),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--layouts", action="store_true", help="also run studies/thesis/layouts_traction.yaml")
    ap.add_argument("--uncertainty", action="store_true",
                    help="also run studies/uncertainty/layouts_loam.yaml (about 12 minutes on 2 cores)")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    base = args.out or Path(tempfile.mkdtemp(prefix="awdcli-bench-"))
    studies = [ROOT / "studies" / "quickstart.yaml"]
    if args.layouts:
        studies.append(ROOT / "studies" / "thesis" / "layouts_traction.yaml")
    if args.uncertainty:
        studies.append(ROOT / "studies" / "uncertainty" / "layouts_loam.yaml")
    for s in studies:
        r = bench(s, base / s.stem, args.jobs)
        print(f"{r['study']}: {r['cases']} cases ({r['failed']} failed), jobs={args.jobs}")
        print(f"  prepare {r['prepare_s']:.2f} s | run {r['run_s']:.1f} s | cached re-run "
              f"{r['cached_rerun_s']:.2f} s ({r['cached_cases']} cached) | mean case wall "
              f"{r['mean_case_wall_s']:.1f} s | metrics of one case ({r['rows_one_case']} rows) "
              f"{1000 * r['metrics_one_case_s']:.1f} ms")


if __name__ == "__main__":
    main()
