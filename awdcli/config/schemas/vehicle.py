"""Vehicle schema: every parameter of thesis appendix A.1 plus what chapter 4 needs.

Fields in thesis units carry the unit in their name (``free_radius_cm``,
``inflation_pressure_front_bar``, ``max_road_wheel_angle_deg``); each has an SI counterpart
(a computed field, ``free_radius_m``) that physics code uses. Fields already in SI carry
their SI unit in the name.

Mass reading (thesis appendix A.1.3-A.1.5): the listed sprung mass 2709.9 kg plus the listed
unsprung masses exceeds the gross mass of 2950 kg in any reading. awdcli keeps the axle loads
(1200 kg front, 1750 kg rear: gross 2950 kg, 40:60) and the unsprung masses as measured per
live beam axle (218.82 kg front, 211.25 kg rear, wheels included), and derives the sprung mass
as the remainder, 2950 - 430.07 = 2519.93 kg, placed longitudinally so that the axle loads
hold. The listed 2709.9 kg is kept as ``sprung_mass_listed_kg`` for reference only.
"""

from __future__ import annotations

from typing import Annotated, Literal, Optional

from pydantic import Field, computed_field, field_validator, model_validator

from awdcli.config.schemas.base import (
    Finite,
    Fraction,
    Model,
    NonNegative,
    Positive,
    PositiveInt,
    check_table,
)
from awdcli.config.units import BAR, CM, DEG, KMH, KN_PER_M, LB, MM, RPM, check_plausible

WHEELS = ("FL", "FR", "RL", "RR")
SHAFTS = ("gb_to_centre", "front_prop", "rear_prop", "axle_FL", "axle_FR", "axle_RL", "axle_RR")


class GeneralConfig(Model):
    """General description and performance limits (A.1.1)."""

    model: str = Field("", description="vehicle model and body style")
    unladen_mass_kg: Positive = Field(description="unladen weight [kg]")
    towing_unbraked_kg: NonNegative = Field(0.0, description="towing capacity, un-braked [kg]")
    towing_overrun_kg: NonNegative = Field(0.0, description="towing capacity, overrun [kg]")
    towing_coupled_kg: NonNegative = Field(0.0, description="towing capacity, coupled [kg]")
    ground_clearance_mm: NonNegative = Field(0.0, description="ground clearance [mm]")
    approach_angle_deg: NonNegative = Field(0.0, le=90, description="angle of approach [deg]")
    departure_angle_deg: NonNegative = Field(0.0, le=90, description="angle of departure [deg]")
    min_turning_radius_m: NonNegative = Field(0.0, description="minimum turning radius [m]")
    max_speed_kmh: Positive = Field(description="maximum speed [km/h]")
    wading_depth_mm: NonNegative = Field(0.0, description="wading depth [mm]")

    @computed_field
    @property
    def ground_clearance_m(self) -> float:
        """Ground clearance [m]."""
        return self.ground_clearance_mm * MM

    @computed_field
    @property
    def approach_angle_rad(self) -> float:
        """Angle of approach [rad]."""
        return self.approach_angle_deg * DEG

    @computed_field
    @property
    def departure_angle_rad(self) -> float:
        """Angle of departure [rad]."""
        return self.departure_angle_deg * DEG

    @computed_field
    @property
    def max_speed_mps(self) -> float:
        """Maximum speed [m/s]."""
        return self.max_speed_kmh * KMH


class DimensionsConfig(Model):
    """Dimensions (A.1.2), in metres."""

    wheelbase_m: Positive = Field(description="wheelbase L [m]")
    track_front_m: Positive = Field(description="front track [m]")
    track_rear_m: Positive = Field(description="rear track [m]")
    overall_length_m: Positive = Field(description="overall length [m]")
    width_m: Positive = Field(description="overall width [m]")
    height_m: Positive = Field(description="overall height with the fitted tyres [m]")
    hitch_height_m: Positive = Field(
        0.376, description="height of the towing hitch above the ground at the design position [m]; "
        "default a low hitch at about the rear hub height (6.2.1: set low to minimise load transfer)")
    hitch_behind_rear_axle_m: NonNegative = Field(
        0.9, description="longitudinal distance of the towing hitch behind the rear axle [m]")


