"""Wall time of one drawbar pull case behind the load vehicle (6.2.1) and the quasi-steady
reach of its curve, against the load ramp.

The load vehicle's braking capacity grows at ``towing_force_rate_N_per_s`` and slower while
the test vehicle decelerates (``inertia_limit``: it stops growing where ``m |a|`` reaches that
fraction of it).  A constant ramp (``--inertia-limit 0.5`` comes close) makes the vehicle
decelerate ever faster as the pull-slip curve flattens towards full slip, so its samples
stop being quasi-steady (``|m a_x| < 2 %`` of the pull) well before the peak, and for a
vehicle with a small pull (FWD, RWD) nearly everywhere, since the inertia ratio scales with
``rate / (F dF/di)``.  For each setting the script prints the simulated and wall time, the
CPU time, the reported (quasi-steady) maximum drawbar pull, its slip, and the largest towing
force of the run.

Measured (clay, tyres at 1 bar, rk4 1 ms, one process on the shared 2-core machine; wall
times depend on how many other jobs share it, the CPU time of the O-L-O default is 12 s):

==============================  ======  ===========  ==========================  ===========
ramp                            layout  simulated s  quasi-steady max N          slip at max
==============================  ======  ===========  ==========================  ===========
default: 200 N/s, limit 1 %     O-L-O   144          13 730 (peak tow 13 918)    0.84
default: 200 N/s, limit 1 %     FWD     145          5 834 (peak tow 5 943)      0.83
constant 100 N/s                O-L-O   147          13 360 (peak tow 14 475)    0.64
constant 100 N/s                FWD     69           167 (none past the settle)  0.02
constant 200 N/s                O-L-O   76           12 090                      0.43
constant 2000 N/s               O-L-O   11           none quasi-steady           --
==============================  ======  ===========  ==========================  ===========

Usage::

    python benchmarks/bench_drawbar.py                    # the default ramp, O-L-O on clay
    python benchmarks/bench_drawbar.py --rates 100,200 --inertia-limit 0.5 --layout FWD
"""

from __future__ import annotations

import argparse
import time

from awdcli.config import load_case
from awdcli.manoeuvres.simulate import run_case
from awdcli.metrics import traction
from awdcli.study.load import context_from_case


def case_for(layout: str, soil: str, rate: float, inertia_limit: float):
    return load_case({
        "vehicle": "defender110", "soil": soil, "layout": layout,
        "manoeuvre": {"type": "drawbar_pull", "towing_force_rate_N_per_s": rate, "inertia_limit": inertia_limit},
        "solver": {"method": "rk4", "output_step_s": 0.05},
        "overrides": {"vehicle.tyre.inflation_pressure_front_bar": 1.0,
                      "vehicle.tyre.inflation_pressure_rear_bar": 1.0},
    })


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rates", default="200", help="comma-separated ramp rates [N/s]")
    ap.add_argument("--inertia-limit", type=float, default=0.01,
                    help="inertia force at which the load stops growing, fraction of the load [-]")
    ap.add_argument("--layout", default="O-L-O")
    ap.add_argument("--soil", default="clay")
    a = ap.parse_args()
    for rate in (float(r) for r in a.rates.split(",")):
        case = case_for(a.layout, a.soil, rate, a.inertia_limit)
        w0, c0 = time.perf_counter(), time.process_time()
        res = run_case(case)
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        m = traction.traction_metrics(res.channels, context_from_case(case))
        print(f"{rate:7.0f} N/s: {res.meta['duration_s']:6.1f} s simulated, wall {wall:6.1f} s, cpu {cpu:6.1f} s, "
              f"max pull {m['max_drawbar_pull_N']:8.0f} N at slip {m['slip_at_max_drawbar_pull']:.2f}, "
              f"peak towing force {m['peak_towing_force_N']:8.0f} N")


if __name__ == "__main__":
    main()
