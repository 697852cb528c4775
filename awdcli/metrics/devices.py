"""Device criteria: maximum device torque, temperatures and pressure, hump onset, wind-up.

Device channels are named ``device_torque_{name}_Nm``, ``device_core_temp_{name}_C``,
``device_housing_temp_{name}_C``, ``device_pressure_{name}_Pa``, ``device_mode_{name}`` and
``device_free_void_fraction_{name}``; shaft torques ``shaft_torque_{name}_Nm`` (propeller
shafts ``front_prop`` and ``rear_prop``).

Edge contact and hump onset are the two events of :mod:`awdcli.visco.onset`: the first time
the plates touch (hump mode), and the first time they are in contact with the voids filled by
the fluid's expansion (the thesis's sudden torque rise, lines 6616-6626).

Torque locked into the driveline (thesis 6.3.1, locked centre differential), from the two
propeller shaft torques ``T_front`` and ``T_rear`` [N m] and the wheels' powers:

* bias torque ``T_bias = (T_rear - T_front) / 2`` [N m], with its sign (positive: the rear
  shaft carries more).  A locked centre with ``T_front = 50`` and ``T_rear = 298`` N m has
  ``T_bias = 124`` N m: an open (free) centre differential would split the sum 348 N m as
  174/174, so 124 N m are held in the shafts by the lock, whether or not either shaft torque
  changes sign.  ``bias_torque_Nm`` is the sample of largest ``|T_bias|``, with its sign.
* circulating power [W]: power that flows back into the driveline through one axle and out
  through the other.  With the axle powers ``P_axle = sum M_i w_i`` over the axle's wheels
  (drive torque times wheel speed), it is ``min(|P_front|, |P_rear|)`` when they have
  opposite signs, else 0.  ``max_circulating_power_W`` is its maximum over the run.
* opposite-sign wind-up torque [N m]: when the two shaft torques have opposite signs, one
  axle drives the driveline backwards and ``min(|T_front|, |T_rear|)`` circulates; when they
  have the same sign none does.  ``wind_up_torque_Nm`` is its maximum over the run, and
  ``torque_reversal_steer_deg`` the smallest mean road-wheel steer angle (magnitude) at which
  the shaft torques first have opposite signs in a turn (steer above 0.5 deg; a tight turn
  with a locked centre; NaN in a straight line, when they never do or without a steer
  channel).
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd

from awdcli.metrics.context import MetricContext
from awdcli.metrics.series import FRONT, REAR, col, has, time
from awdcli.visco.onset import edge_contact_index, hump_onset_index

#: Smallest mean steer angle of a turn for the torque reversal [deg].
MIN_TURN_STEER_DEG = 0.5

_DEVICE = re.compile(r"^device_torque_(?P<name>.+)_Nm$")


def device_names(ch: pd.DataFrame) -> list[str]:
    """Names of the devices that have a torque channel, in column order."""
    return [m.group("name") for c in ch.columns if (m := _DEVICE.match(str(c)))]


def hump_mode_value() -> float:
    """The ``device_mode`` channel value of self-torque amplification (hump) mode."""
    from awdcli.visco.unit import MODE_HUMP  # the visco unit's mode encoding

    return float(MODE_HUMP)


def _shaft_torques(ch: pd.DataFrame, front: str, rear: str) -> tuple[np.ndarray, np.ndarray]:
    return col(ch, f"shaft_torque_{front}_Nm"), col(ch, f"shaft_torque_{rear}_Nm")


def wind_up_torque(ch: pd.DataFrame, front: str = "front_prop", rear: str = "rear_prop") -> np.ndarray:
    """Opposite-sign wind-up torque [N m] between two shafts at every sample (module docstring)."""
    tf, tr = _shaft_torques(ch, front, rear)
    opposite = np.sign(tf) * np.sign(tr) < 0
    return np.where(opposite, np.minimum(np.abs(tf), np.abs(tr)), 0.0)


def bias_torque(ch: pd.DataFrame, front: str = "front_prop", rear: str = "rear_prop") -> np.ndarray:
    """Bias torque ``(T_rear - T_front) / 2`` [N m] at every sample, with its sign."""
    tf, tr = _shaft_torques(ch, front, rear)
    return 0.5 * (tr - tf)


def axle_power(ch: pd.DataFrame, axle: str) -> np.ndarray:
    """Power the driveline delivers to the wheels of ``axle`` ('front'/'rear') [W], ``sum M_i w_i``."""
    wheels = FRONT if axle == "front" else REAR
    return sum(col(ch, f"drive_torque_{w}_Nm") * col(ch, f"omega_{w}_radps") for w in wheels)


def circulating_power(ch: pd.DataFrame) -> np.ndarray:
    """Power circulating through the axles [W]: ``min(|P_front|, |P_rear|)`` when of opposite sign."""
    pf, pr = axle_power(ch, "front"), axle_power(ch, "rear")
    return np.where(np.sign(pf) * np.sign(pr) < 0, np.minimum(np.abs(pf), np.abs(pr)), 0.0)


def torque_reversal_steer(ch: pd.DataFrame) -> float:
    """``|steer|`` [deg] where the propeller shaft torques first have opposite signs in a turn
    (steer beyond ``MIN_TURN_STEER_DEG``); NaN in a straight line or without a reversal."""
    if not has(ch, "steer_deg"):
        return float("nan")
    steer = np.abs(col(ch, "steer_deg"))
    hits = np.flatnonzero((wind_up_torque(ch) > 0.0) & (steer > MIN_TURN_STEER_DEG))
    if hits.size == 0:
        return float("nan")
    return float(steer[hits[0]])


def device_metrics(ch: pd.DataFrame, ctx: MetricContext) -> dict[str, float]:
    """Per device ``{name}``: ``max_device_torque_{name}_Nm`` (largest magnitude),
    ``max_device_core_temp_{name}_C``, ``max_device_housing_temp_{name}_C``,
    ``max_device_pressure_{name}_Pa``, ``edge_contact_time_{name}_s`` (first time the mode
    channel shows the plates in contact), ``hump_onset_time_{name}_s`` (first time in contact
    with ``device_free_void_fraction_{name}`` <= 0, the voids filled) (NaN for an event that
    does not occur); and, when the propeller shaft torques
    exist, ``bias_torque_Nm``, ``max_circulating_power_W`` (with the wheel channels),
    ``wind_up_torque_Nm`` and ``torque_reversal_steer_deg`` (module docstring).
    """
    t = time(ch)
    out: dict[str, float] = {}
    for name in device_names(ch):
        out[f"max_device_torque_{name}_Nm"] = float(np.max(np.abs(col(ch, f"device_torque_{name}_Nm"))))
        for kind, unit in (("core_temp", "C"), ("housing_temp", "C"), ("pressure", "Pa")):
            c = f"device_{kind}_{name}_{unit}"
            if has(ch, c):
                out[f"max_device_{kind}_{name}_{unit}"] = float(np.max(col(ch, c)))
        mode_c = f"device_mode_{name}"
        if has(ch, mode_c):
            mode = col(ch, mode_c)
            i_edge = edge_contact_index(mode)
            out[f"edge_contact_time_{name}_s"] = float("nan") if i_edge is None else float(t[i_edge])
            void_c = f"device_free_void_fraction_{name}"
            i_hump = hump_onset_index(mode, col(ch, void_c)) if has(ch, void_c) else None
            out[f"hump_onset_time_{name}_s"] = float("nan") if i_hump is None else float(t[i_hump])
    if has(ch, "shaft_torque_front_prop_Nm", "shaft_torque_rear_prop_Nm"):
        bias = bias_torque(ch)
        out["bias_torque_Nm"] = float(bias[int(np.argmax(np.abs(bias)))]) if len(bias) else float("nan")
        out["wind_up_torque_Nm"] = float(np.max(wind_up_torque(ch)))
        out["torque_reversal_steer_deg"] = torque_reversal_steer(ch)
        wheel = [f"{k}_{w}_{u}" for w in FRONT + REAR for k, u in (("drive_torque", "Nm"), ("omega", "radps"))]
        if has(ch, *wheel):
            out["max_circulating_power_W"] = float(np.max(circulating_power(ch)))
    return out
