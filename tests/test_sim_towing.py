"""The towing force at the hitch decelerates the whole vehicle mass (drawbar pull, eq. 6.28).

The chassis equations carry the axles with the body (awdcli.vehicle.chassis), so a towing
force applied as an external load on the body changes the forward acceleration by about
-F / m_gross (2950 kg), not -F / m_sprung (2520 kg).
"""

from __future__ import annotations

import numpy as np
import pytest

from awdcli.config import load_case
from awdcli.manoeuvres.plan import plan_manoeuvre
from awdcli.sim.model import rhs_eval
from awdcli.sim.run import prepare
from awdcli.vehicle.chassis import IX_VEL


def _forward_acceleration(tow_N: float) -> float:
    case = load_case({
        "vehicle": "defender110", "soil": "clay", "layout": "O-O-O",
        "manoeuvre": {"type": "custom", "towing_force_N": {"time_s": [0.0, 1.0], "value": [tow_N, tow_N]},
                      "duration_s": 1.0},
        "solver": {"method": "rk4"},
    })
    (stage,) = plan_manoeuvre(case.manoeuvre, case.vehicle)
    model, x0, dd0 = prepare(case, stage)
    dx, _ch, _ev = rhs_eval(0.0, x0, dd0, model.P, model.n_ch)
    return float(dx[IX_VEL])


def test_towing_force_acts_on_the_gross_mass():
    tow = 2000.0
    du = _forward_acceleration(tow) - _forward_acceleration(0.0)
    assert np.isfinite(du)
    assert du == pytest.approx(-tow / 2950.0, rel=0.03)
    assert abs(du - (-tow / 2519.93)) > 0.05 * tow / 2519.93


def _run_drawbar(layout, manoeuvre, soil="clay", method="rk4"):
    from awdcli.manoeuvres.simulate import run_case

    case = load_case({
        "vehicle": "defender110", "soil": soil, "layout": layout,
        "manoeuvre": {"type": "drawbar_pull", **manoeuvre},
        "solver": {"method": method, "output_step_s": 0.02},
    })
    return case, run_case(case)


@pytest.fixture(scope="module")
def held_at_full_slip():
    # O-L-O on clay: the load grows from 6 kN at 300 N/s (hardly held back by the vehicle's
    # deceleration: inertia_limit 0.5) to full slip, where its capacity is held for 2 s: the
    # load can then hold back far more than the tyres deliver
    man = {"settle_time_s": 1.0, "initial_towing_force_N": 6000.0, "towing_force_rate_N_per_s": 300.0,
           "inertia_limit": 0.5, "duration_s": 60.0, "hold_s": 2.0}
    return _run_drawbar("O-L-O", man)


def test_load_never_drives_the_vehicle_backwards(held_at_full_slip):
    case, res = held_at_full_slip
    ch = res.channels
    kinds = [e["kind"] for e in res.meta["events"]]
    assert "load" in kinds and res.meta["terminated"] == "stop condition reached"
    t_hold = next(e["time_s"] for e in res.meta["events"] if e["kind"] == "load")
    assert ch["time_s"].iloc[-1] == pytest.approx(t_hold + 2.0, abs=0.03)
    cap = ch["load_capacity_N"].to_numpy()
    tow = ch["towing_force_N"].to_numpy()
    vx = ch["vx_mps"].to_numpy()
    assert vx.min() > 0.0  # held back to a crawl, never dragged backwards
    assert (tow >= 0.0).all() and (tow <= cap + 1e-6).all()
    crawl = case.manoeuvre.crawl_speed_mps
    hold = ch["time_s"].to_numpy() > t_hold + 1.0
    # at full slip the capacity exceeds what the tyres pull: the vehicle crawls, and the
    # towing force is what holds it there (the pull of the tyres), not the capacity
    assert (vx[hold] < crawl).all()
    fx = sum(ch[f"Fx_{w}_N"] for w in ("FL", "FR", "RL", "RR")).to_numpy()
    assert tow[hold] == pytest.approx(fx[hold], rel=0.01)
    assert (tow[hold] < 0.97 * cap[hold]).all()


