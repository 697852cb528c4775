"""Cost of one visco-lock unit evaluation inside compiled code, and of the default rig run.

Run: python benchmarks/bench_visco.py
Prints the mean time of ``unit_rhs`` per call, measured in a compiled loop (so without the
Python call overhead), for LSD II and the VC at each model level and in the hump mode, the
time of one device call (shaft-to-carrier LSD: unit kernel and torque split), and the wall
time of ``awdcli rig`` default run (LSD II, full model, 45 s at 1 ms).
"""

from __future__ import annotations

import time

import numba
import numpy as np

from awdcli.config import load_device, load_fluid
from awdcli.manoeuvres.rig_profile import load_profile, parse_segments
from awdcli.sim.rig import run_rig
from awdcli.visco.params import MODEL_LEVELS, from_config
from awdcli.visco.unit import (
    MODE_HUMP,
    N_UNIT_CHANNELS,
    N_UNIT_STATE,
    X_MODE,
    X_PLATE,
    initial_state,
    unit_rhs,
)
from awdcli.visco.devices import lsd_stc_rhs
from awdcli.visco.hump import xi_stop


@numba.njit(cache=True)
def _loop(n, x, p, dx, ch):
    acc = 0.0
    for i in range(n):
        acc += unit_rhs(5.0 + 1e-6 * i, x, p, dx, ch)
    return acc


@numba.njit(cache=True)
def _device_loop(n, x, p, dx, ch):
    acc = 0.0
    for i in range(n):
        left, right = lsd_stc_rhs(0.0, 10.0 + 1e-6 * i, 300.0, x, p, dx, ch)
        acc += left - right
    return acc


def per_call_us(p, x, n=200_000, loop=_loop) -> float:
    """Best of three mean times of one call inside the compiled ``loop`` [us]."""
    dx = np.zeros(N_UNIT_STATE)
    ch = np.zeros(N_UNIT_CHANNELS)
    loop(10, x, p, dx, ch)
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        loop(n, x, p, dx, ch)
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e6


def main() -> None:
    for name in ("lsd2", "vc"):
        dev = load_device(name)
        flu = load_fluid(dev.default_fluid)
        for level in MODEL_LEVELS:
            p = from_config(dev, flu, model=level)
            x = initial_state(p, 299.15)
            print(f"{name:5s} {level:10s} shear mode: {per_call_us(p, x):7.3f} us/call")
        p = from_config(dev, flu, model="full")
        x = initial_state(p, 420.0)
        x[X_MODE] = MODE_HUMP
        x[X_PLATE] = xi_stop(p)
        print(f"{name:5s} {'full':10s} hump mode : {per_call_us(p, x):7.3f} us/call")
    dev = load_device("lsd2")
    p = from_config(dev, load_fluid("lsd2"), model="full")
    x = initial_state(p, 299.15)
    print(f"lsd2  full       device call (shaft-to-carrier LSD, lsd_stc_rhs): {per_call_us(p, x, loop=_device_loop):7.3f} us/call")
    t, w = load_profile(None)
    run_rig(p, t, w, 299.15)  # compile
    walls = []
    for _ in range(3):
        t0 = time.perf_counter()
        run_rig(p, t, w, 299.15)
        walls.append(time.perf_counter() - t0)
    print(f"default rig run (lsd2, full, 45 s, 45000 RK4 steps): {min(walls):.3f} s wall")
    vc = from_config(load_device("vc"), load_fluid("vc"), model="full")
    for label, prof, limit in (("vc hump, ramp:100:10,hold:590, drive limit 500 N m", "ramp:100:10,hold:590", 500.0),
                               ("vc at 5000 rpm, ramp:5000:1,hold:1 (step control)", "ramp:5000:1,hold:1", None)):
        t, w = parse_segments(prof)
        t0 = time.perf_counter()
        r = run_rig(vc, t, w, 299.15, output_dt_s=0.25, drive_torque_limit_Nm=limit)
        print(f"{label}: {time.perf_counter() - t0:.2f} s wall, up to {r.meta['max_substeps']} sub-steps per step")


if __name__ == "__main__":
    main()
