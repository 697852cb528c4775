"""Device criteria: maximum device torque, temperatures and pressure, hump onset, wind-up.

Device channels are named ``device_torque_{name}_Nm``, ``device_core_temp_{name}_C``,
``device_housing_temp_{name}_C``, ``device_pressure_{name}_Pa``, ``device_mode_{name}`` and
``device_free_void_fraction_{name}``; shaft torques ``shaft_torque_{name}_Nm`` (propeller
shafts ``front_prop`` and ``rear_prop``).

Edge contact and hump onset are the two events of :mod:`awdcli.visco.onset`: the first time
the plates touch (hump mode), and the first time they are in contact with the voids filled by
the fluid's expansion (the thesis's sudden torque rise, lines 6616-6626).

Wind-up torque (thesis 6.3.1, locked centre differential): the torque that circulates
between the axles instead of driving the vehicle.  It is read here from the two propeller
shaft torques: when they have opposite signs, one axle drives the driveline backwards and the
circulating part is ``min(|T_front|, |T_rear|)``; when they have the same sign none
circulates.  ``wind_up_torque_Nm`` is the maximum over the run.
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd

from awdcli.metrics.context import MetricContext
from awdcli.metrics.series import col, has, time
from awdcli.visco.onset import edge_contact_index, hump_onset_index

_DEVICE = re.compile(r"^device_torque_(?P<name>.+)_Nm$")


def device_names(ch: pd.DataFrame) -> list[str]:
    """Names of the devices that have a torque channel, in column order."""
    return [m.group("name") for c in ch.columns if (m := _DEVICE.match(str(c)))]


def hump_mode_value() -> float:
    """The ``device_mode`` channel value of self-torque amplification (hump) mode."""
    from awdcli.visco.unit import MODE_HUMP  # the visco unit's mode encoding

    return float(MODE_HUMP)


def wind_up_torque(ch: pd.DataFrame, front: str = "front_prop", rear: str = "rear_prop") -> np.ndarray:
    """Circulating (wind-up) torque [N m] between two shafts at every sample."""
    tf = col(ch, f"shaft_torque_{front}_Nm")
    tr = col(ch, f"shaft_torque_{rear}_Nm")
    opposite = np.sign(tf) * np.sign(tr) < 0
    return np.where(opposite, np.minimum(np.abs(tf), np.abs(tr)), 0.0)


def device_metrics(ch: pd.DataFrame, ctx: MetricContext) -> dict[str, float]:
    """Per device ``{name}``: ``max_device_torque_{name}_Nm`` (largest magnitude),
    ``max_device_core_temp_{name}_C``, ``max_device_housing_temp_{name}_C``,
    ``max_device_pressure_{name}_Pa``, ``edge_contact_time_{name}_s`` (first time the mode
    channel shows the plates in contact), ``hump_onset_time_{name}_s`` (first time in contact
    with ``device_free_void_fraction_{name}`` <= 0, the voids filled) (NaN for an event that
    does not occur); and ``wind_up_torque_Nm`` when the propeller shaft torques exist.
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
        out["wind_up_torque_Nm"] = float(np.max(wind_up_torque(ch)))
    return out