class MassConfig(Model):
    """Masses (A.1.3-A.1.5); see the module docstring for the reading."""

    front_axle_load_kg: Positive = Field(description="laden front axle load [kg]")
    rear_axle_load_kg: Positive = Field(description="laden rear axle load [kg]")
    front_axle_kerb_load_kg: Positive = Field(description="front axle load at kerb [kg]")
    rear_axle_kerb_load_kg: Positive = Field(description="rear axle load at kerb [kg]")
    unsprung_mass_front_kg: Positive = Field(description="front unsprung mass, whole beam axle with wheels [kg]")
    unsprung_mass_rear_kg: Positive = Field(description="rear unsprung mass, whole beam axle with wheels [kg]")
    sprung_mass_listed_kg: Optional[Positive] = Field(
        None, description="sprung mass as listed in A.1.3 [kg]; reference only, not used"
    )

    @computed_field
    @property
    def gross_mass_kg(self) -> float:
        """Gross vehicle mass = front + rear axle load [kg]."""
        return self.front_axle_load_kg + self.rear_axle_load_kg

    @computed_field
    @property
    def sprung_mass_kg(self) -> float:
        """Sprung mass = gross mass - both unsprung masses [kg]."""
        return self.gross_mass_kg - self.unsprung_mass_front_kg - self.unsprung_mass_rear_kg

    @computed_field
    @property
    def front_weight_fraction(self) -> float:
        """Front axle load / gross mass [-]."""
        return self.front_axle_load_kg / self.gross_mass_kg

    @model_validator(mode="after")
    def _sprung_positive(self) -> "MassConfig":
        if self.unsprung_mass_front_kg >= self.front_axle_load_kg:
            raise ValueError("unsprung_mass_front_kg must be below front_axle_load_kg")
        if self.unsprung_mass_rear_kg >= self.rear_axle_load_kg:
            raise ValueError("unsprung_mass_rear_kg must be below rear_axle_load_kg")
        return self


class InertiaConfig(Model):
    """Sprung-mass inertia, C.G. height and initial attitude (A.1.3), body axes x fwd, y left, z up.

    Reading: the OCR lost the subscripts of the three products of inertia; they are read in
    the order printed as Ixy = -6.519, Ixz = 45.04, Iyz = -1.106 kg m^2 (Ixz, the one a
    vehicle body has largest, is the largest).
    """

    Ixx_kgm2: Positive = Field(description="roll moment of inertia [kg m^2]")
    Iyy_kgm2: Positive = Field(description="pitch moment of inertia [kg m^2]")
    Izz_kgm2: Positive = Field(description="yaw moment of inertia [kg m^2]")
    Ixy_kgm2: Finite = Field(0.0, description="product of inertia xy [kg m^2]")
    Ixz_kgm2: Finite = Field(0.0, description="product of inertia xz [kg m^2]")
    Iyz_kgm2: Finite = Field(0.0, description="product of inertia yz [kg m^2]")
    cg_height_m: Positive = Field(description="sprung mass C.G. height above ground [m]")
    initial_roll_deg: Finite = Field(0.0, description="initial roll angle [deg]")
    initial_pitch_deg: Finite = Field(0.0, description="initial pitch angle [deg] (lost in the OCR; 0)")
    initial_yaw_deg: Finite = Field(0.0, description="initial yaw angle [deg]")

    @computed_field
    @property
    def initial_roll_rad(self) -> float:
        """Initial roll angle [rad]."""
        return self.initial_roll_deg * DEG

    @computed_field
    @property
    def initial_pitch_rad(self) -> float:
        """Initial pitch angle [rad]."""
        return self.initial_pitch_deg * DEG

    @computed_field
    @property
    def initial_yaw_rad(self) -> float:
        """Initial yaw angle [rad]."""
        return self.initial_yaw_deg * DEG


