"""Cost of one four-wheel evaluation of the elastic-tyre model (position-driven kernel).

Runs the compiled kernel for the four wheels of the reference vehicle (front 1.9 bar, rear
3.3 bar, 205R16) on each library soil, as the vehicle simulator calls it once per wheel per
right-hand-side evaluation, and prints the mean time per four-wheel evaluation [us]: cold
(:func:`awdcli.terra.contact.wheel_position`, every equilibrium solved from its full bracket)
and warm-started from each wheel's previous solution as inside the fixed-step integrator
(:func:`awdcli.terra.contact.wheel_position_warm`, the hub penetration moving by about 1 um
per call, of the order of a vehicle's wheel between two RK4 stages).

Measured (best of 5, 2000 evaluations, shared 2-core development machine): cold 16-20 us,
warm 7-8 us per four-wheel evaluation on clay, loam and sand.  With --switch (the
rigid/elastic switch of 3.2.3) and --curved (the curved-contact correction), measured on a
heavily loaded machine against the default in the same minutes (CPU time per four-wheel
evaluation, cold, clay / loam / sand): default 28.2 / 23.4 / 23.2 us, switch 20.8 / 8.4 /
25.2 us (a rigid-mode wheel needs one soil integral), switch + curved 24.2 / 8.3 / 29.4 us.

Usage: python benchmarks/bench_terra.py [--repeat N] [--switch] [--curved]
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np

import awdcli.terra as T
from awdcli.config import load_soil, load_vehicle
from awdcli.terra import columns as C
from awdcli.terra.contact import warm_start, wheel_position, wheel_position_warm


@numba.njit(cache=True)
def _four_wheels(n_rep, pen, rate, vx, vy, omega, soil, tyre_f, tyre_r, opts, out):
    """``n_rep`` four-wheel evaluations (penetration [m], rate [m/s], hub velocity [m/s], spin
    [rad/s]); returns the sum of Fx [N] so that the work cannot be skipped."""
    total = 0.0
    for r in range(n_rep):
        jitter = 1e-7 * (r % 7)  # vary the input so nothing is hoisted out of the loop
        for w in range(4):
            tyre = tyre_f if w < 2 else tyre_r
            wheel_position(pen[w] + jitter, rate[w], vx[w], vy[w], omega[w], 0.0, 0.0, 0.0,
                           soil, tyre, opts, out[w])
            total += out[w, C.FX]
    return total


@numba.njit(cache=True)
def _four_wheels_warm(n_rep, pen, rate, vx, vy, omega, soil, tyre_f, tyre_r, opts, out):
    """:func:`_four_wheels` warm-started (``opts.warm`` rows switched on), the penetrations
    moving by about 1 um from one evaluation to the next."""
    total = 0.0
    warm_start(opts.warm, True)
    for r in range(n_rep):
        wobble = 1e-6 * np.sin(0.05 * r)
        for w in range(4):
            tyre = tyre_f if w < 2 else tyre_r
            wheel_position_warm(pen[w] + wobble, rate[w], vx[w], vy[w], omega[w], 0.0, 0.0,
                                0.0, soil, tyre, opts, opts.warm[w], out[w])
            total += out[w, C.FX]
    warm_start(opts.warm, False)
    return total


def main() -> None:
    """Print the time per four-wheel evaluation [us] on each library soil."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2000, help="four-wheel evaluations per soil")
    parser.add_argument("--switch", action="store_true", help="rigid/elastic switch of 3.2.3")
    parser.add_argument("--curved", action="store_true", help="curved-contact correction")
    args = parser.parse_args()
    veh = load_vehicle("defender110")
    tf = T.tyre_from_config(veh.tyre, "front")
    tr = T.tyre_from_config(veh.tyre, "rear")
    opts = T.make_options(mode_switch=args.switch, curved_contact=args.curved)
    out = np.zeros((4, C.N_OUT))
    vx = np.full(4, 5.0)
    vy = np.array([0.2, 0.2, 0.1, 0.1])
    omega = vx / tf.rolling_radius * 1.15          # about 13 % slip
    rate = np.array([0.01, -0.01, 0.02, -0.02])
    results = {}
    for name in ("clay", "loam", "sand"):
        soil = T.soil_from_config(load_soil(name))
        # hub penetrations of a static wheel load of 3000 / 4300 N (front / rear)
        pen = np.empty(4)
        for w, (tyre, load) in enumerate(((tf, 3000.0), (tf, 3000.0), (tr, 4300.0), (tr, 4300.0))):
            row = T.evaluate_load(load, 5.0, 0.0, 5.0 / tyre.rolling_radius, soil, tyre, opts)
            pen[w] = row[C.SINKAGE_STATIC] + row[C.DEFLECTION]
        _four_wheels(10, pen, rate, vx, vy, omega, soil, tf, tr, opts, out)  # compile / warm
        best_wall = np.inf
        best_cpu = np.inf
        for _ in range(5):
            t0 = time.perf_counter()
            c0 = time.process_time()
            _four_wheels(args.repeat, pen, rate, vx, vy, omega, soil, tf, tr, opts, out)
            best_cpu = min(best_cpu, (time.process_time() - c0) / args.repeat * 1e6)
            best_wall = min(best_wall, (time.perf_counter() - t0) / args.repeat * 1e6)
        results[name] = best_wall
        _four_wheels_warm(10, pen, rate, vx, vy, omega, soil, tf, tr, opts, out)
        best_warm = np.inf
        for _ in range(5):
            t0 = time.perf_counter()
            _four_wheels_warm(args.repeat, pen, rate, vx, vy, omega, soil, tf, tr, opts, out)
            best_warm = min(best_warm, (time.perf_counter() - t0) / args.repeat * 1e6)
        print(f"{name:5s}: {best_wall:7.2f} us wall, {best_cpu:7.2f} us CPU per four-wheel "
              f"evaluation, {best_warm:7.2f} us warm-started "
              f"(Fz = {', '.join(f'{v:.0f}' for v in out[:, C.FZ])} N)")
    print(f"worst soil: {max(results.values()):.2f} us wall-clock (target <= 50 us)")


if __name__ == "__main__":
    main()
