"""Thesis trends on the library vehicle, reduced to short runs (ch. 4.4, 6.3).

* fig. 4.12: full-throttle acceleration: loam slowest, clay fastest;
* fig. 4.13: lower inflation pressure accelerates faster on loam;
* fig. 4.14: on sand, open centre differential: front net tractive force > rear; locked:
  rear > front;
* fig. 4.17 / 6.14: ramp steer on clay: FWD the most understeering, RWD the most
  oversteering (yaw rate per steer angle lowest / highest);
* fig. 4.15: more weight on the front axle gives a higher yaw-rate gain on sand.

All runs use the library files as shipped (vehicle defender110, soils clay, loam, sand).
"""

from __future__ import annotations

import numpy as np
import pytest

from awdcli.config import load_case
from awdcli.manoeuvres.simulate import run_case

def _run(soil, layout, man, overrides=None):
    data = {"vehicle": "defender110", "soil": soil, "layout": layout, "manoeuvre": man,
            "solver": {"method": "rk4", "output_step_s": 0.05}}
    if overrides:
        data["overrides"] = overrides
    return run_case(load_case(data)).channels


ACCEL = {"type": "acceleration", "duration_s": 7.0}


def _soil_run(soil):
    return _run(soil, "O-O-O", ACCEL)


def test_soils_loam_slowest_clay_fastest():
    v = {s: _soil_run(s)["speed_kmh"].iloc[-1] for s in ("clay", "loam", "sand")}
    assert v["clay"] > v["sand"] > v["loam"] > 1.0, v


@pytest.mark.xfail(strict=True, reason=(
    "differs from fig. 4.13: after 7 s on loam 1.0/1.0 bar reaches 35.82 km/h against 35.96 km/h "
    "at 1.9/3.3 bar (RK4 and LSODA agree within 0.01 km/h). The trend held only under the fixed-step "
    "clutch chatter of earlier versions: on that code LSODA also gave 35.47 < 35.57 km/h, while its "
    "RK4 gave the reverse; the axle torque reactions are not the cause (without them 35.47 < 35.58)."))
def test_lower_inflation_pressure_accelerates_faster_on_loam():
    base = _run("loam", "O-O-O", ACCEL)
    low = _run("loam", "O-O-O", ACCEL, {"vehicle.tyre.inflation_pressure_front_bar": 1.0,
                                        "vehicle.tyre.inflation_pressure_rear_bar": 1.0})
    # the effect is small on loam (about 1 % of the speed after 7 s, 3 % in the time to
    # 50 km/h, docs/validation.md); the margin is 20 times RK4's error against solve_ivp
    assert low["speed_kmh"].iloc[-1] > base["speed_kmh"].iloc[-1] + 0.2
    assert low["x_m"].iloc[-1] > base["x_m"].iloc[-1]


def test_centre_differential_lock_on_sand():
    man = {"type": "acceleration", "duration_s": 5.0}
    out = {}
    for lay in ("O-O-O", "O-L-O"):
        ch = _run("sand", lay, man)
        late = ch["time_s"] > 2.0
        out[lay] = (ch["net_tractive_force_front_N"][late].mean(), ch["net_tractive_force_rear_N"][late].mean())
    (fo, ro), (fl, rl) = out["O-O-O"], out["O-L-O"]
    assert fo > ro, out
    assert rl > fl, out


def test_ramp_steer_fwd_understeers_rwd_oversteers_on_clay():
    man = {"type": "ramp_steer", "duration_s": 6.0, "speed_kmh": 40.0, "start_time_s": 1.0,
           "steer_rate_deg_per_s": 2.0}
    gain = {}
    for lay in ("FWD", "O-O-O", "RWD"):
        ch = _run("clay", lay, man)
        late = ch["time_s"] > 4.0
        gain[lay] = float(np.mean(ch["yaw_rate_radps"][late] / ch["steer_deg"][late]))
    assert gain["FWD"] < gain["O-O-O"] < gain["RWD"], gain


def test_front_weight_raises_yaw_rate_gain_on_sand():
    man = {"type": "step_steer", "duration_s": 5.0, "speed_kmh": 40.0, "gear": 3, "start_time_s": 0.5}
    gains = []
    for front_kg in (1200.0, 1600.0):
        ov = {"vehicle.mass.front_axle_load_kg": front_kg, "vehicle.mass.rear_axle_load_kg": 2950.0 - front_kg}
        ch = _run("sand", "O-O-O", man, ov)
        late = ch["time_s"] > 4.0
        gains.append(float(np.mean(ch["yaw_rate_radps"][late])) / 2.0)
    assert gains[1] > gains[0], gains