class DamperCurve(Model):
    """Damper force-velocity table, linearly interpolated and extrapolated.

    Sign convention: velocity positive when the suspension compresses (wheel moving up
    relative to the body); force positive when it resists that compression.
    """

    velocity_mps: list[Finite] = Field(description="suspension compression velocity [m/s]")
    force_N: list[Finite] = Field(description="damper force [N]")

    @model_validator(mode="after")
    def _table(self) -> "DamperCurve":
        check_table(self.velocity_mps, self.force_N, "velocity_mps", "force_N")
        return self


class AxleSuspensionConfig(Model):
    """One axle's suspension and unsprung mass geometry (A.1.4, A.1.6)."""

    description: str = ""
    spring_rate_N_per_m: Positive = Field(description="coil spring rate per wheel [N/m]")
    spring_free_length_mm: Positive = Field(description="spring free length [mm]")
    spring_coils: PositiveInt = Field(8, description="number of coils [-]")
    spring_load_capacity_lb: Positive = Field(description="spring load capacity [lb]")
    unsprung_cg_height_mm: Positive = Field(description="unsprung mass C.G. height [mm]")
    roll_centre_height_mm: NonNegative = Field(description="roll centre height [mm]")
    damper: DamperCurve

    @computed_field
    @property
    def spring_free_length_m(self) -> float:
        """Spring free length [m]."""
        return self.spring_free_length_mm * MM

    @computed_field
    @property
    def spring_load_capacity_kg(self) -> float:
        """Spring load capacity [kg]."""
        return self.spring_load_capacity_lb * LB

    @computed_field
    @property
    def unsprung_cg_height_m(self) -> float:
        """Unsprung mass C.G. height [m]."""
        return self.unsprung_cg_height_mm * MM

    @computed_field
    @property
    def roll_centre_height_m(self) -> float:
        """Roll centre height [m]."""
        return self.roll_centre_height_mm * MM


class SuspensionConfig(Model):
    """Front and rear suspension."""

    front: AxleSuspensionConfig
    rear: AxleSuspensionConfig
    axle_torque_reaction: bool = Field(
        True, description="live beam axles: the drive-shaft and brake torques on the wheels are reacted "
        "on the body through the axle housings (their pitch couple moves the tyre force's moment to "
        "the ground); false: the thesis's loads (eq. 4.42-4.45, tyre forces at the hubs, no couple)")


