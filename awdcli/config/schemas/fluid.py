"""Silicone fluid schema (thesis appendix A.2 part 4 and the fluids A-D table).

The nominal kinematic viscosity is given in m^2/s as the thesis table does (1 m^2/s =
10^6 cSt). The slope m of the viscosity-shear rate curve is negative for the pseudo-plastic
silicone fluids (the VC value printed as 0.3586 is read as -0.3586).

The one-constant log-log temperature law (eq. 5.1) takes the viscosity in kcSt, so it only
describes fluids above 1 kcSt; fluid D (1 kcSt, constant printed as "Table") uses the Dow
Corning law (eq. 5.2) instead, and needs no constant.
"""

from __future__ import annotations

from typing import Literal, Optional

from pydantic import Field, computed_field, model_validator

from awdcli.config.schemas.base import Finite, Model, Positive
from awdcli.config.units import CST


LOGLOG_MIN_NU_M2_PER_S = 1.0e-3  # 1 kcSt: at or below it eq. 5.1 would not fall with temperature


class FluidConfig(Model):
    """A silicone fluid."""

    kind: Literal["fluid"] = "fluid"
    name: str
    description: str = ""
    notes: list[str] = Field(default_factory=list, description="documented readings and choices behind the values")
    nominal_viscosity_m2_per_s: Positive = Field(description="nominal kinematic viscosity nu_0 at 25 C [m^2/s]")
    critical_shear_rate_per_s: Positive = Field(description="critical shear rate of the viscosity model [1/s]")
    slope_m: Finite = Field(gt=-1.0, le=0.0, description="slope m of the viscosity-shear rate curve [-] (<= 0)")
    density_kg_per_m3: Positive = Field(description="density at the reference temperature [kg/m^3]")
    reference_temperature_C: Finite = Field(25.0, gt=-273.15, description="temperature of nu_0 and density [C]")
    temperature_constant_A: Optional[Positive] = Field(
        None, description="empirical constant A of the log-log temperature law (eq. 5.1) [-]; needed by log_log"
    )
    temperature_law: Literal["log_log", "dow_corning"] = Field(
        "log_log", description="viscosity-temperature law: eq. 5.1 (log_log) or eq. 5.2 (dow_corning)"
    )
    dow_corning_slope_K: Optional[Positive] = Field(
        None,
        description=(
            "own slope B of the Dow Corning law, log10 nu_T = log10 nu_0 + B (1/T - 1/T_0) [K] "
            "(dow_corning only); unset: the thesis's 722.5 + 3.2e-5 nu_0[cSt] (eq. 5.2)"
        ),
    )
    thermal_expansion_per_K: Positive = Field(description="volumetric thermal expansion coefficient beta [1/K]")
    bulk_modulus_Pa: Positive = Field(description="bulk modulus [Pa]")
    thermal_conductivity_W_per_mK: Positive = Field(description="thermal conductivity [W/(m K)]")
    specific_heat_J_per_kgK: Positive = Field(description="specific heat [J/(kg K)]")
    max_service_temp_C: Finite = Field(
        250.0, gt=0.0, lt=1000.0,
        description="maximum service temperature [C]: a run whose core exceeds it records a limit event "
        "(default 250 C, the short-term limit of a silicone fluid sealed from air; not thesis data)",
    )

    @model_validator(mode="after")
    def _law(self) -> "FluidConfig":
        if self.temperature_law == "log_log":
            if self.temperature_constant_A is None:
                raise ValueError("temperature_constant_A: required by temperature_law log_log")
            if self.nominal_viscosity_m2_per_s <= LOGLOG_MIN_NU_M2_PER_S:
                raise ValueError(
                    "temperature_law: the log-log law (eq. 5.1, viscosity in kcSt) needs "
                    "nominal_viscosity_m2_per_s > 1e-3 (1 kcSt); use dow_corning"
                )
            if self.dow_corning_slope_K is not None:
                raise ValueError(
                    "dow_corning_slope_K: only used by temperature_law dow_corning "
                    "(this fluid uses log_log)"
                )
        return self

    @computed_field
    @property
    def nominal_viscosity_cSt(self) -> float:
        """Nominal kinematic viscosity [cSt] (for display)."""
        return self.nominal_viscosity_m2_per_s / CST

    @computed_field
    @property
    def nominal_dynamic_viscosity_Pa_s(self) -> float:
        """Nominal dynamic viscosity mu_0 = rho nu_0 [Pa s]."""
        return self.density_kg_per_m3 * self.nominal_viscosity_m2_per_s

    @computed_field
    @property
    def reference_temperature_K(self) -> float:
        """Reference temperature [K]."""
        return self.reference_temperature_C + 273.15
