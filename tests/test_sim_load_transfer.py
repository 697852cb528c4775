"""Longitudinal load transfer: the axle loads follow the quasi-static pitch balance.

With the drive-shaft and brake torques reacted on the body (``suspension.axle_torque_reaction``)
the tyre force's pitch moment is that of a force at the ground, so in a quasi-steady state

``dFz_rear L = m a h_cg + F_tow h_hitch + m g sin(grade) h_cg + m_s g dx + sum_i (T_i - F_x,i z_w,i)``

(``dFz_rear`` the rear-axle load less its static share ``m g cos(grade) a_f / L``, heights
above the road plane).  Besides the textbook terms, ``dx`` is the shift of the sprung C.G.
relative to the axles from the pitch attitude (``z_a sin(pitch)``, ``z_a`` the height of
the hub attachment points relative to the C.G., negative) and the last sum is the
moment of each soil reaction about its contact patch (the offset of the vertical resultant
that rolling resistance on soil implies; it vanishes for a free-rolling wheel on rigid
ground).  The ground is a stiff, cohesionless clay (little sinkage and rolling resistance).
Without the reaction couples (today's thesis loads) the rear gains about 55-66 % of it.
"""

from __future__ import annotations

import numpy as np
import pytest

from awdcli.config import load_case
from awdcli.manoeuvres.simulate import run_case

HARD = {"soil.stiffness_N_per_cm3": 7.6e4}
WHEELS = ("FL", "FR", "RL", "RR")


def _run(method: str, *, tow_N: float = 0.0, throttle: float = 1.0, brake: float = 0.0,
         grade_pct: float = 0.0, v0_kmh: float = 8.0, duration_s: float = 2.0):
    man = {"type": "custom", "duration_s": duration_s, "initial_speed_kmh": v0_kmh,
           "gear": {"time_s": [0, 1], "value": [1, 1]},
           "throttle": {"time_s": [0, 0.2], "value": [0, throttle]},
           "brake": {"time_s": [0, 1], "value": [brake, brake]},
           "towing_force_N": {"time_s": [0, 0.2], "value": [0, tow_N]},
           "road": {"grade_pct": grade_pct}}
    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-O-O", "manoeuvre": man,
                      "solver": {"method": method, "output_step_s": 0.01}, "overrides": HARD})
    return case, run_case(case).channels


def _closed_form(case, ch, tow_N: float, grade_pct: float, window_s: float = 0.6):
    """Measured and closed-form rear-axle load change [N], and the front share [-]."""
    v = case.vehicle
    w = ch.time_s > ch.time_s.iloc[-1] - window_s
    g = 9.80665
    ms = float(v.mass.sprung_mass_kg)
    mu_f = float(v.mass.unsprung_mass_front_kg)
    mu_r = float(v.mass.unsprung_mass_rear_kg)
    m = ms + mu_f + mu_r
    L = float(v.dimensions.wheelbase_m)
    a_s = float(v.sprung_cg_to_front_axle_m)
    b_s = L - a_s
    hs0 = float(v.inertia.cg_height_m)
    # body points relative to the sprung C.G. (body axes): the unsprung masses act at the
    # hub attachment points at the design hub heights
    z_f = float(v.suspension.front.unsprung_cg_height_m) - hs0
    z_r = float(v.suspension.rear.unsprung_cg_height_m) - hs0
    x_h = -(b_s + float(v.dimensions.hitch_behind_rear_axle_m))
    z_h = float(v.dimensions.hitch_height_m) - hs0
    th = float(ch.pitch_rad[w].mean())
    zc = float(ch.z_m[w].mean())

    def height(x, z):
        return zc - x * np.sin(th) + z * np.cos(th)

    h_cg = (ms * zc + mu_f * height(a_s, z_f) + mu_r * height(-b_s, z_r)) / m
    h_hitch = height(x_h, z_h)
    dx = 0.5 * (z_f + z_r) * np.sin(th)  # axles move forward under the C.G. when nose-up
    ax = float(ch.ax_mps2[w].mean())
    grade = np.arctan(grade_pct / 100.0)
    couple = sum(float((ch[f"axle_torque_{k}_Nm"] - ch[f"Fx_{k}_N"] * ch[f"hub_height_{k}_m"])[w].mean())
                 for k in WHEELS)
    pred = (m * ax * h_cg + tow_N * h_hitch + m * g * np.sin(grade) * h_cg + ms * g * dx + couple) / L
    rear = float((ch.Fz_RL_N + ch.Fz_RR_N)[w].mean())
    front = float((ch.Fz_FL_N + ch.Fz_FR_N)[w].mean())
    a_f = (ms * a_s + mu_r * L) / m  # gross C.G. behind the front axle
    static_rear = m * g * np.cos(grade) * a_f / L
    return rear - static_rear, pred, front / (front + rear), 1.0 - a_f / L