class TyreConfig(Model):
    """Wheel and tyre (A.1.7), thesis units.

    Load-deflection law (awdcli's reading; the thesis lists a1, a2, b1, b2, b3 of Schmid's
    law without printing it). Radial stiffness at inflation pressure p::

        c_z(p) = 1000 * (a1 + b1 * (p / p_max) ** b3)         [N/m], a1, b1 in kN/m
        F_z(d) = c_z(p) * d                                    for d <= d_b
        F_z(d) = c_z(p) * d + 1000 * b2 * (d - d_b)            for d >  d_b, d_b = a2 / 1000 m

    a1 is the carcass stiffness at zero pressure [kN/m], b1 the air-pressure stiffness at the
    maximum pressure [kN/m], b3 the pressure exponent [-], a2 the deflection at which the rim
    bottoms [mm], b2 the bottoming stiffness [kN/m]. For the 205R16 this gives 220.7 kN/m at
    1.9 bar and 249.2 kN/m at 3.3 bar.
    """

    designation: str = Field("", description="tyre size designation")
    free_radius_cm: Positive = Field(description="free (unloaded) radius [cm]")
    dynamic_radius_cm: Positive = Field(description="dynamic rolling radius [cm]")
    width_cm: Positive = Field(description="tyre width (manufacturer) [cm]")
    contact_width_cm: Positive = Field(description="average contact area width [cm]")
    wheel_inertia_kgm2: Positive = Field(description="wheel and tyre spin inertia [kg m^2]")
    profile_factor: Fraction = Field(description="tread profile factor [-]")
    profile_depth_cm: NonNegative = Field(description="tread profile (lug) depth [cm]")
    grip_coefficient: Positive = Field(description="tyre-ground friction coefficient [-]")
    max_pressure_bar: Positive = Field(description="maximum inflation pressure p_max [bar]")
    a1: Positive = Field(description="carcass stiffness at zero pressure [kN/m] (see class doc)")
    a2: Positive = Field(description="rim-bottoming deflection [mm] (see class doc)")
    b1: Positive = Field(description="air stiffness at the maximum pressure [kN/m] (see class doc)")
    b2: Positive = Field(description="bottoming stiffness [kN/m] (see class doc)")
    b3: Positive = Field(description="pressure exponent of the stiffness [-] (see class doc)")
    vertical_damping_Ns_per_m: NonNegative = Field(description="tyre vertical damping [N s/m] (A.1.7); declared data: the soft-soil contact solves the tyre deflection quasi-statically, its vertical damping is the soil damping of eq. 4.20")
    nominal_load_N: Positive = Field(description="nominal wheel load of the rill approach [N]")
    lambda_1: Positive = Field(1.0, description="rill approach lambda at the nominal load [-]")
    lambda_2: Positive = Field(1.0, description="rill approach lambda at twice the nominal load [-]")
    inflation_pressure_front_bar: Positive = Field(description="front inflation pressure [bar]")
    inflation_pressure_rear_bar: Positive = Field(description="rear inflation pressure [bar]")
    soft_soil_mode: Literal["elastic", "switch"] = Field(
        "elastic", description="tyre on soft soil: 'elastic' (default) always deflects by the "
        "hard-surface law; 'switch' applies the rigid/elastic switch of thesis 3.2.3 (rigid "
        "rim where the rigid-wheel ground pressure is below inflation plus carcass pressure, "
        "blended over 5 % either side; docs/soils.md)")
    slip_sinkage_delta: Positive = Field(
        0.25, description="regulariser delta of the slip sinkage, z_s = (1 - eps_p) h_L |i| / "
        "(1 - |i| + delta) (eq. 3.48 as read) [-]; its effect on the maximum pull: docs/soils.md")
    curved_contact_correction: bool = Field(
        False, description="correct the hard-surface tyre reaction for the curved soft-soil "
        "contact (thesis 3.2.3.2, equal displaced carcass area; docs/soils.md)")

    @field_validator("max_pressure_bar", "inflation_pressure_front_bar", "inflation_pressure_rear_bar")
    @classmethod
    def _plausible_pressure(cls, v: float) -> float:
        check_plausible(v, "inflation_pressure_bar")
        return v

    @field_validator("free_radius_cm", "dynamic_radius_cm")
    @classmethod
    def _plausible_radius(cls, v: float) -> float:
        check_plausible(v, "tyre_radius_cm")
        return v

    @field_validator("width_cm", "contact_width_cm")
    @classmethod
    def _plausible_width(cls, v: float) -> float:
        check_plausible(v, "tyre_width_cm")
        return v

    @model_validator(mode="after")
    def _checks(self) -> "TyreConfig":
        for axle in ("front", "rear"):
            p = getattr(self, f"inflation_pressure_{axle}_bar")
            if p > self.max_pressure_bar:
                raise ValueError(
                    f"inflation_pressure_{axle}_bar {p} exceeds max_pressure_bar {self.max_pressure_bar}"
                )
        if self.dynamic_radius_cm > self.free_radius_cm:
            raise ValueError("dynamic_radius_cm must not exceed free_radius_cm")
        if self.contact_width_cm > self.width_cm:
            raise ValueError("contact_width_cm must not exceed width_cm")
        return self

    @computed_field
    @property
    def free_radius_m(self) -> float:
        """Free radius [m]."""
        return self.free_radius_cm * CM

    @computed_field
    @property
    def dynamic_radius_m(self) -> float:
        """Dynamic radius [m]."""
        return self.dynamic_radius_cm * CM

    @computed_field
    @property
    def width_m(self) -> float:
        """Tyre width [m]."""
        return self.width_cm * CM

    @computed_field
    @property
    def contact_width_m(self) -> float:
        """Average contact width [m]."""
        return self.contact_width_cm * CM

    @computed_field
    @property
    def profile_depth_m(self) -> float:
        """Tread profile depth [m]."""
        return self.profile_depth_cm * CM

    @computed_field
    @property
    def max_pressure_Pa(self) -> float:
        """Maximum inflation pressure [Pa]."""
        return self.max_pressure_bar * BAR

    @computed_field
    @property
    def inflation_pressure_front_Pa(self) -> float:
        """Front inflation pressure [Pa]."""
        return self.inflation_pressure_front_bar * BAR

    @computed_field
    @property
    def inflation_pressure_rear_Pa(self) -> float:
        """Rear inflation pressure [Pa]."""
        return self.inflation_pressure_rear_bar * BAR

    @computed_field
    @property
    def carcass_stiffness_N_per_m(self) -> float:
        """a1 in SI: carcass stiffness at zero pressure [N/m]."""
        return self.a1 * KN_PER_M

    @computed_field
    @property
    def air_stiffness_N_per_m(self) -> float:
        """b1 in SI: air-pressure stiffness at the maximum pressure [N/m]."""
        return self.b1 * KN_PER_M

    @computed_field
    @property
    def bottoming_deflection_m(self) -> float:
        """a2 in SI: deflection at which the rim bottoms [m]."""
        return self.a2 * MM

    @computed_field
    @property
    def bottoming_stiffness_N_per_m(self) -> float:
        """b2 in SI: additional stiffness once bottomed [N/m]."""
        return self.b2 * KN_PER_M

    def radial_stiffness_N_per_m(self, pressure_bar: float) -> float:
        """Radial stiffness c_z(p) of the load-deflection law [N/m] at ``pressure_bar`` [bar]."""
        return KN_PER_M * (self.a1 + self.b1 * (pressure_bar / self.max_pressure_bar) ** self.b3)

    @computed_field
    @property
    def radial_stiffness_front_N_per_m(self) -> float:
        """Radial stiffness at the front inflation pressure [N/m]."""
        return self.radial_stiffness_N_per_m(self.inflation_pressure_front_bar)

    @computed_field
    @property
    def radial_stiffness_rear_N_per_m(self) -> float:
        """Radial stiffness at the rear inflation pressure [N/m]."""
        return self.radial_stiffness_N_per_m(self.inflation_pressure_rear_bar)


