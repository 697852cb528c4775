"""With a frictionless elastic contact (no dampers, no drag) the assembled vehicle conserves energy.

The tyre model is replaced by ``F_z = k max(h, 0)`` (no horizontal force, no torque, no soil
damping), dampers and aerodynamic drag are switched off; the body starts raised, rolling,
pitching, yawing and sliding forwards.  Energy: kinetic (body with the full inertia tensor,
unsprung vertical), gravity, suspension springs (:func:`awdcli.vehicle.chassis.mechanical_energy`)
plus the contact springs ``k h^2 / 2``.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from awdcli.config import load_case
from awdcli.manoeuvres.plan import plan_manoeuvre
from awdcli.sim.build import build_model
from awdcli.sim.fixed_step import N_LOG_COLS, rk4_chunk
from awdcli.sim.integrate import VehicleSystem
from awdcli.sim.model import CONTACT_FRICTIONLESS
from awdcli.vehicle.chassis import mechanical_energy
from awdcli.vehicle.params import from_config as vehicle_from_config

K_CONTACT = 250e3


@pytest.fixture(scope="module")
def model():
    case = load_case({
        "vehicle": "defender110", "soil": "clay", "layout": "O-O-O",
        "manoeuvre": {"type": "custom", "duration_s": 2.0, "clutch": {"time_s": [0, 1], "value": [0, 0]}},
    })
    veh = vehicle_from_config(case.vehicle)
    veh = veh._replace(damper_front_F_N=np.zeros_like(veh.damper_front_F_N),
                       damper_rear_F_N=np.zeros_like(veh.damper_rear_F_N), drag_coefficient=0.0)
    (stage,) = plan_manoeuvre(case.manoeuvre, case.vehicle)
    m = build_model(case, stage, contact=CONTACT_FRICTIONLESS, contact_k_Npm=[K_CONTACT] * 4, vehicle_params=veh)
    x = m.x0.copy()
    x[12:16] = np.array([0.38, 0.38, 0.38, 0.38]) - 0.02  # hubs 2 cm into the contact
    x[2] += 0.01
    x[6] = 5.0  # sliding forwards
    x[9], x[10], x[11] = 0.3, -0.2, 0.4  # roll, pitch and yaw rates
    return m, x


def energy(m, x):
    pen = np.maximum(np.array([m.P.tyre_f.radius] * 2 + [m.P.tyre_r.radius] * 2) - x[12:16], 0.0)
    return mechanical_energy(x[:20], m.P.veh) + 0.5 * K_CONTACT * float(np.sum(pen**2))


def test_energy_conserved_by_the_assembled_rhs(model):
    m, x0 = model
    sysm = VehicleSystem(m, m.dd0, [])
    sol = solve_ivp(sysm.fun, (0.0, 2.0), x0, method="DOP853", rtol=1e-10, atol=1e-10, dense_output=True)
    assert sol.success
    e = np.array([energy(m, sol.sol(t)) for t in np.linspace(0, 2, 81)])
    swing = np.ptp([0.5 * m.P.veh.sprung_mass_kg * sol.sol(t)[8] ** 2 for t in np.linspace(0, 2, 81)])
    assert swing > 10.0  # the body really bounces (energy moves between forms)
    assert np.max(np.abs(e - e[0])) < 1e-6 * abs(e[0]) + 1e-3


def test_energy_conserved_by_the_fixed_step_integrator(model):
    m, x0 = model
    x = x0.copy()
    dd = m.dd0.copy()
    T = np.zeros(10)
    CH = np.zeros((10, m.n_ch))
    log = np.zeros((100, N_LOG_COLS))
    e0 = energy(m, x)
    errs = []
    for i in range(20):
        rk4_chunk(0.0, i * 100, 1e-3, 100, x, dd, m.P, 10**9, T, CH, 10, log, 0, False)
        errs.append(energy(m, x) - e0)
    # RK4 at 1 ms: no drift beyond its truncation error over 2 s
    assert np.max(np.abs(errs)) < 1e-4 * abs(e0)
