"""Energy audit of a vehicle run: where the engine's work went, and the residual.

The right-hand side writes power channels (:mod:`awdcli.sim.channels`, the drivetrain's own
power and energy channels); integrated over the recorded samples (trapezoidal rule) they
give the terms of the balance of the whole vehicle

``W_engine = L_driveline + Q_clutch + Q_device + Q_brake + L_tyre,slip + L_rolling
+ W_towing + W_aero + Q_damper - W_reaction + dE_chassis + dE_driveline + residual``

* ``W_engine``: net engine work ``(M_e - M_f) w_e`` (friction already taken off);
* ``L_driveline``: shaft damping, gear, transfer and final-drive mesh losses (the
  driveline's dissipation less the clutch and the visco units);
* ``Q_clutch``: clutch slip heat ``M_c (w_e - w_t)`` while slipping; ``Q_device``: heat of
  the visco units ``T dw``; ``Q_brake``: brake heat;
* ``L_tyre``: what the wheels' spin delivers to the soil (``-sum T_soil w``) less the power
  of the tyre forces on the chassis (``F_x v_x + F_y v_y`` at the hubs, ``F_z dz_w`` on the
  unsprung masses, the aligning moments); ``L_rolling = integral of sum R |v_x|`` is its
  rolling-resistance part, ``L_tyre,slip`` the rest (slip, sinkage, tyre deflection);
* ``W_towing``, ``W_aero``: work absorbed by the towing force (at the hitch point) and the
  drag; ``Q_damper``: suspension damper heat;
* ``W_reaction``: work of the axle torque reactions on the pitching body (the wheel spin
  speeds are absolute, so the couple on the housing does work of its own);
* ``dE_chassis``: kinetic, potential (grade included) and spring energy of the chassis
  (:func:`awdcli.vehicle.chassis.chassis_energy`); ``dE_driveline``: kinetic and elastic
  energy of the driveline.

The residual is the integration error plus what no channel carries (the energy lost in the
momentum-conserving projection when a clutch sticks or a gear engages, the trapezoidal error
of the samples).  ``energy_residual_pct`` is the residual in percent of the energy turnover,
half the sum of the magnitudes of all terms (every joule counted once as a source and once
as a sink).  A multi-stage run (steady state) is audited stage by stage and the terms added.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

#: Terms of the balance, in the order of the module docstring (name: sign as a sink).
TERMS = (
    "engine_work_J",
    "driveline_loss_J",
    "clutch_heat_J",
    "device_heat_J",
    "brake_heat_J",
    "tyre_slip_loss_J",
    "rolling_resistance_work_J",
    "towing_work_J",
    "aero_work_J",
    "damper_heat_J",
    "axle_reaction_work_J",
    "chassis_energy_change_J",
    "driveline_energy_change_J",
)


def _integral(t: np.ndarray, p: np.ndarray) -> float:
    if len(t) < 2:
        return 0.0
    return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(t)))


def _stage_terms(ch: pd.DataFrame) -> dict[str, float]:
    t = ch["time_s"].to_numpy(dtype=float)

    def col(name: str) -> np.ndarray:
        return ch[name].to_numpy(dtype=float) if name in ch.columns else np.zeros(len(t))

    device = np.zeros(len(t))
    for c in ch.columns:
        if c.startswith("device_power_") and c.endswith("_W"):
            device = device + col(c)
    clutch = col("clutch_slip_power_W")
    tyre = col("soil_power_W") - col("contact_power_W")
    rr = col("rolling_resistance_power_W")
    out = {
        "engine_work_J": _integral(t, col("engine_power_W")),
        "driveline_loss_J": _integral(t, col("driveline_loss_power_W") - clutch - device),
        "clutch_heat_J": _integral(t, clutch),
        "device_heat_J": _integral(t, device),
        "brake_heat_J": _integral(t, col("brake_power_W")),
        "tyre_slip_loss_J": _integral(t, tyre - rr),
        "rolling_resistance_work_J": _integral(t, rr),
        "towing_work_J": _integral(t, col("towing_power_W")),
        "aero_work_J": _integral(t, col("aero_power_W")),
        "damper_heat_J": _integral(t, col("damper_power_W")),
        "axle_reaction_work_J": -_integral(t, col("axle_reaction_power_W")),
    }
    e = col("chassis_energy_J")
    d = col("driveline_energy_J")
    out["chassis_energy_change_J"] = float(e[-1] - e[0]) if len(t) else 0.0
    out["driveline_energy_change_J"] = float(d[-1] - d[0]) if len(t) else 0.0
    return out


def energy_audit(channels: pd.DataFrame) -> dict:
    """The energy balance of a run from its channel table (module docstring).

    Parameters
    ----------
    channels : DataFrame
        Channel table of a vehicle run (``time_s`` first; ``stage`` for multi-stage runs).

    Returns
    -------
    dict
        ``terms`` (name [J] -> value, :data:`TERMS`), ``residual_J`` [J], ``turnover_J`` [J]
        and ``energy_residual_pct`` [%] (NaN for a run without any energy turnover).
    """
    groups = [g for _, g in channels.groupby("stage")] if "stage" in channels.columns else [channels]
    terms = {k: 0.0 for k in TERMS}
    for g in groups:
        for k, v in _stage_terms(g).items():
            terms[k] += v
    sinks = sum(v for k, v in terms.items() if k != "engine_work_J")
    residual = terms["engine_work_J"] - sinks
    turnover = 0.5 * sum(abs(v) for v in terms.values())
    pct = 100.0 * residual / turnover if turnover > 0 else float("nan")
    return {"terms": terms, "residual_J": residual, "turnover_J": turnover, "energy_residual_pct": pct}


__all__ = ["energy_audit", "TERMS"]