class SteeringConfig(Model):
    """Steering (4.66-4.77). Steer angles are road-wheel angles."""

    steering_ratio: Optional[Positive] = Field(
        None, description="steering-wheel to road-wheel ratio [-]; not given in the thesis"
    )
    ackermann_proportion: Fraction = Field(1.0, description="proportion of Ackermann P_a (eq. 4.76) [-]")
    max_road_wheel_angle_deg: Positive = Field(le=60, description="steering lock: the largest road-wheel angle, reached by the inner wheel [deg]")

    @computed_field
    @property
    def max_road_wheel_angle_rad(self) -> float:
        """Maximum road-wheel angle [rad]."""
        return self.max_road_wheel_angle_deg * DEG


class AeroConfig(Model):
    """Aerodynamic drag (eq. 4.55): F = rho/2 * Cd * A * v^2."""

    drag_coefficient: NonNegative = Field(description="drag coefficient Cd [-]")
    frontal_area_m2: Positive = Field(description="frontal area A [m^2]")
    air_density_kg_per_m3: Positive = Field(1.225, description="air density rho [kg/m^3]")


class BrakeConfig(Model):
    """Brakes: maximum torque per axle (shared equally by its two wheels)."""

    max_torque_front_axle_Nm: Positive = Field(description="front axle maximum brake torque [N m]")
    max_torque_rear_axle_Nm: Positive = Field(description="rear axle maximum brake torque [N m]")


