"""Energy balance of every manoeuvre type, both integrators, a visco-coupled layout.

Engine work = driveline losses + clutch and device heat + brake heat + tyre slip and rolling
resistance losses + towing, aerodynamic and damper work - axle reaction work + change of the
chassis (kinetic, potential, spring) and driveline (kinetic, shaft) energy (awdcli.sim.energy);
the residual stays within 1 % of the energy turnover.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from awdcli.config import load_case
from awdcli.manoeuvres.simulate import run_case
from awdcli.sim.energy import TERMS, energy_audit

MANOEUVRES = {
    "acceleration": {"type": "acceleration", "duration_s": 1.0},
    "drawbar_pull": {"type": "drawbar_pull", "settle_time_s": 0.2, "towing_force_rate_N_per_s": 8000.0,
                     "duration_s": 1.2},
    "gradeability": {"type": "gradeability", "duration_s": 0.8, "grade_step_pct": 30.0, "max_grade_pct": 30.0},
    "step_steer": {"type": "step_steer", "duration_s": 1.0, "start_time_s": 0.2, "ramp_time_s": 0.3},
    "lane_change": {"type": "lane_change", "duration_s": 1.0, "start_time_s": 0.1, "triangle_time_s": 0.2},
    "ramp_steer": {"type": "ramp_steer", "duration_s": 1.0, "start_time_s": 0.2, "steer_rate_deg_per_s": 5.0},
    "steady_state": {"type": "steady_state", "duration_s": 0.8, "speeds_kmh": [20.0, 40.0]},
    "custom": {"type": "custom", "duration_s": 1.2, "initial_speed_kmh": 20.0,
               "throttle": {"time_s": [0, 0.4], "value": [0.4, 0.0]},
               "brake": {"time_s": [0, 0.5, 0.7], "value": [0, 0, 0.6]},
               "road": {"grade_pct": 8.0, "camber_deg": 3.0}},
}


@pytest.mark.parametrize("method", ["rk4", "LSODA"])
@pytest.mark.parametrize("kind", sorted(MANOEUVRES))
def test_energy_residual_within_one_percent(kind, method):
    case = load_case({"vehicle": "defender110", "soil": "loam", "layout": "O-VC-O",
                      "manoeuvre": MANOEUVRES[kind], "solver": {"method": method, "output_step_s": 0.005}})
    res = run_case(case)
    e = res.meta["energy_J"]
    assert set(TERMS) <= set(e)
    assert abs(e["engine_work_J"]) > 1e3
    assert abs(res.meta["energy_residual_pct"]) < 1.0
    assert res.meta["energy_residual_pct"] == pytest.approx(100.0 * e["residual_J"] / e["turnover_J"])


def test_audit_of_hand_made_channels():
    # 2 s at a constant 10 kW from the engine: 4 kW lost in the driveline, 1 kW clutch heat,
    # 2 kW into the soil of which 1.5 kW rolling resistance (power on the chassis 0), 3 kW
    # stored in the chassis (6 kJ): balanced, residual 0; a 1 kW leak gives 2 kJ
    t = np.linspace(0.0, 2.0, 21)
    one = np.ones_like(t)
    ch = pd.DataFrame({"time_s": t, "engine_power_W": 10e3 * one, "driveline_loss_power_W": 5e3 * one,
                       "clutch_slip_power_W": 1e3 * one, "soil_power_W": 2e3 * one, "contact_power_W": 0 * one,
                       "rolling_resistance_power_W": 1.5e3 * one, "chassis_energy_J": 3e3 * t,
                       "driveline_energy_J": 0 * one})
    a = energy_audit(ch)
    assert a["terms"]["driveline_loss_J"] == pytest.approx(8e3)
    assert a["terms"]["tyre_slip_loss_J"] == pytest.approx(1e3)
    assert a["residual_J"] == pytest.approx(0.0, abs=1e-9)
    ch["engine_power_W"] = 11e3
    a = energy_audit(ch)
    assert a["residual_J"] == pytest.approx(2e3)
    assert a["turnover_J"] == pytest.approx(0.5 * (22e3 + 8e3 + 2e3 + 1e3 + 3e3 + 6e3))


def test_rows_between_records_leave_out_only_the_audit():
    # the fixed-step loop fills the energy-audit powers only in the rows it records; recording
    # every step or every tenth step gives the same trajectory and the same recorded rows
    rows = {}
    for out in (0.001, 0.01):
        case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-VC-O",
                          "manoeuvre": {"type": "acceleration", "duration_s": 0.6},
                          "solver": {"method": "rk4", "step_s": 0.001, "output_step_s": out}})
        rows[out] = run_case(case).channels.set_index("time_s")
    fine, coarse = rows[0.001], rows[0.01]
    assert len(coarse) == 61 and np.isfinite(coarse.to_numpy()).all()
    common = fine.reindex(coarse.index, method="nearest", tolerance=1e-9)
    pd.testing.assert_frame_equal(common, coarse, check_exact=True)


def test_a_run_shorter_than_a_step_still_gives_its_first_row():
    # the fixed-step loop applies the mode switches of the start itself, also for no step
    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-O-O",
                      "manoeuvre": {"type": "acceleration", "duration_s": 0.0004},
                      "solver": {"method": "rk4", "step_s": 0.001}})
    res = run_case(case)
    assert len(res.channels) == 1 and np.isfinite(res.channels.to_numpy()).all()
