"""First-run benchmark: the quick start of a new installation, with an empty kernel cache.

Usage::

    python benchmarks/bench_first_run.py              # quick start, fresh NUMBA_CACHE_DIR
    python benchmarks/bench_first_run.py --install    # also `pip install -e .` into a new venv
    python benchmarks/bench_first_run.py --jobs 1 --keep /tmp/first-run

Runs ``awdcli run studies/quickstart.yaml`` as a new user would (a subprocess, stderr not a
terminal) with ``NUMBA_CACHE_DIR`` set to a new empty folder, so every numerical kernel is
compiled, then runs it again with the cache filled (``--force``). With ``--install`` the
command is the ``awdcli`` of a new virtual environment made by ``pip install -e .`` (timed as
``pip_install_s``). Reports, in seconds of wall time from the start of the command:

* ``first_line_s``: the first line on stderr (the compile notice on a first run);
* ``compiled_s``: the line that says the kernels are compiled;
* ``total_s``: the end of the run; ``cpu_s``: CPU time of the run and its worker processes;
* ``case_wall_time_s``: the ``wall_time_s`` of each case from ``summary.csv`` (compile time
  excluded).

Targets (issue 14): first progress line < 10 s after ``pip install -e .``; whole first quick
start < 90 s on a 2-core machine. ``load_average`` tells how busy the machine was: on a shared
machine the wall times grow with it, the CPU times do not.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _cpu_children() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def timed_run(cmd: list[str], env: dict, t_origin: float) -> dict:
    """Run ``cmd``; times [s] of its stderr lines counted from ``t_origin``."""
    cpu0 = _cpu_children()
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, bufsize=1)
    lines = []
    for line in proc.stderr:
        lines.append((time.perf_counter() - t_origin, line.rstrip()))
    proc.wait()
    total = time.perf_counter() - t_origin
    compiled = next((t for t, ln in lines if ln.startswith("compiled ")), None)
    return {
        "exit_code": proc.returncode,
        "first_line_s": lines[0][0] if lines else None,
        "compiled_s": compiled,
        "total_s": total,
        "cpu_s": _cpu_children() - cpu0,
        "stderr": [f"{t:7.1f} s  {ln}" for t, ln in lines],
    }


def install_venv(where: Path) -> tuple[Path, float]:
    """A new virtual environment that sees this one's packages, with awdcli installed by
    ``pip install -e .`` (the dependencies are this environment's; the build backend is fetched
    as for any install); its awdcli and the install time [s]."""
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(where)], check=True)
    site = Path(sysconfig.get_path("purelib", vars={"base": str(where), "platbase": str(where)}))
    site.mkdir(parents=True, exist_ok=True)
    (site / "_outer_env.pth").write_text(sysconfig.get_path("purelib") + "\n")
    py = where / "bin" / "python"
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "-q", "--no-deps",
                    "-e", str(ROOT)], check=True, cwd=ROOT)
    return where / "bin" / "awdcli", time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--install", action="store_true", help="also time `pip install -e .` in a new venv")
    ap.add_argument("--keep", type=Path, help="folder for the run and the cache (kept)")
    args = ap.parse_args()

    work = args.keep or Path(tempfile.mkdtemp(prefix="awdcli-first-run-"))
    shutil.rmtree(work / "numba-cache", ignore_errors=True)
    shutil.rmtree(work / "run", ignore_errors=True)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(work / "numba-cache"))
    env.pop("PYTHONWARNINGS", None)
    report: dict = {"load_average": os.getloadavg(), "jobs": args.jobs}
    awdcli = [sys.executable, "-m", "awdcli"]
    if args.install:
        exe, t_install = install_venv(work / "venv")
        awdcli = [str(exe)]
        env.pop("PYTHONPATH", None)
        report["pip_install_s"] = t_install
    else:
        env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    cmd = [*awdcli, "run", "studies/quickstart.yaml", "--out", str(work / "run"), "--jobs", str(args.jobs)]
    report["first_run"] = timed_run(cmd, env, time.perf_counter())
    try:
        import pandas as pd

        summary = pd.read_csv(work / "run" / "summary.csv")
        report["case_wall_time_s"] = dict(zip(summary["case_id"], summary["wall_time_s"]))
    except (OSError, KeyError, ImportError):
        pass
    report["cached_run"] = timed_run([*cmd, "--force"], env, time.perf_counter())
    for key in ("first_run", "cached_run"):
        r = report[key]
        print(f"{key}: exit {r['exit_code']}, first line {r['first_line_s']:.1f} s, "
              f"kernels compiled at {r['compiled_s'] if r['compiled_s'] is None else round(r['compiled_s'], 1)} s, "
              f"total {r['total_s']:.1f} s, CPU {r['cpu_s']:.1f} s", file=sys.stderr)
    print(json.dumps(report, indent=2))
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