class TorqueCurve(Model):
    """Full-load torque curve table, linearly interpolated."""

    speed_rpm: list[NonNegative] = Field(description="engine speed [rpm]")
    torque_Nm: list[NonNegative] = Field(description="full-load (net, DIN) torque [N m]")

    @model_validator(mode="after")
    def _table(self) -> "TorqueCurve":
        check_table(self.speed_rpm, self.torque_Nm, "speed_rpm", "torque_Nm")
        return self

    @computed_field
    @property
    def speed_radps(self) -> list[float]:
        """Engine speeds of the table [rad/s]."""
        return [s * RPM for s in self.speed_rpm]


class EngineConfig(Model):
    """Engine (A.1.8, eq. 4.78).

    Torque at throttle u in [0, 1] and speed w: M_e = u * (M_full(w) + M_fric(w)) - M_fric(w)
    for idle <= w <= governed speed; above it the governor cuts the fuel linearly to zero
    combustion torque over a 2 % droop band (`governor_droop` in :mod:`awdcli.drivetrain.builder`);
    M_fric(w) = friction_torque_Nm + friction_viscous_Nms_per_rad * w is the internal friction
    (motoring drag at closed throttle), so that at full throttle the net torque is the curve.
    """

    model: str = ""
    displacement_l: Positive = Field(description="cubic capacity [litre]")
    cylinders: PositiveInt = Field(5, description="number of cylinders [-]")
    torque_curve: TorqueCurve
    idle_speed_rpm: Positive = Field(description="idle speed [rpm]")
    governed_speed_rpm: Positive = Field(description="governed speed [rpm]; the governor cuts the fuel to zero over 2 % above it")
    inertia_kgm2: Positive = Field(description="engine and flywheel inertia [kg m^2]")
    friction_torque_Nm: NonNegative = Field(description="constant part of the engine friction torque [N m]")
    friction_viscous_Nms_per_rad: NonNegative = Field(description="speed-proportional friction [N m s/rad]")

    @model_validator(mode="after")
    def _speeds(self) -> "EngineConfig":
        if not self.governed_speed_rpm > self.idle_speed_rpm:
            raise ValueError("governed_speed_rpm must exceed idle_speed_rpm")
        c = self.torque_curve.speed_rpm
        if c[0] > self.idle_speed_rpm or c[-1] < self.governed_speed_rpm:
            raise ValueError(
                f"torque_curve.speed_rpm must span idle {self.idle_speed_rpm} to governed "
                f"{self.governed_speed_rpm} rpm (it spans {c[0]} to {c[-1]})"
            )
        return self

    @computed_field
    @property
    def idle_speed_radps(self) -> float:
        """Idle speed [rad/s]."""
        return self.idle_speed_rpm * RPM

    @computed_field
    @property
    def governed_speed_radps(self) -> float:
        """Governed speed [rad/s]."""
        return self.governed_speed_rpm * RPM


