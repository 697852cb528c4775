"""Wall time of one drawbar pull case behind the load vehicle (6.2.1) and the quasi-steady
part of its curve, against the load ramp rate.

The ramp rate of the load vehicle's braking capacity sets both the cost of a case and how far
along the pull-slip curve the samples stay quasi-steady (``|m a_x| < 2 %`` of the pull): at
full slip the curve flattens, the slip runs away and the vehicle decelerates, so a faster
ramp ends the quasi-steady part at a lower slip.  For each rate the script prints the
simulated and wall time, the CPU time, the reported (quasi-steady) maximum drawbar pull, its
slip, and the largest towing force of the run.

Measured (O-L-O on clay, tyres at 1 bar, rk4 1 ms, one process on the shared 2-core
machine; the wall time depends on how many other jobs share it):

========  ============  ===================================  ==================  ===========
rate N/s  simulated s   time                                 quasi-steady max N  slip at max
========  ============  ===================================  ==================  ===========
100       147           CPU 12.2 s (wall 54 s at load 18)    13 360              0.64
200       76            wall 10.4 s (machine nearly idle)    12 090              0.43
2000      11            --                                   none quasi-steady   --
========  ============  ===================================  ==================  ===========

The curve's own peak (the largest pull the tyres give while the vehicle decelerates to full
slip) is about 13.7 kN at slip 0.8; the default 100 N/s reads 97.5 % of it at a quasi-steady
point, 200 N/s 88 %.

Usage::

    python benchmarks/bench_drawbar.py                    # 100 N/s, O-L-O on clay
    python benchmarks/bench_drawbar.py --rates 100,200 --layout O-VC-O --soil loam
"""

from __future__ import annotations

import argparse
import time

from awdcli.config import load_case
from awdcli.manoeuvres.simulate import run_case
from awdcli.metrics import traction
from awdcli.study.load import context_from_case


def case_for(layout: str, soil: str, rate: float):
    return load_case({
        "vehicle": "defender110", "soil": soil, "layout": layout,
        "manoeuvre": {"type": "drawbar_pull", "towing_force_rate_N_per_s": rate},
        "solver": {"method": "rk4", "output_step_s": 0.05},
        "overrides": {"vehicle.tyre.inflation_pressure_front_bar": 1.0,
                      "vehicle.tyre.inflation_pressure_rear_bar": 1.0},
    })


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rates", default="100", help="comma-separated ramp rates [N/s]")
    ap.add_argument("--layout", default="O-L-O")
    ap.add_argument("--soil", default="clay")
    a = ap.parse_args()
    for rate in (float(r) for r in a.rates.split(",")):
        case = case_for(a.layout, a.soil, rate)
        w0, c0 = time.perf_counter(), time.process_time()
        res = run_case(case)
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        m = traction.traction_metrics(res.channels, context_from_case(case))
        print(f"{rate:7.0f} N/s: {res.meta['duration_s']:6.1f} s simulated, wall {wall:6.1f} s, cpu {cpu:6.1f} s, "
              f"max pull {m['max_drawbar_pull_N']:8.0f} N at slip {m['slip_at_max_drawbar_pull']:.2f}, "
              f"peak towing force {m['peak_towing_force_N']:8.0f} N")


if __name__ == "__main__":
    main()
