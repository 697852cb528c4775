"""One simulation of a manoeuvre: the stage the simulator integrates.

The manoeuvre layer (:func:`awdcli.manoeuvres.plan.plan_manoeuvre`) compiles a manoeuvre
configuration into one or more stages; the simulator builds a model per stage
(:func:`awdcli.sim.build.build_model`) and integrates it (:func:`awdcli.sim.run.run_stages`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from awdcli.sim.driver import DriverParams
from awdcli.sim.model import STOP_NONE, STOP_SLIP

#: Duration of the clutch engagement ramp of a standing start [s].
LAUNCH_ENGAGE_S = 1.0


@dataclass
class Stage:
    """One simulation of a manoeuvre.

    Attributes
    ----------
    driver : DriverParams
        Driver programme (SI).
    duration_s : float
        Simulated duration [s].
    initial_speed_mps : float
        Forward speed at the start [m/s].
    gear : int
        Gear engaged at the start [-].
    launch : bool
        Standing start with clutch engagement.
    stop_mode : int
        ``STOP_NONE`` or ``STOP_SLIP`` (end when the mean driven-wheel slip reaches
        ``stop_slip`` after ``stop_after_s``).
    stop_slip : float
        Slip that ends the test [-].
    stop_after_s : float
        The stop condition is armed after this time [s].
    target_speed_mps : float
        Target speed of the controller (0 for open loop) [m/s].
    label : str
        Stage label (``"60 km/h"`` for steady state).
    breaks : ndarray
        Times where the driver's inputs have kinks or jumps [s].
    transfer_range : str or None
        Transfer-box range for this stage (``"high"``/``"low"``; None: the vehicle file's).
    grade_rad, camber_rad : float
        Road grade (positive uphill) and camber (positive raising the left side) [rad]
        (eq. 4.53-4.54).
    last_if_stopped : bool
        When the stop condition ends this stage, the stages after it are not run.
    """

    driver: DriverParams
    duration_s: float
    initial_speed_mps: float
    gear: int
    launch: bool
    stop_mode: int = STOP_NONE
    stop_slip: float = 1.0
    stop_after_s: float = 0.0
    target_speed_mps: float = 0.0
    label: str = ""
    breaks: np.ndarray = field(default_factory=lambda: np.zeros(0))
    transfer_range: str | None = None
    grade_rad: float = 0.0
    camber_rad: float = 0.0
    last_if_stopped: bool = False

__all__ = ["LAUNCH_ENGAGE_S", "STOP_NONE", "STOP_SLIP", "Stage"]