class ClutchConfig(Model):
    """Friction clutch (eq. 4.79-4.83). The thesis gives no values; see the vehicle file."""

    friction_surfaces: PositiveInt = Field(2, description="number of friction surfaces N [-]")
    outer_radius_m: Positive = Field(description="friction plate outer radius [m]")
    inner_radius_m: Positive = Field(description="friction plate inner radius [m]")
    kinetic_friction: Positive = Field(description="kinetic friction coefficient [-]")
    static_friction: Positive = Field(description="static friction coefficient [-]")
    clamp_force_N: Positive = Field(description="clamp force at full engagement [N]")
    damping_engine_side_Nms_per_rad: NonNegative = Field(0.0, description="b_e of eq. 4.79 [N m s/rad]")
    damping_transmission_side_Nms_per_rad: NonNegative = Field(0.0, description="b_t of eq. 4.79 [N m s/rad]")
    transmission_inertia_kgm2: NonNegative = Field(0.0, description="clutch output plate and input shaft inertia [kg m^2]")

    @model_validator(mode="after")
    def _checks(self) -> "ClutchConfig":
        if not self.outer_radius_m > self.inner_radius_m:
            raise ValueError("outer_radius_m must exceed inner_radius_m")
        if self.static_friction < self.kinetic_friction:
            raise ValueError("static_friction must be >= kinetic_friction")
        return self

    @computed_field
    @property
    def effective_radius_m(self) -> float:
        """Effective torque radius R_e = 2/3 (ro^3 - ri^3)/(ro^2 - ri^2) (eq. 4.80) [m]."""
        ro, ri = self.outer_radius_m, self.inner_radius_m
        return 2.0 / 3.0 * (ro**3 - ri**3) / (ro**2 - ri**2)  # eq. 4.80

    @computed_field
    @property
    def kinetic_capacity_Nm(self) -> float:
        """Slipping torque capacity F mu_k N R_e (eq. 4.81) [N m]."""
        return self.clamp_force_N * self.kinetic_friction * self.friction_surfaces * self.effective_radius_m

    @computed_field
    @property
    def static_capacity_Nm(self) -> float:
        """Static (stick) torque capacity F mu_s N R_e (eq. 4.83) [N m]."""
        return self.clamp_force_N * self.static_friction * self.friction_surfaces * self.effective_radius_m


Efficiency = Annotated[float, Field(strict=True, gt=0, le=1, allow_inf_nan=False)]


class GearboxConfig(Model):
    """Manual gearbox (A.1.9, eq. 4.84-4.85). Ratios are input/output speed ratios."""

    model: str = ""
    ratios: list[Positive] = Field(description="forward gear ratios, first to top [-]")
    efficiencies: list[Efficiency] = Field(description="gear efficiencies eta, one per gear [-]")
    inertia_kgm2: Positive = Field(description="gearbox inertia [kg m^2]")
    shift_time_s: Positive = Field(0.5, description="time the clutch is open during a shift [s]")

    @model_validator(mode="after")
    def _lengths(self) -> "GearboxConfig":
        if len(self.ratios) != len(self.efficiencies):
            raise ValueError("ratios and efficiencies must have the same length")
        if not self.ratios:
            raise ValueError("ratios must list at least one gear")
        return self

    @computed_field
    @property
    def n_gears(self) -> int:
        """Number of forward gears [-]."""
        return len(self.ratios)


class TransferCaseConfig(Model):
    """Transfer case with high and low range (A.1.9)."""

    model: str = ""
    high_ratio: Positive = Field(description="high range ratio [-]")
    low_ratio: Positive = Field(description="low range ratio [-]")
    range: Literal["high", "low"] = Field("high", description="selected range")
    efficiency: Efficiency = Field(1.0, description="transfer case efficiency [-]")

    @computed_field
    @property
    def ratio(self) -> float:
        """Ratio of the selected range [-]."""
        return self.high_ratio if self.range == "high" else self.low_ratio


class AxleDifferentialConfig(Model):
    """Axle differentials (final drives) (A.1.9)."""

    model: str = ""
    front_ratio: Positive = Field(description="front axle differential ratio [-]")
    rear_ratio: Positive = Field(description="rear axle differential ratio [-]")
    efficiency: Efficiency = Field(1.0, description="final drive efficiency [-]")


class InertiasConfig(Model):
    """Rotational inertias of the driveline about their own axes (A.1.9) [kg m^2].

    Engine and gearbox inertias are in their own sections, the wheel in ``tyre``.
    """

    gb_to_centre_kgm2: Positive = Field(description="shaft from gearbox to centre differential")
    centre_differential_kgm2: Positive
    front_prop_kgm2: Positive = Field(description="front propeller shaft")
    rear_prop_kgm2: Positive = Field(description="rear propeller shaft")
    front_differential_kgm2: Positive
    rear_differential_kgm2: Positive
    axle_FL_kgm2: Positive
    axle_FR_kgm2: Positive
    axle_RL_kgm2: Positive
    axle_RR_kgm2: Positive


