"""Real-time factor of the full vehicle simulation (issue 5 benchmark).

Runs the full-throttle acceleration from rest on clay (thesis fig. 4.11, 30 s by default) with
the full model for each layout family, once with the compiled fixed-step RK4 (1 ms) and once
with solve_ivp, and prints simulated time / wall time.  The first run of each layout also
compiles (numba caches the result), so every case is run once untimed first.

Measured on the current model (30 s on clay, 2-core development machine, whose speed drifts
by up to a factor of 2 within minutes, so only interleaved runs compare versions), rk4, in
eight runs of every family over an hour; the version before in two runs interleaved with the
first two:

================  =====================  ==========================================
family            rk4 [x], min / median  before the kernels ran without numba's
                  / max of 8             reference counting (same minutes)
================  =====================  ==========================================
O-O-O             9.6 / 12.1 / 14.9      8.3-10.6
O-L-O, L-L-L      10.5 / 12.0 / 17.4     7.9-9.1
O-O-O@30:70       10.6 / 14.1 / 15.5     8.8-9.6
O-VC-O            8.1 / 9.9 / 12.3       4.8-8.4
O-SS-O            8.0 / 9.4 / 12.8       5.1-7.7
O-SC-O            8.1 / 10.1 / 13.1      6.7-8.0
FWD, RWD          9.2 / 14.7 / 16.6      7.3-8.4
================  =====================  ==========================================

The low ends are runs at the machine's slow moments (the version before gave 4.8-8x in the
same minutes).  At a quiet moment, ``--repeat 3``: 17.3x O-O-O, 17.1x O-L-O, 16.0x L-L-L,
16.9x O-O-O@30:70, 12.0x O-VC-O, 13.0x O-SS-O, 13.4x O-SC-O, 16.2x FWD, 16.4x RWD; the version
before, run next, 8.4-10.8x (8.8x O-VC-O, 10.2x O-O-O); the channels of both versions are bit-identical.  The right-hand side and its
sub-models allocate nothing and run without the runtime (:mod:`awdcli.kernels`): with it,
every call of a sub-model counted the arrays of the parameter tuples it was passed up and
down again, about a quarter of the run time.  The earlier steps: the 8-point quadrature of
the visco-lock shear integrals and the hump's four fixed-point iterations (docs/visco.md),
-22 to -25 % time O-VC-O; the launch's sub-steps sized from the slow wheels' spin
stiffness (:mod:`awdcli.sim.fixed_step`), 12 % fewer right-hand sides (142 000 to 124 700
for O-O-O); the energy-audit powers computed only for the recorded rows.  About 4
right-hand sides per 1 ms step plus the launch's sub-steps (the step cannot grow: the
driveline's overdamped pinion/propeller-shaft mode, an eigenvalue of about -2030 1/s, puts
RK4's stability limit at 1.37 ms, and 1.5 ms diverges); a visco-lock unit adds its
rheology, bulk pressure, plate drift and edge contact (eq. 5.58) and the massless
coordinate's Newton iterations.  In the rk4 loop the tyres' equilibrium is warm-started from
each wheel's previous solution (:func:`awdcli.terra.contact.warm_start`), about 1.5
soil-force evaluations per wheel instead of 7.  LSODA over the first 10 s (the launch):
1.5-2.4x for O-O-O and RWD, 0.56-0.65x for O-VC-O (the units' hump-mode check ends its
segments every 5 ms).

Usage::

    python benchmarks/bench_sim.py                       # 30 s, every family, rk4 and LSODA
    python benchmarks/bench_sim.py --duration 5 --layouts O-O-O,O-L-O --ivp RK45
    python benchmarks/bench_sim.py --ivp "" --repeat 3     # rk4 only, best of 3 per case
"""

from __future__ import annotations

import argparse
import time

from awdcli.config import load_case
from awdcli.manoeuvres.simulate import run_case

FAMILIES = ("O-O-O", "O-L-O", "L-L-L", "O-O-O@30:70", "O-VC-O", "O-SS-O", "O-SC-O", "FWD", "RWD")


def case_for(layout: str, method: str, duration: float):
    return load_case({
        "vehicle": "defender110", "soil": "clay", "layout": layout,
        "manoeuvre": {"type": "acceleration", "duration_s": duration},
        "solver": {"method": method, "output_step_s": 0.01},
    })


def measure(layout: str, method: str, duration: float, repeat: int = 1) -> tuple[float, float]:
    """Wall time [s] and real-time factor [-] of the fastest of ``repeat`` runs (after a
    warm-up run)."""
    run_case(case_for(layout, method, min(duration, 0.5)))  # compile / load the cache
    case = case_for(layout, method, duration)
    best = float("inf")
    for _ in range(max(1, repeat)):
        t = time.perf_counter()
        res = run_case(case)
        best = min(best, time.perf_counter() - t)
    return best, res.meta["duration_s"] / best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=30.0, help="simulated seconds per run")
    ap.add_argument("--layouts", default=",".join(FAMILIES), help="comma-separated layout codes")
    ap.add_argument("--ivp", default="LSODA", help="solve_ivp method (empty to skip)")
    ap.add_argument("--repeat", type=int, default=1, help="runs per case, the fastest reported")
    args = ap.parse_args()
    print(f"full-throttle acceleration on clay, {args.duration:g} s simulated, defender110")
    print(f"{'layout':<14}{'method':<8}{'wall [s]':>10}{'real-time factor':>18}")
    for layout in [s for s in args.layouts.split(",") if s]:
        for method in ["rk4"] + ([args.ivp] if args.ivp else []):
            wall, rtf = measure(layout, method, args.duration, args.repeat)
            print(f"{layout:<14}{method:<8}{wall:>10.2f}{rtf:>17.2f}x", flush=True)


if __name__ == "__main__":
    main()
