"""Manoeuvres: a discriminated union on ``type``; the defaults reproduce the thesis.

All steer angles are mean road-wheel angles [deg]; speeds are in km/h as the thesis gives
them, with SI counterparts.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Optional, Union

from pydantic import Field, computed_field, model_validator

from awdcli.config.schemas.base import Finite, Fraction, Model, NonNegative, Positive, check_table
from awdcli.config.units import KMH

Gear = Annotated[int, Field(strict=True, ge=1, le=5, description="gear 1..5 [-]")]


class SpeedControl(Model):
    """PID throttle controller holding a target speed (throttle [-] from the speed error [m/s])."""

    kp: NonNegative = Field(0.5, description="proportional gain [1/(m/s)]")
    ki: NonNegative = Field(0.1, description="integral gain [1/m]")
    kd: NonNegative = Field(0.0, description="derivative gain [s/m]")


class Road(Model):
    """Road plane under the vehicle (eq. 4.53-4.54): grade and camber, constant over the run."""

    grade_pct: Finite = Field(0.0, ge=-100.0, le=100.0,
                              description="road grade, 100 tan(inclination), positive uphill [%]")
    camber_deg: Finite = Field(0.0, ge=-30.0, le=30.0,
                               description="road camber, positive raising the left side [deg]")

    @computed_field
    @property
    def grade_rad(self) -> float:
        """Road inclination [rad]."""
        return math.atan(self.grade_pct / 100.0)

    @computed_field
    @property
    def camber_rad(self) -> float:
        """Road camber [rad]."""
        return math.radians(self.camber_deg)


class _Base(Model):
    duration_s: Positive = Field(description="simulated duration [s]")
    road: Road = Field(default_factory=Road, description="road grade and camber")

    def max_steer_deg(self) -> float:
        """Largest absolute road-wheel angle the manoeuvre asks for [deg]."""
        return 0.0

    def gears(self) -> list[int]:
        """Gears the manoeuvre selects explicitly."""
        return []


class _SpeedHeld(_Base):
    speed_kmh: Positive = Field(description="target speed [km/h]")
    gear: Gear = Field(description="gear held [-]")
    speed_control: SpeedControl = SpeedControl()

    @computed_field
    @property
    def speed_mps(self) -> float:
        """Target speed [m/s]."""
        return self.speed_kmh * KMH

    def gears(self) -> list[int]:
        return [self.gear]


class Acceleration(_Base):
    """Full throttle from rest in a straight line, up-shifting at the governed speed (fig. 4.11-4.14)."""

    type: Literal["acceleration"] = "acceleration"
    duration_s: Positive = 30.0
    throttle: Fraction = Field(1.0, description="throttle position [-]")
    start_gear: Gear = 1
    max_gear: Gear = 5
    upshift_speed_rpm: Optional[Positive] = Field(None, description="engine speed of an up-shift [rpm]; default 1 % below the governed speed")
    initial_speed_kmh: NonNegative = 0.0

    @model_validator(mode="after")
    def _gears(self) -> "Acceleration":
        if self.max_gear < self.start_gear:
            raise ValueError("max_gear must be >= start_gear")
        return self

    def gears(self) -> list[int]:
        return [self.start_gear, self.max_gear]


class DrawbarPull(_SpeedHeld):
    """Constant wheel speed in the lowest gear behind a load vehicle whose braking capacity
    grows slowly until full slip, optionally followed by a hold of the load (6.2.1)."""

    type: Literal["drawbar_pull"] = "drawbar_pull"
    duration_s: Positive = Field(
        480.0, description="longest simulated time before the hold [s]; the test normally ends at full slip "
        "(a vehicle with a flat pull-slip curve and a low pull, FWD on loam, needs about 300 s to sweep to "
        "full slip quasi-steadily)"
    )
    speed_kmh: Positive = 15.0
    gear: Gear = 1
    towing_force_rate_N_per_s: Positive = Field(
        200.0, description="growth rate of the load vehicle's braking capacity while the test vehicle keeps "
        "its speed [N/s]"
    )
    inertia_limit: Positive = Field(
        0.01, le=0.5, description="the capacity grows slower while the test vehicle decelerates and stops "
        "growing where its inertia force m|a| reaches this fraction of the capacity [-] (half the 2 % of a "
        "quasi-steady drawbar pull sample)"
    )
    initial_towing_force_N: NonNegative = Field(0.0, description="braking capacity when the ramp starts [N]")
    settle_time_s: NonNegative = Field(2.0, description="time at constant speed before the load is applied [s]")
    crawl_speed_kmh: Positive = Field(
        0.4, description="the load's brake force fades linearly to zero below this vehicle speed [km/h]: "
        "the load holds the vehicle back to a crawl but never drags it backwards"
    )
    stop_slip: Positive = Field(0.95, le=1.0, description="mean driven-wheel slip of full slip [-]; full slip "
                                "is also reached when the load has pulled the vehicle down to the crawl speed")
    hold_s: NonNegative = Field(
        0.0, description="hold the load this long once full slip is reached [s]; 0 ends the test at full slip"
    )
    hold_fraction: Optional[Annotated[float, Field(strict=True, gt=0, le=1, allow_inf_nan=False)]] = Field(
        None, description="load held during hold_s as a fraction of the drawbar pull at full slip (the maximum) "
        "[-]; default: the capacity reached at full slip is held, so the vehicle stays at full slip"
    )
    transfer_range: Literal["high", "low"] = Field(
        "low", description="transfer-box range; the lowest gear is first gear in the low range (6.2.1)"
    )

    @computed_field
    @property
    def crawl_speed_mps(self) -> float:
        """Crawl speed of the load vehicle [m/s]."""
        return self.crawl_speed_kmh * KMH

    @model_validator(mode="after")
    def _crawl(self) -> "DrawbarPull":
        if self.crawl_speed_kmh >= self.speed_kmh:
            raise ValueError("crawl_speed_kmh must be below speed_kmh")
        return self


class Gradeability(_SpeedHeld):
    """Steepest grade climbed at a steady crawl: one stage per grade, from ``first_grade_pct``
    (default ``grade_step_pct``) up in steps of ``grade_step_pct`` to ``max_grade_pct``, each
    started on its grade at the crawl speed; the run ends at the first grade the vehicle
    cannot climb."""

    type: Literal["gradeability"] = "gradeability"
    duration_s: Positive = Field(4.0, description="simulated duration per grade [s]")
    speed_kmh: Positive = 3.0
    gear: Gear = 1
    grade_step_pct: Positive = Field(5.0, le=50.0, description="grade step between the stages [%]")
    first_grade_pct: Optional[Positive] = Field(None, le=100.0, description="grade of the first stage [%]; "
                                                "default grade_step_pct")
    max_grade_pct: Positive = Field(100.0, le=100.0, description="steepest grade tried [%]")
    stop_slip: Positive = Field(0.9, le=1.0, description="mean driven-wheel slip at which a grade is not climbed [-]; "
                                "so is a grade on which the vehicle comes to a standstill")
    transfer_range: Literal["high", "low"] = Field("low", description="transfer-box range")

    @model_validator(mode="after")
    def _grades(self) -> "Gradeability":
        if self.road.grade_pct != 0.0:
            raise ValueError("road.grade_pct: the gradeability test sets the grade itself; leave it 0")
        first = self.grade_step_pct if self.first_grade_pct is None else self.first_grade_pct
        if first > self.max_grade_pct:
            raise ValueError("the first grade (first_grade_pct or grade_step_pct) must not exceed max_grade_pct")
        return self

    def grades_pct(self) -> list[float]:
        """Grades of the stages [%]."""
        first = self.grade_step_pct if self.first_grade_pct is None else self.first_grade_pct
        n = int(math.floor((self.max_grade_pct - first) / self.grade_step_pct + 1e-9)) + 1
        return [round(first + self.grade_step_pct * k, 9) for k in range(n)]


class StepSteer(_SpeedHeld):
    """Steer step of 2 deg applied in 1 s at 60 km/h with speed control, then held (fig. 4.18)."""

    type: Literal["step_steer"] = "step_steer"
    duration_s: Positive = 10.0
    speed_kmh: Positive = 60.0
    gear: Gear = 4
    steer_deg: Finite = 2.0
    start_time_s: NonNegative = 1.0
    ramp_time_s: Positive = 1.0

    def max_steer_deg(self) -> float:
        return abs(self.steer_deg)


class LaneChange(_SpeedHeld):
    """Double triangular steer at 60 km/h over 18 s (fig. 4.19): +A, -A, -A, +A triangles."""

    type: Literal["lane_change"] = "lane_change"
    duration_s: Positive = 18.0
    speed_kmh: Positive = 60.0
    gear: Gear = 4
    steer_amplitude_deg: Finite = 2.0
    start_time_s: NonNegative = 2.0
    triangle_time_s: Positive = Field(2.0, description="duration of one triangle (0 -> peak -> 0) [s]")

    def max_steer_deg(self) -> float:
        return abs(self.steer_amplitude_deg)


class RampSteer(_SpeedHeld):
    """Steer angle increased slowly at constant speed (6.2.2, fig. 6.14)."""

    type: Literal["ramp_steer"] = "ramp_steer"
    duration_s: Positive = 40.0
    speed_kmh: Positive = 40.0
    gear: Gear = 3
    steer_rate_deg_per_s: Finite = 0.5
    final_steer_deg: Optional[Finite] = Field(None, description="steer angle at which the ramp stops [deg]; default none")
    start_time_s: NonNegative = 2.0

    def max_steer_deg(self) -> float:
        ramp = abs(self.steer_rate_deg_per_s) * max(self.duration_s - self.start_time_s, 0.0)
        return ramp if self.final_steer_deg is None else min(ramp, abs(self.final_steer_deg))


class SteadyState(_Base):
    """Constant steer at a set of speeds: lateral acceleration and yaw rate gains (4.4.2.1)."""

    type: Literal["steady_state"] = "steady_state"
    duration_s: Positive = Field(15.0, description="simulated duration per speed [s]")
    speeds_kmh: list[Positive] = Field(default_factory=lambda: [20.0, 40.0, 60.0, 80.0])
    steer_deg: Finite = 2.0
    gear: Optional[Gear] = Field(None, description="gear held; default chosen per speed")
    speed_control: SpeedControl = SpeedControl()

    @model_validator(mode="after")
    def _speeds(self) -> "SteadyState":
        if not self.speeds_kmh:
            raise ValueError("speeds_kmh must list at least one speed")
        return self

    def max_steer_deg(self) -> float:
        return abs(self.steer_deg)

    def gears(self) -> list[int]:
        return [] if self.gear is None else [self.gear]


class TimeTable(Model):
    """A signal as a time table, linearly interpolated, held beyond its ends."""

    time_s: list[NonNegative]
    value: list[Finite] = Field(description="signal value at each time, in the unit of the signal it drives")

    @model_validator(mode="after")
    def _table(self) -> "TimeTable":
        check_table(self.time_s, self.value, "time_s", "value")
        return self


class Custom(_Base):
    """Open-loop time tables for the driver inputs."""

    type: Literal["custom"] = "custom"
    throttle: Optional[TimeTable] = Field(None, description="throttle position, 0..1 [-]")
    brake: Optional[TimeTable] = Field(None, description="brake application, 0..1 [-]")
    clutch: Optional[TimeTable] = Field(None, description="clutch engagement, 0..1 (1 engaged) [-]")
    gear: Optional[TimeTable] = Field(None, description="gear selected, whole numbers 1..5 [-]")
    steer_deg: Optional[TimeTable] = None
    towing_force_N: Optional[TimeTable] = None
    initial_speed_kmh: NonNegative = 0.0

    @model_validator(mode="after")
    def _ranges(self) -> "Custom":
        for name in ("throttle", "brake", "clutch"):
            t = getattr(self, name)
            if t is not None and any(not 0.0 <= v <= 1.0 for v in t.value):
                raise ValueError(f"{name}.value must lie in [0, 1]")
        if self.gear is not None and any(v != int(v) or not 1 <= v <= 5 for v in self.gear.value):
            raise ValueError("gear.value must be whole numbers 1..5")
        return self

    def max_steer_deg(self) -> float:
        return max((abs(v) for v in self.steer_deg.value), default=0.0) if self.steer_deg else 0.0

    def gears(self) -> list[int]:
        return [int(v) for v in self.gear.value] if self.gear else []


Manoeuvre = Annotated[
    Union[Acceleration, DrawbarPull, Gradeability, StepSteer, LaneChange, RampSteer, SteadyState, Custom],
    Field(discriminator="type"),
]

MANOEUVRE_TYPES: dict[str, type] = {
    "acceleration": Acceleration,
    "drawbar_pull": DrawbarPull,
    "gradeability": Gradeability,
    "step_steer": StepSteer,
    "lane_change": LaneChange,
    "ramp_steer": RampSteer,
    "steady_state": SteadyState,
    "custom": Custom,
}
