"""The fixed-step integrator's low-speed sub-steps are sized from each slow wheel's spin
stiffness, computed at the start of the step (awdcli.sim.fixed_step module docstring).

A free-rolling wheel at crawl speed is the stiffest part of the model: its spin eigenvalue is
``-S / J`` with ``S = d(M_drive)/d omega`` the slope of the soil's resisting torque.  These
tests check that the right-hand side's forward difference gives that slope (the diagonal of
the full Jacobian, and the most negative eigenvalue of the whole model), that a step takes the
number of sub-steps that keeps ``|lambda h|`` of every sub-step below ``LAMBDA_H`` (fewer than
the stiffness bound's count on loam, more on a soil stiffer than the bound), and that the run
stays stable and follows LSODA.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from awdcli.config import load_case
from awdcli.manoeuvres.plan import plan_manoeuvre
from awdcli.manoeuvres.simulate import run_case
from awdcli.sim.fixed_step import LAMBDA_H, SPIN_SAFETY, rk4_chunk, spin_substeps, spin_threshold, substeps
from awdcli.sim.integrate import MAX_LOG, N_LOG_COLS
from awdcli.sim.model import DD_SPIN_EST, DD_SPIN_H, DD_SPIN_STIFF, IX_DT, rhs_eval
from awdcli.sim.run import prepare

DT = 1e-3


def _crawl(layout="FWD", speed_kmh=3.0, soil="loam"):
    """Model and equilibrium state coasting at ``speed_kmh`` (throttle 0): every wheel turns
    slowly, the undriven ones roll freely."""
    case = load_case({
        "vehicle": "defender110", "soil": soil, "layout": layout,
        "manoeuvre": {"type": "custom", "duration_s": 1.0, "initial_speed_kmh": speed_kmh,
                      "throttle": {"time_s": [0, 1], "value": [0.0, 0.0]}},
        "solver": {"method": "rk4", "output_step_s": 0.01},
    })
    stage = plan_manoeuvre(case.manoeuvre, case.vehicle)[0]
    return prepare(case, stage)


def _stiffness(model, x, dd):
    d = dd.copy()
    d[DD_SPIN_EST] = spin_threshold(DT)
    d[DD_SPIN_H] = DT
    rhs_eval(0.0, x, d, model.P, model.n_ch)
    return d, np.array([d[DD_SPIN_STIFF + i] for i in range(4)])


def _jacobian(model, x, dd):
    f0 = rhs_eval(0.0, x, dd, model.P, model.n_ch)[0]
    n = x.shape[0]
    J = np.zeros((n, n))
    for j in range(n):
        h = 1e-6 * max(1.0, abs(x[j]))
        xp = x.copy()
        xp[j] += h
        J[:, j] = (rhs_eval(0.0, xp, dd, model.P, model.n_ch)[0] - f0) / h
    return J


def _inertias(model):
    P = model.P
    return np.array([(P.tyre_f if i < 2 else P.tyre_r).inertia for i in range(4)])


def test_spin_stiffness_is_the_slope_of_the_wheels_own_spin_equation():
    model, x, dd = _crawl("FWD")
    P = model.P
    d, S = _stiffness(model, x, dd)
    assert substeps(x, P, DT) > 1  # the crawl is below the sub-stepping speed
    assert np.all(S > 0.0)
    J = _jacobian(model, x, dd)
    Jw = _inertias(model)
    for i in (2, 3):  # the free-rolling rear wheels: spin equation J dw/dt = -M_drive(w) + ...
        k = IX_DT + P.wheel_state[i]
        assert -J[k, k] == pytest.approx(S[i] / Jw[i], rel=0.01)
    # the stiffest mode of the whole model is a wheel's spin, within a few per cent of the
    # largest S/J (coupling through the chassis); SPIN_SAFETY covers the difference
    lam = np.linalg.eigvals(J)
    stiffest = -lam.real.min()
    est = (S / Jw).max()
    assert est * SPIN_SAFETY >= stiffest
    assert est == pytest.approx(stiffest, rel=0.03)


def test_no_stiffness_is_computed_above_the_sub_stepping_speed():
    model, x, dd = _crawl("FWD", speed_kmh=30.0, soil="clay")
    assert substeps(x, model.P, DT) == 1
    d, S = _stiffness(model, x, dd)
    assert np.all(S == 0.0)


@pytest.mark.parametrize("speed_kmh", [1.0, 3.0, 6.0])
def test_a_step_takes_the_sub_steps_its_stiffest_wheel_needs(speed_kmh):
    model, x, dd = _crawl("FWD", speed_kmh=speed_kmh)
    P = model.P
    n_bound = substeps(x, P, DT)
    d, S = _stiffness(model, x, dd)
    lam = SPIN_SAFETY * (S / _inertias(model)).max()
    expected = max(1, math.ceil(DT * lam / LAMBDA_H))
    assert spin_substeps(d, P, DT) == expected
    assert DT / expected * lam <= LAMBDA_H * (1 + 1e-12)  # every sub-step is within the limit
    assert DT / (expected - 1 or 1) * lam > LAMBDA_H or expected == 1  # and no more are taken
    assert expected < n_bound  # loam's free-rolling slope is below the bound
    # one compiled step takes them: the row at its start, then four evaluations per sub-step
    xs, dds = x.copy(), dd.copy()
    T_rec = np.zeros(4)
    CH = np.zeros((4, model.n_ch))
    log = np.zeros((MAX_LOG, N_LOG_COLS))
    status, done, n_rec, n_log, bad, n_rhs = rk4_chunk(0.0, 0, DT, 1, xs, dds, P, 1, T_rec, CH, 0, log, 0, True)
    assert (status, done) == (0, 1)
    assert n_rhs == 1 + 4 * expected
    assert dds[DD_SPIN_EST] == 0.0  # the chunk leaves the request off


def test_a_soil_stiffer_than_the_bound_gets_more_sub_steps_than_the_bound():
    """The hard ground of tests/test_gradeability.py (shear modulus 1 mm): at 3 km/h the
    free-rolling wheels' spin eigenvalue is far above the bound's, and the step takes what
    the stiffness needs (the bound's 3 sub-steps let the wheel jump to a spurious slip)."""
    case = load_case({
        "vehicle": "defender110", "soil": "clay", "layout": "FWD",
        "manoeuvre": {"type": "custom", "duration_s": 1.0, "initial_speed_kmh": 3.0,
                      "throttle": {"time_s": [0, 1], "value": [0.0, 0.0]}},
        "overrides": {"soil.stiffness_N_per_cm3": 7.6e4, "soil.cohesion_N_per_cm2": 0.0,
                      "soil.friction_angle_deg": 35.0, "soil.shear_modulus_cm": 0.1},
        "solver": {"method": "rk4", "output_step_s": 0.01},
    })
    model, x, dd = prepare(case, plan_manoeuvre(case.manoeuvre, case.vehicle)[0])
    n_bound = substeps(x, model.P, DT)
    d, S = _stiffness(model, x, dd)
    n = spin_substeps(d, model.P, DT)
    assert n > 5 * n_bound
    J = _jacobian(model, x, dd)
    assert -np.linalg.eigvals(J).real.min() * DT / n < LAMBDA_H


def test_fwd_crawl_to_full_slip_is_stable_and_follows_lsoda():
    """FWD on loam pulled down to a crawl: the undriven rear wheels roll ever slower (the
    stiffest phase of the uncertainty study's longest cases); RK4 with the stiffness-sized
    sub-steps follows LSODA without force jumps."""
    man = {"type": "drawbar_pull", "settle_time_s": 0.5, "towing_force_rate_N_per_s": 2500.0,
           "inertia_limit": 0.5, "duration_s": 12.0}
    runs = {}
    meta = {}
    for method in ("rk4", "LSODA"):
        case = load_case({"vehicle": "defender110", "soil": "loam", "layout": "FWD", "manoeuvre": man,
                          "solver": {"method": method, "output_step_s": 0.01}})
        res = run_case(case)
        runs[method], meta[method] = res.channels, res.meta
    a, b = runs["rk4"], runs["LSODA"]
    slow = a["vx_mps"].to_numpy() < 1.0
    assert slow.sum() > 20  # the test reaches the slow, stiff phase
    fx = a["Fx_RL_N"].to_numpy()
    assert np.max(np.abs(np.diff(fx[slow]))) < 30.0
    n = min(len(a), len(b))
    assert np.max(np.abs(fx[:n] - b["Fx_RL_N"].to_numpy()[:n])) < 30.0
    assert np.max(np.abs(a["vx_mps"].to_numpy()[:n] - b["vx_mps"].to_numpy()[:n])) < 0.02


def test_the_test_contact_has_no_spin_stiffness():
    """The frictionless test contact puts no soil torque on a wheel: a slow step computes no
    stiffness there (it would difference the tyre model on inputs the contact never set)."""
    from awdcli.sim.build import build_model
    from awdcli.sim.model import CONTACT_FRICTIONLESS

    case = load_case({"vehicle": "defender110", "soil": "clay", "layout": "O-O-O",
                      "manoeuvre": {"type": "custom", "duration_s": 1.0,
                                    "clutch": {"time_s": [0, 1], "value": [0, 0]}}})
    (stage,) = plan_manoeuvre(case.manoeuvre, case.vehicle)
    m = build_model(case, stage, contact=CONTACT_FRICTIONLESS, contact_k_Npm=[2e5] * 4)
    x = m.x0.copy()
    x[12:16] = 0.38 - 0.02  # hubs in the contact
    x[6] = 0.5  # slow: every wheel's bound asks for sub-steps
    d = m.dd0.copy()
    d[DD_SPIN_STIFF:DD_SPIN_STIFF + 4] = 123.0  # a stale value must not survive
    d[DD_SPIN_EST] = spin_threshold(DT)
    d[DD_SPIN_H] = DT
    assert substeps(x, m.P, DT) > 1
    rhs_eval(0.0, x, d, m.P, m.n_ch)
    assert np.all(d[DD_SPIN_STIFF:DD_SPIN_STIFF + 4] == 0.0)
    assert spin_substeps(d, m.P, DT) == 1
