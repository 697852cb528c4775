"""Case data the metrics need besides the time history."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from awdcli.metrics.series import G_MPS2


@dataclass(frozen=True)
class MetricContext:
    """Vehicle constants used by the evaluation criteria (SI).

    Parameters
    ----------
    wheelbase_m : float, optional
        Wheelbase [m]; needed for the neutral steer line and the understeer gradient.
    mass_kg : float, optional
        Gross vehicle mass [kg]; needed for the grade resistance.
    drag_factor_N_per_mps2 : float
        ``0.5 * air density * drag coefficient * frontal area`` [N s^2/m^2]; aerodynamic drag is
        ``drag_factor * v**2`` (eq. 4.55).  0 ignores drag.
    grade_rad : float
        Road grade [rad], positive uphill; grade resistance ``m g sin(grade)``.
    rolling_radius_m : tuple of 4 floats, optional
        Rolling radius of each wheel (FL, FR, RL, RR) [m] for the motion efficiency (eq. 6.32).
        When absent it is estimated from the channels (see :func:`awdcli.metrics.traction.
        rolling_radii`).
    speeds_kmh : tuple of floats
        Speeds [km/h] for the time- and distance-to-speed figures.
    smooth_s : float
        Moving-average window [s] applied to quasi-steady curves (drawbar pull, efficiency,
        lateral acceleration) before taking maxima.
    pull_levels_N : tuple of floats
        Drawbar pull levels [N] at which the efficiencies are reported
        (``{name}_at_{x}kN``, :func:`awdcli.metrics.traction.efficiency_metrics`).
    """

    wheelbase_m: Optional[float] = None
    mass_kg: Optional[float] = None
    drag_factor_N_per_mps2: float = 0.0
    grade_rad: float = 0.0
    rolling_radius_m: Optional[tuple[float, float, float, float]] = None
    speeds_kmh: tuple[float, ...] = (20.0, 40.0, 50.0, 60.0)
    smooth_s: float = 0.25
    pull_levels_N: tuple[float, ...] = (2000.0, 4000.0, 6000.0, 8000.0)
    g_mps2: float = G_MPS2
    extra: dict = field(default_factory=dict)