def test_quasi_steady_criterion_holds_at_the_reported_maximum(held_at_full_slip):
    from awdcli.metrics import traction
    from awdcli.metrics.series import smooth
    from awdcli.study.load import context_from_case

    case, res = held_at_full_slip
    ch = res.channels
    ctx = context_from_case(case)
    m = traction.traction_metrics(ch, ctx)
    t = ch["time_s"].to_numpy()
    fd = smooth(traction.drawbar_pull(ch, ctx), t, ctx.smooth_s)
    ma = ctx.mass_kg * smooth(ch["ax_mps2"].to_numpy(), t, ctx.smooth_s)
    k = int(np.argmin(np.abs(fd - m["max_drawbar_pull_N"])))
    assert fd[k] == pytest.approx(m["max_drawbar_pull_N"], rel=1e-9)
    assert abs(ma[k]) < 0.02 * fd[k]
    assert m["inertia_ratio_at_max_drawbar_pull"] == pytest.approx(abs(ma[k]) / fd[k], rel=1e-9)
    # the towing force balances the pull there (the load, not the inertia, holds the vehicle)
    assert ch["towing_force_N"].iloc[k] == pytest.approx(fd[k], rel=0.025)
    # the largest pull of the moving vehicle is not quasi-steady: it is read while the vehicle
    # decelerates towards full slip, and the reported maximum is below it
    moving = ch["vx_mps"].to_numpy() > traction.MIN_SPEED_MPS
    j = int(np.argmax(np.where(moving, fd, -np.inf)))
    assert abs(ma[j]) > 0.02 * fd[j]
    assert m["max_drawbar_pull_N"] < fd[j]


@pytest.mark.parametrize("method", ["rk4", "LSODA"])
def test_drawbar_pull_ends_at_the_crawl_when_one_axle_keeps_rolling(method):
    # O-VC-O with the softest fluid: the rear axle reaches full slip while the weakly coupled
    # front axle still rolls, so the mean driven slip stays below stop_slip; full slip is
    # reached when the load has pulled the vehicle down to its crawl, never backwards
    case, res = _run_drawbar({"code": "O-VC-O", "centre": {"type": "vc", "fluid": "D"}},
                             {"settle_time_s": 0.5, "towing_force_rate_N_per_s": 4000.0, "inertia_limit": 0.5,
                              "duration_s": 20.0},
                             method=method)
    ch = res.channels
    assert res.meta["terminated"] == "stop condition reached"
    assert ch["time_s"].iloc[-1] < 19.0
    assert ch["vx_mps"].min() > 0.0
    assert ch["vx_mps"].iloc[-1] < 2.0 * case.manoeuvre.crawl_speed_mps
    rear = 0.5 * (ch["slip_RL"] + ch["slip_RR"]).iloc[-1]
    front = 0.5 * (ch["slip_FL"] + ch["slip_FR"]).iloc[-1]
    assert rear > 0.9 > front


@pytest.mark.slow
def test_held_load_with_the_viscous_coupling_in_contact_recovers_traction():
    # thesis 6.3.3.1 (lines ~7509-7537): O-VC-O on clay pulled to full slip, the load then held
    # at 90 % of the pull at full slip.  With eq. 5.58 alone (docs/visco.md, "Edge contact and
    # hump onset") the coupling's plates reach their stop during the ramp (edge contact, the
    # Coulomb torque couples the axles) before full slip; during the hold the core heats but
    # the coupling's own torque lowers the slip before the voids fill (no void-filling hump
    # within 30 s), and the vehicle pulls the held load again at speed with both axles at a
    # moderate slip ("a better chance to recover traction").
    from awdcli.metrics import devices
    from awdcli.metrics.context import MetricContext

    case, res = _run_drawbar("O-VC-O", {"settle_time_s": 1.0, "towing_force_rate_N_per_s": 1000.0,
                                        "inertia_limit": 0.5, "hold_s": 30.0, "hold_fraction": 0.9})
    ch = res.channels
    t = ch["time_s"].to_numpy()
    t_hold = next(e["time_s"] for e in res.meta["events"] if e["kind"] == "load")
    m = devices.device_metrics(ch, MetricContext())
    assert m["edge_contact_time_centre_s"] < t_hold
    core = ch["device_core_temp_centre_C"].to_numpy()
    voids = ch["device_free_void_fraction_centre"].to_numpy()
    # the core heats during the hold, the voids shrink but do not fill
    assert core[t > t_hold].max() > core[np.searchsorted(t, t_hold)] + 50.0
    assert np.isnan(m["hump_onset_time_centre_s"]) and voids.min() > 0.0
    tow = ch["towing_force_N"].to_numpy()
    vx = ch["vx_mps"].to_numpy()
    front = 0.5 * (ch["slip_FL"] + ch["slip_FR"]).to_numpy()
    rear = 0.5 * (ch["slip_RL"] + ch["slip_RR"]).to_numpy()
    k = int(np.searchsorted(t, t_hold))  # the sample where the load is held
    after = t > t_hold + 10.0
    assert after.sum() > 50
    # at the end of the ramp: both axles at full slip, the vehicle held back to the crawl
    assert rear[k] > 0.9 and front[k] > 0.9 and vx[k] < 0.3
    # after: the same held load pulled at speed with both axles below 0.5 slip
    held = tow[after].mean()
    assert np.ptp(tow[after]) < 1e-6 * held
    assert vx[after].mean() > 2.0 and vx[after].min() > 1.5
    assert rear[after].mean() < 0.5 and front[after].mean() < 0.5
