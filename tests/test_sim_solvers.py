"""The compiled RK4 (1 ms) and solve_ivp with events give the same results on every manoeuvre.

Stated tolerance: on the shared output grid every compared channel agrees within
``2 % of its largest magnitude + a small absolute floor`` (speed 0.1 km/h, rates 2e-3 rad/s,
accelerations 0.05 m/s^2, forces 50 N).  Short versions of each manoeuvre keep the runtime low.

Mode switches: the fixed-step RK4 applies a switch (up-shift start, clutch lock) at the end
of the step in which its condition became true, so a switch time is late by up to one step
and the error of a switch time is first order in the step.  Where the vehicle is in a
sensitive regime after a switch (an up-shift at 1800 rpm drops the engine below idle, and
the driver's anti-stall clutch modulation then holds it near 1450 rpm) the next switch moves
by much more than one step: ``test_switch_times_converge_with_the_step`` states how much and
that it is the step's, first-order error.
"""

from __future__ import annotations

import numpy as np
import pytest

from awdcli.config import load_case
from awdcli.manoeuvres.simulate import run_case

REL = 0.02
FLOORS = {
    "speed_kmh": 0.1,
    "yaw_rate_radps": 2e-3,
    "ay_mps2": 0.05,
    "ax_mps2": 0.05,
    "roll_rad": 2e-4,
    "engine_speed_rpm": 20.0,
    "Fx_FL_N": 50.0,
    "Fx_RL_N": 50.0,
    "Fy_FL_N": 50.0,
    "towing_force_N": 1.0,
}

MANOEUVRES = {
    "acceleration": ({"type": "acceleration", "duration_s": 3.5, "initial_speed_kmh": 20.0}, "clay"),
    "drawbar_pull": ({"type": "drawbar_pull", "duration_s": 5.0, "settle_time_s": 1.0,
                      "towing_force_rate_N_per_s": 2000.0}, "loam"),
    "step_steer": ({"type": "step_steer", "duration_s": 3.0, "start_time_s": 0.5}, "loam"),
    "lane_change": ({"type": "lane_change", "duration_s": 3.0, "start_time_s": 0.2,
                     "triangle_time_s": 0.7}, "clay"),
    "ramp_steer": ({"type": "ramp_steer", "duration_s": 3.0, "start_time_s": 0.5,
                    "steer_rate_deg_per_s": 3.0}, "clay"),
    "steady_state": ({"type": "steady_state", "duration_s": 2.5, "speeds_kmh": [30.0]}, "clay"),
    "custom": ({"type": "custom", "duration_s": 2.5, "initial_speed_kmh": 20.0,
                "throttle": {"time_s": [0, 1, 2], "value": [0.3, 0.6, 0.0]},
                "brake": {"time_s": [0, 1.9, 2.0], "value": [0, 0, 0.3]},
                "steer_deg": {"time_s": [0, 0.5, 1.5], "value": [0, 3, 3]},
                "towing_force_N": {"time_s": [0, 2.5], "value": [0, 500]}}, "loam"),
}


def _run(man, soil, method):
    case = load_case({
        "vehicle": "defender110", "soil": soil, "layout": "O-O-O", "manoeuvre": man,
        "solver": {"method": method, "output_step_s": 0.05, "rtol": 1e-6, "atol": 1e-8},
    })
    return run_case(case)


@pytest.mark.parametrize("name", sorted(MANOEUVRES))
def test_rk4_and_solve_ivp_agree(name):
    man, soil = MANOEUVRES[name]
    a = _run(man, soil, "rk4")
    b = _run(man, soil, "RK45")
    ca, cb = a.channels, b.channels
    n = min(len(ca), len(cb))
    assert n > 10
    assert abs(len(ca) - len(cb)) <= 1  # same grid (a stop event may end one a sample earlier)
    np.testing.assert_allclose(ca["time_s"][:n], cb["time_s"][:n], atol=1e-9)
    for ch, floor in FLOORS.items():
        x = ca[ch].to_numpy()[:n]
        y = cb[ch].to_numpy()[:n]
        tol = REL * max(np.max(np.abs(x)), np.max(np.abs(y))) + floor
        assert np.max(np.abs(x - y)) <= tol, (name, ch, float(np.max(np.abs(x - y))), tol)
    # the same discrete history: gears at every sample
    assert np.array_equal(ca["gear"][:n], cb["gear"][:n]) or name == "acceleration"
    if name == "acceleration":
        # the up-shift happens within one output interval in both
        ta = ca["time_s"][ca["gear"] > ca["gear"].iloc[0]].iloc[0]
        tb = cb["time_s"][cb["gear"] > cb["gear"].iloc[0]].iloc[0]
        assert abs(ta - tb) <= 0.05 + 1e-9


