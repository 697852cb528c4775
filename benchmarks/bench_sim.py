"""Real-time factor of the full vehicle simulation (issue 5 benchmark).

Runs the full-throttle acceleration from rest on clay (thesis fig. 4.11, 30 s by default) with
the full model for each layout family, once with the compiled fixed-step RK4 (1 ms) and once
with solve_ivp, and prints simulated time / wall time.  The first run of each layout also
compiles (numba caches the result), so every case is run once untimed first.

Measured on the current model (30 s on clay, kernels at LLVM level 1, 2-core development
machine, whose speed drifts by up to 30 % within minutes): in interleaved runs against the
version with the 8-point quadrature of the shear integrals and the hump's four fixed-point
iterations (docs/visco.md), O-VC-O 9.9-10.2x against 7.7-7.9x (2.93-3.04 s against
3.78-3.92 s, -22 to -25 %; in the hump mode 58 % of the run), O-SS-O 10.4-10.9x against
9.0-9.2x, O-SC-O 10.2-10.5x against 9.7-10.2x, O-O-O 12.5-12.9x against 12.3-12.5x (no
unit, unchanged); in one run of every family at a slower moment of the machine 11.0-12.1x
for the open, locked, static-split, FWD and RWD families and 8.4-10.0x for the three
visco-lock families.  Before that: rk4 12.9-13.6x for the open,
locked, static-split, FWD and RWD families, 10.2x O-SS-O, 10.0x O-SC-O and 7.95x O-VC-O
in one run of every family; about 20 us per right-hand side
without a visco-lock unit, 4 per 1 ms step plus the low-speed sub-steps of the launch, and
about 30 us with one (each unit adds its rheology, bulk pressure, plate drift and edge contact
of eq. 5.58, and the massless coordinate's Newton iterations, median 5 torque evaluations
beyond the first).  The launch's sub-steps are sized from the slow wheels' spin stiffness
(:mod:`awdcli.sim.fixed_step`): 12 % fewer right-hand sides than with the stiffness bound
alone (142 000 to 124 700 for O-O-O), and in interleaved runs of the two versions (2 pairs
each) -11 to -27 % time O-O-O, -10 to -16 % O-VC-O, -2 to -9 % O-SS-O, -9 to -13 % O-SC-O,
-11 to -26 % FWD.  Against the version before, in interleaved runs (best of 4): -5 % time
O-O-O, -17 % O-VC-O, from the energy-audit powers computed only for the recorded rows and
the scratch arrays of one block. Before the axle torque reactions, the energy audit and the hump physics
of eq. 5.58 alone the same runs gave 12.3-14.2x and 11.5-12.0x (best of 3, a shared machine).
LSODA 9-10x, RWD 5.7x, visco-lock families 1.4-1.6x (earlier model; there LSODA takes about
10 000 right-hand sides per simulated second, each about 70 us called from Python, in
segments of at most 5 ms for the units' hump-mode check).  In the rk4 loop the tyres'
equilibrium is warm-started from each wheel's previous solution
(:func:`awdcli.terra.contact.warm_start`), about 1.5 soil-force evaluations per wheel instead
of 7.

Usage::

    python benchmarks/bench_sim.py                       # 30 s, every family, rk4 and LSODA
    python benchmarks/bench_sim.py --duration 5 --layouts O-O-O,O-L-O --ivp RK45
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


def measure(layout: str, method: str, duration: float) -> tuple[float, float]:
    """Wall time [s] and real-time factor [-] of one run (after a warm-up run)."""
    run_case(case_for(layout, method, min(duration, 0.5)))  # compile / load the cache
    case = case_for(layout, method, duration)
    t = time.perf_counter()
    res = run_case(case)
    wall = time.perf_counter() - t
    return wall, res.meta["duration_s"] / wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=30.0, help="simulated seconds per run")
    ap.add_argument("--layouts", default=",".join(FAMILIES), help="comma-separated layout codes")
    ap.add_argument("--ivp", default="LSODA", help="solve_ivp method (empty to skip)")
    args = ap.parse_args()
    print(f"full-throttle acceleration on clay, {args.duration:g} s simulated, defender110")
    print(f"{'layout':<14}{'method':<8}{'wall [s]':>10}{'real-time factor':>18}")
    for layout in [s for s in args.layouts.split(",") if s]:
        for method in ["rk4"] + ([args.ivp] if args.ivp else []):
            wall, rtf = measure(layout, method, args.duration)
            print(f"{layout:<14}{method:<8}{wall:>10.2f}{rtf:>17.2f}x", flush=True)


if __name__ == "__main__":
    main()