class ShaftConfig(Model):
    """Elastic shaft (A.1.9, eq. 4.92)."""

    stiffness_Nm_per_rad: Positive = Field(description="torsional stiffness [N m/rad]")
    damping_Nms_per_rad: NonNegative = Field(description="torsional damping [N m s/rad]")
    initial_offset_rad: Finite = Field(0.0, description="initial angular offset [rad]")
    backlash_rad: NonNegative = Field(0.0, description="total angular free play [rad]")


class ShaftsConfig(Model):
    """The seven elastic shafts of A.1.9, named."""

    gb_to_centre: ShaftConfig
    front_prop: ShaftConfig
    rear_prop: ShaftConfig
    axle_FL: ShaftConfig
    axle_FR: ShaftConfig
    axle_RL: ShaftConfig
    axle_RR: ShaftConfig


class DeviceRef(Model):
    """A device file and the fluid in it, by library name or path."""

    device: str = Field(description="device library name or path")
    fluid: str = Field(description="fluid library name or path")


class DefaultDevicesConfig(Model):
    """Which device and fluid a layout uses for each visco unit type unless it says otherwise.

    Defaults: the thesis's section 6.3 devices, the viscous coupling ``vc`` and the visco-lock
    LSD I ``lsd1``, each with its own fluid.
    """

    vc: DeviceRef = DeviceRef(device="vc", fluid="vc")
    lsd_ss: DeviceRef = DeviceRef(device="lsd1", fluid="lsd1")
    lsd_sc: DeviceRef = DeviceRef(device="lsd1", fluid="lsd1")


class VehicleConfig(Model):
    """A vehicle (appendix A.1 and chapter 4)."""

    kind: Literal["vehicle"] = "vehicle"
    name: str = Field(description="short name")
    description: str = ""
    notes: list[str] = Field(default_factory=list, description="documented readings and choices behind the values")
    general: GeneralConfig
    dimensions: DimensionsConfig
    mass: MassConfig
    inertia: InertiaConfig
    suspension: SuspensionConfig
    tyre: TyreConfig
    steering: SteeringConfig
    aero: AeroConfig
    brakes: BrakeConfig
    engine: EngineConfig
    clutch: ClutchConfig
    gearbox: GearboxConfig
    transfer_case: TransferCaseConfig
    axle_differentials: AxleDifferentialConfig
    inertias: InertiasConfig
    shafts: ShaftsConfig
    default_devices: DefaultDevicesConfig = DefaultDevicesConfig()

    @model_validator(mode="after")
    def _cg(self) -> "VehicleConfig":
        a = self.sprung_cg_to_front_axle_m
        if not 0.0 < a < self.dimensions.wheelbase_m:
            raise ValueError("mass: the axle loads place the sprung mass C.G. outside the wheelbase")
        return self

    @computed_field
    @property
    def sprung_cg_to_front_axle_m(self) -> float:
        """Longitudinal distance from the front axle to the sprung C.G. [m].

        From the moment balance of the sprung parts of the axle loads:
        a_s = L * (rear_axle_load - unsprung_rear) / sprung_mass.
        """
        m = self.mass
        return self.dimensions.wheelbase_m * (m.rear_axle_load_kg - m.unsprung_mass_rear_kg) / m.sprung_mass_kg

    @computed_field
    @property
    def cg_to_front_axle_m(self) -> float:
        """Longitudinal distance from the front axle to the whole-vehicle C.G. [m]."""
        m = self.mass
        return self.dimensions.wheelbase_m * m.rear_axle_load_kg / m.gross_mass_kg

    @computed_field
    @property
    def max_gear(self) -> int:
        """Highest forward gear [-]."""
        return len(self.gearbox.ratios)