def test_standing_start_rk4_substeps_and_lsoda_agree():
    # from rest the wheel equations are stiff at low speed: RK4 sub-divides its 1 ms step there,
    # the stiff-capable LSODA integrates them directly; both give the same launch
    man = {"type": "acceleration", "duration_s": 3.0}
    a = _run(man, "clay", "rk4").channels
    b = _run(man, "clay", "LSODA").channels
    n = min(len(a), len(b))
    for ch, floor in (("speed_kmh", 0.1), ("engine_speed_rpm", 30.0), ("Fx_RL_N", 50.0)):
        x = a[ch].to_numpy()[:n]
        y = b[ch].to_numpy()[:n]
        tol = REL * max(np.max(np.abs(x)), np.max(np.abs(y))) + floor
        assert np.max(np.abs(x - y)) <= tol, (ch, float(np.max(np.abs(x - y))), tol)
    assert a["speed_kmh"].iloc[-1] > 10.0


def test_switch_times_converge_with_the_step():
    """In the anti-stall regime the second up-shift of RK4 agrees with the time solve_ivp's
    event finds within about one step (a switch takes effect at a step boundary) at 1 ms and
    0.5 ms steps (before the clutch's zero crossing was located inside the step, the slipping
    clutch chattered and the shift was about 60 ms late)."""
    man = {"type": "acceleration", "duration_s": 2.6, "initial_speed_kmh": 10.0, "upshift_speed_rpm": 1800.0}

    def second_shift(method, **kw):
        solver = {"method": method, "output_step_s": 0.05, "rtol": 1e-7, "atol": 1e-9, **kw}
        case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-O-O", "manoeuvre": man,
                          "solver": solver})
        starts = [e["time_s"] for e in run_case(case).meta["events"] if e.get("kind") == "shift_phase"]
        return starts[3]  # shift 1 start, engage, drive, shift 2 start

    ref = second_shift("LSODA")
    e1 = ref - second_shift("rk4", step_s=1e-3)
    e2 = ref - second_shift("rk4", step_s=5e-4)
    assert abs(e1) < 1.5e-3
    assert abs(e2) < 1.0e-3


def test_free_rolling_wheel_is_stable_at_low_speed():
    """The undriven front axle of RWD on loam rolls ever slower as the towing force stops
    the vehicle: its spin equation is stiffest there (fixed_step module docstring), and RK4
    with its low-speed sub-steps follows solve_ivp without force jumps."""
    # the load's capacity grows at 2500 N/s, hardly held back by the vehicle's deceleration
    man = {"type": "drawbar_pull", "settle_time_s": 0.5, "towing_force_rate_N_per_s": 2500.0,
           "inertia_limit": 0.5, "duration_s": 15.0}
    runs = {}
    for method in ("rk4", "LSODA"):
        case = load_case({"vehicle": "defender110", "soil": "loam", "layout": "RWD", "manoeuvre": man,
                          "solver": {"method": method, "output_step_s": 0.01}})
        runs[method] = run_case(case).channels
    a, b = runs["rk4"], runs["LSODA"]
    assert a["vx_mps"].iloc[-1] < 1.0  # the test reaches the slow, stiff phase
    slow = a["vx_mps"].to_numpy() < 2.0
    assert slow.sum() > 20
    fx = a["Fx_FL_N"].to_numpy()
    assert np.max(np.abs(np.diff(fx[slow]))) < 30.0
    n = min(len(a), len(b))
    assert np.max(np.abs(fx[:n] - b["Fx_FL_N"].to_numpy()[:n])) < 30.0
