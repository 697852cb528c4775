"""Single-wheel test rig in steady state: sweeps over slip and slip angle (load-driven).

Used by ``awdcli tyre sweep``.  Pure computation: returns a pandas table.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from awdcli.terra import columns as C
from awdcli.terra.evaluate import evaluate_load, operating_point
from awdcli.terra.params import SoilParams, TerraOptions, TyreParams, soil_modulus
from awdcli.terra.rigid import bekker_compaction_resistance, bekker_rigid_sinkage

MODE_NAMES = {C.MODE_AIR: "air", C.MODE_RIGID: "rigid", C.MODE_ELASTIC: "elastic"}

#: leading columns of the sweep table, then the remaining outputs of the kernel
SWEEP_COLUMNS = ("slip", "slip_angle_deg", "load_N", "sinkage_m", "Fx_N", "Fy_N", "Mz_Nm",
                 "drive_torque_Nm", "rolling_resistance_N", "mode")


def slip_grid(start: float, stop: float, step: float) -> np.ndarray:
    """Slip values [-] ``start, start + step, ... <= stop`` (stop included when on the grid)."""
    if not (step > 0.0):
        raise ValueError(f"step must be > 0, got {step}")
    if stop < start:
        raise ValueError(f"stop {stop} is below start {start}")
    if start < -1.0 or stop > 1.0:
        raise ValueError(f"slip must lie in [-1, 1], got {start}..{stop}")
    count = int(math.floor((stop - start) / step + 1e-9)) + 1
    return np.round(start + step * np.arange(count), 12)


def tyre_sweep(soil: SoilParams, tyre: TyreParams, opts: TerraOptions, load_n: float,
               slips, slip_angles_deg, passes: int = 1, speed_mps: float = 3.0) -> pd.DataFrame:
    """Steady-state forces of one wheel over a slip x slip-angle grid.

    Parameters
    ----------
    soil, tyre, opts : parameter sets
    load_n : vertical load [N]
    slips : longitudinal slips [-] in [-1, 1]
    slip_angles_deg : slip angles [deg]
    passes : 1 (virgin soil) or 2 (the wheel runs in the rut of an identical wheel ahead,
        at the same operating point)
    speed_mps : reference speed [m/s]: tread speed of driven, hub speed of braked wheels

    Returns
    -------
    table with :data:`SWEEP_COLUMNS` first, then ``pass`` and the other kernel outputs.
    """
    if passes not in (1, 2):
        raise ValueError(f"passes must be 1 or 2, got {passes}")
    rows = []
    for alpha in slip_angles_deg:
        for i in slips:
            vx, vy, om = operating_point(float(i), math.radians(float(alpha)), speed_mps,
                                         tyre.rolling_radius)
            out = evaluate_load(load_n, vx, vy, om, soil, tyre, opts)
            if passes == 2:
                out = evaluate_load(load_n, vx, vy, om, soil, tyre, opts, out[C.RUT_DEPTH_OUT],
                                    out[C.RUT_PRESSURE_OUT], out[C.RUT_PASSES_OUT])
            rows.append((float(i), float(alpha), out))
    data = {
        "slip": [r[0] for r in rows],
        "slip_angle_deg": [r[1] for r in rows],
        "load_N": [float(load_n)] * len(rows),
    }
    outs = np.array([r[2] for r in rows]).reshape(len(rows), C.N_OUT)
    data["sinkage_m"] = outs[:, C.SINKAGE]
    data["Fx_N"] = outs[:, C.FX]
    data["Fy_N"] = outs[:, C.FY]
    data["Mz_Nm"] = outs[:, C.MZ]
    data["drive_torque_Nm"] = outs[:, C.DRIVE_TORQUE]
    data["rolling_resistance_N"] = outs[:, C.RR_TOTAL]
    data["mode"] = [MODE_NAMES[int(m)] for m in outs[:, C.MODE]]
    data["pass"] = [passes] * len(rows)
    for col, name in enumerate(C.NAMES):
        if name in data or col in (C.SLIP, C.MODE, C.RR_TOTAL, C.SINKAGE):
            continue
        data[name] = outs[:, col]
    data["slip_angle_rad"] = np.radians(data["slip_angle_deg"])
    z312, fr314 = bekker_closed_forms(soil, tyre, load_n)
    data["sinkage_eq312_m"] = [z312] * len(rows)
    data["compaction_resistance_eq314_N"] = [fr314] * len(rows)
    return pd.DataFrame(data)


def bekker_closed_forms(soil: SoilParams, tyre: TyreParams, load_n: float) -> tuple[float, float]:
    """Bekker's rigid-wheel closed forms for reference: sinkage [m] (eq. 3.12) of the
    undeflected tyre under ``load_n`` [N] on virgin soil, and the compaction resistance [N]
    (eq. 3.14) at that sinkage; with the soil's modulus k = kc/b + kphi (or Reece's)."""
    k = soil_modulus(soil, tyre.width)
    # kc = 0, kphi = k: the closed forms take k = kc/b + kphi
    z = float(bekker_rigid_sinkage(load_n, 2.0 * tyre.radius, tyre.width, 0.0, k, soil.n))
    return z, float(bekker_compaction_resistance(z, tyre.width, 0.0, k, soil.n))