@pytest.mark.parametrize("method", ["rk4", "LSODA"])
def test_rear_load_gain_in_a_quasi_steady_acceleration(method):
    case, ch = _run(method)
    measured, pred, _share, _static = _closed_form(case, ch, 0.0, 0.0)
    m_a_h = 2950.0 * float(ch.ax_mps2.iloc[-60:].mean()) * 0.87 / 2.794
    assert m_a_h > 1500.0  # a real acceleration (about 2.3 m/s^2)
    assert measured == pytest.approx(pred, rel=0.03)


@pytest.mark.parametrize("method", ["rk4", "LSODA"])
def test_rear_load_gain_and_front_share_under_a_steady_drawbar_pull(method):
    tow = 5000.0
    case, ch = _run(method, tow_N=tow)
    measured, pred, share, static_share = _closed_form(case, ch, tow, 0.0)
    assert measured == pytest.approx(pred, rel=0.03)
    # the towing force at the low hitch unloads the front axle (the rear gains F h_hitch / L)
    assert share < static_share - 0.5 * tow * 0.3 / 2.794 / (2950.0 * 9.80665)
    assert share == pytest.approx(static_share - pred / (2950.0 * 9.80665), abs=0.003)


@pytest.mark.parametrize("method", ["rk4", "LSODA"])
def test_rear_load_gain_braked_at_rest_on_a_grade(method):
    grade = 20.0
    case, ch = _run(method, throttle=0.0, brake=1.0, grade_pct=grade, v0_kmh=0.0, duration_s=1.5)
    # held by the brakes (the tyres creep a little: the soil's shear needs slip)
    assert abs(ch.vx_mps.iloc[-1]) < 0.1
    assert abs(ch.ax_mps2.iloc[-30:].mean()) < 0.1
    measured, pred, _share, _static = _closed_form(case, ch, 0.0, grade)
    assert measured > 1500.0  # m g sin(grade) h / L is about 1.8 kN
    assert measured == pytest.approx(pred, rel=0.03)


def test_thesis_loads_without_reaction_couples_remain_an_option():
    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-O-O",
                      "manoeuvre": {"type": "custom", "duration_s": 1.0, "initial_speed_kmh": 8.0,
                                    "gear": {"time_s": [0, 1], "value": [1, 1]},
                                    "throttle": {"time_s": [0, 0.2], "value": [0, 1.0]}},
                      "solver": {"method": "rk4"},
                      "overrides": {**HARD, "vehicle.suspension.axle_torque_reaction": False}})
    ch = run_case(case).channels
    measured, pred, _s, _st = _closed_form(case, ch, 0.0, 0.0, window_s=0.3)
    assert measured < 0.8 * pred  # the couple is missing: the rear gains too little


def test_hitch_is_in_the_vehicle_file_and_shown():
    from typer.testing import CliRunner

    from awdcli.cli.app import app

    r = CliRunner().invoke(app, ["show", "vehicle", "defender110"])
    assert r.exit_code == 0, r.output
    assert "hitch_height_m: 0.376" in r.stdout
    assert "hitch_behind_rear_axle_m: 0.9" in r.stdout
    assert "axle_torque_reaction: true" in r.stdout
    # the hitch point the model uses follows the file
    from awdcli.manoeuvres.plan import plan_manoeuvre
    from awdcli.sim.build import build_model

    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-O-O",
                      "manoeuvre": {"type": "custom", "duration_s": 1.0},
                      "overrides": {"vehicle.dimensions.hitch_height_m": 0.6,
                                    "vehicle.dimensions.hitch_behind_rear_axle_m": 0.5}})
    (stage,) = plan_manoeuvre(case.manoeuvre, case.vehicle)
    hitch = build_model(case, stage).P.hitch
    v = case.vehicle
    assert hitch[0] == pytest.approx(-(v.dimensions.wheelbase_m - v.sprung_cg_to_front_axle_m + 0.5))
    assert hitch[2] == pytest.approx(0.6 - v.inertia.cg_height_m)
