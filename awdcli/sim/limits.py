"""Device limits of a vehicle run: the first time a visco-lock unit exceeds its fluid's maximum
service temperature or its housing's pressure rating (``UnitParams.max_temp_K``,
``UnitParams.max_pressure_Pa``), found in the output channels."""

from __future__ import annotations

import numpy as np
import pandas as pd

from awdcli.visco.unit import KELVIN


def unit_limit_events(channels: pd.DataFrame, positions, units) -> list[dict]:
    """Limit events of the visco-lock units of one run.

    Parameters
    ----------
    channels : pandas.DataFrame
        Output channels with ``time_s`` and ``device_core_temp_{pos}_C`` /
        ``device_pressure_{pos}_Pa`` per unit position.
    positions : sequence of str
        Unit positions (``centre``, ``front``, ``rear``), in the order of ``units``.
    units : sequence of UnitParams or None
        The units' parameters (``None``: no visco-lock units).

    Returns
    -------
    list of dict
        ``{time_s, quantity, value, limit}`` for each channel that exceeds its limit, at
        the first output sample above it (value and limit in the channel's unit), by time.
    """
    if units is None:
        return []
    t = channels["time_s"].to_numpy()
    out = []
    for pos, up in zip(positions, units):
        for col, limit in ((f"device_core_temp_{pos}_C", up.max_temp_K - KELVIN),
                           (f"device_pressure_{pos}_Pa", up.max_pressure_Pa)):
            if col not in channels.columns:
                continue
            above = np.nonzero(channels[col].to_numpy() > limit)[0]
            if above.size:
                i = int(above[0])
                out.append({"time_s": float(t[i]), "quantity": col, "value": float(channels[col].iloc[i]),
                            "limit": float(limit)})
    return sorted(out, key=lambda e: e["time_s"])


def describe_limit_events(events) -> str:
    """One line for a list of limit events (empty when there are none)."""
    return "; ".join(f"{e['quantity']} {e['value']:.4g} above {e['limit']:.4g} at {e['time_s']:.2f} s"
                     for e in events or ())


__all__ = ["unit_limit_events", "describe_limit_events"]
