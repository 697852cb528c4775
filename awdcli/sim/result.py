"""The result of one simulated case."""

from __future__ import annotations

from dataclasses import dataclass, field

import pandas as pd


@dataclass
class SimResult:
    """Time history and metadata of one case.

    Attributes
    ----------
    channels : pandas.DataFrame
        One row per output time; first column ``time_s``, every column name carries its
        unit (see :mod:`awdcli.sim.channels`).
    meta : dict
        ``manoeuvre`` (type), ``solver`` (method, step or tolerances), ``events`` (list of
        ``{time_s, kind, detail}`` mode switches: gear shifts, clutch and lock changes,
        termination), ``wall_time_s``, ``real_time_factor`` (simulated / wall time),
        ``duration_s`` (simulated), ``terminated`` (why the run stopped early, or None),
        ``limit_events`` (``{time_s, quantity, value, limit}`` for each visco-lock channel
        above its fluid's service temperature or housing's pressure rating,
        :mod:`awdcli.sim.limits`),
        ``n_rhs`` (right-hand side evaluations).
    """

    channels: pd.DataFrame
    meta: dict = field(default_factory=dict)
