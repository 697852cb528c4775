"""Soil schema: every parameter of thesis appendix A.3, in the thesis's units, with SI fields.

Bekker moduli are given in N/cm^(n+1) (kc) and N/cm^(n+2) (kphi) and converted with
1 N/cm^k = 100^k N/m^k.  A soil from the rigid-wheel literature may instead declare the
Reece pressure-sinkage law (``pressure_sinkage_law: reece``) and leave out the AS2TM-only
coefficients, which then take neutral defaults (docs/soils.md).
"""

from __future__ import annotations

from typing import Literal, Optional

from pydantic import Field, ValidationInfo, computed_field, field_validator, model_validator

from awdcli.config.schemas.base import Fraction, Model, NonNegative, Positive
from awdcli.config.units import (CM, DEG, G_PER_CM3, GRAVITY, N_PER_CM2, N_PER_CM3,
                                 PLAUSIBLE_RANGES,
                                 check_plausible, check_plausible_kphi,
                                 per_cm_power_to_per_m_power)

#: Wong-Reece maximum-stress coefficients of theta_m = (c1 + c2 i) theta_1 when a soil file
#: gives none (Wong and Reece 1967, sand) [-]
WONG_REECE_C1 = 0.43
WONG_REECE_C2 = 0.32
#: elastic soil stiffness of a soil file without ``stiffness_N_per_cm3`` [N/m^3]: the elastic
#: rebound p_max / Cb (eq. 3.19) stays below 1e-9 m for ground pressures below 1 MPa
NO_REBOUND_STIFFNESS_N_PER_M3 = 1.0e15


class SoilConfig(Model):
    """A deformable soil (A.3).

    The four AS2TM coefficients at the end of table A.3 have no equation in the thesis.
    awdcli keeps all four as documented data; the tyre-soil model (``awdcli.terra``) applies
    the compaction capability and the rolling resistance correction (see docs/soils.md).
    A soil file may leave them out (and the damping and the elastic stiffness): they then
    take neutral defaults (slippery coefficient 0, compaction capability 1, rolling
    resistance correction 0, shearing offset 0, damping 0, no elastic rebound), so that a
    soil from the rigid-wheel literature needs only its pressure-sinkage and shear
    parameters.
    """

    kind: Literal["soil"] = "soil"
    name: str
    description: str = ""
    notes: list[str] = Field(default_factory=list, description="documented readings and choices behind the values")
    density_g_per_cm3: Positive = Field(description="soil density [g/cm^3]")
    n: Positive = Field(le=2.0, description="Bekker sinkage exponent n [-]")
    pressure_sinkage_law: Literal["bekker", "reece"] = Field(
        "bekker", description="'bekker' (default): p = (kc/b + kphi) z^n (eq. 3.1) from "
        "kc_N_per_cm_n1 and kphi_N_per_cm_n2; 'reece': p = (k1 + k2 b) (z/b)^n from either "
        "reece_k1_kPa and reece_k2_kN_per_m3, or the dimensionless reece_kc_prime and "
        "reece_kphi_prime with k1 = c kc', k2 = gamma_s kphi' (gamma_s = density g)"
    )
    kc_N_per_cm_n1: Optional[NonNegative] = Field(
        None, description="Bekker cohesive modulus kc [N/cm^(n+1)] (law 'bekker'; 0 allowed "
        "when kphi > 0, so that kc/b + kphi > 0 for every width b)")
    kphi_N_per_cm_n2: Optional[NonNegative] = Field(
        None, description="Bekker frictional modulus kphi [N/cm^(n+2)] (law 'bekker')")
    reece_k1_kPa: Optional[NonNegative] = Field(
        None, description="Reece k1 of p = (k1 + k2 b)(z/b)^n [kN/m^2] (law 'reece')")
    reece_k2_kN_per_m3: Optional[NonNegative] = Field(
        None, description="Reece k2 of p = (k1 + k2 b)(z/b)^n [kN/m^3] (law 'reece')")
    reece_kc_prime: Optional[NonNegative] = Field(
        None, description="Reece dimensionless cohesive modulus kc' [-]: k1 = c kc' (law 'reece')")
    reece_kphi_prime: Optional[NonNegative] = Field(
        None, description="Reece dimensionless frictional modulus kphi' [-]: k2 = gamma_s "
        "kphi', gamma_s = density g (law 'reece')")
    cohesion_N_per_cm2: NonNegative = Field(description="cohesion c [N/cm^2]")
    friction_angle_deg: NonNegative = Field(lt=90, description="internal friction angle phi [deg]")
    shear_modulus_cm: Positive = Field(description="Janosi-Hanamoto shear deformation modulus K [cm]")
    stiffness_N_per_cm3: Optional[Positive] = Field(
        None, description="elastic soil stiffness Cb (eq. 3.17) [N/cm^3]; not given: the soil "
        "does not rebound (Cb taken as 1e15 N/m^3 by the tyre-soil model, docs/soils.md)")
    damping_Ns_per_m: NonNegative = Field(0.0, description="soil damping b (eq. 4.20) [N s/m]; default 0")
    slippery_coefficient: Fraction = Field(
        0.0, description="AS2TM slippery coefficient [-] (table A.3; the thesis gives no equation "
        "for it): declared data, not applied by the tyre-soil model (docs/soils.md)"
    )
    compaction_capability: Fraction = Field(
        1.0, description="AS2TM compaction capability [-]: share of the peak ground pressure of a "
        "pass that the rut keeps as pre-compaction pressure for the next wheel (multi-pass, "
        "eq. 3.20-3.21); 1 (default, neutral: plain Wong reloading) keeps all of it; not applied by "
        "the Wong-Reece option"
    )
    rolling_resistance_correction: NonNegative = Field(
        0.0, description="AS2TM rolling resistance correction c_rr [-] (table A.3; the thesis gives "
        "no equation for it; default 0): declared data, applied only with "
        "rolling_resistance_correction_mode 'additive' (docs/soils.md)"
    )
    rolling_resistance_correction_mode: Literal["none", "additive"] = Field(
        "none", description="'none' (default): c_rr is not applied; 'additive': c_rr times the "
        "vertical soil reaction is added to the external rolling resistance (not by the "
        "Wong-Reece option). The default reproduces the thesis's motion efficiencies (docs/soils.md)"
    )
    shearing_offset_cm: NonNegative = Field(
        0.0, description="AS2TM shearing offset [cm] (table A.3; the thesis gives no equation for "
        "it; default 0): declared data, not applied by the tyre-soil model (docs/soils.md)"
    )
    shear_law: Literal["janosi_hanamoto", "wong"] = Field(
        "janosi_hanamoto", description="shear stress-displacement law (eq. 3.9 or 3.10)"
    )
    wong_K_w_cm: Optional[Positive] = Field(
        None, description="Wong humped law: shear displacement at the maximum shear stress [cm]"
    )
    wong_K_r: Optional[Positive] = Field(
        None, le=1.0, description="Wong humped law: residual / maximum shear stress ratio [-]"
    )

    wong_reece_c1: Fraction = Field(
        WONG_REECE_C1, description="Wong-Reece option: theta_m = (c1 + c2 i) theta_1, c1 [-] "
        "(default 0.43, Wong and Reece's sand; overridden by tyre sweep --c1)")
    wong_reece_c2: Fraction = Field(
        WONG_REECE_C2, description="Wong-Reece option: slip coefficient c2 of theta_m [-] "
        "(default 0.32; overridden by tyre sweep --c2)")

    @field_validator("density_g_per_cm3")
    @classmethod
    def _plausible_density(cls, v: float) -> float:
        check_plausible(v, "soil_density_g_per_cm3")
        return v

    @field_validator("kc_N_per_cm_n1")
    @classmethod
    def _plausible_kc(cls, v: Optional[float]) -> Optional[float]:
        if v is not None:
            check_plausible(v, "bekker_kc_N_per_cm_n1")
        return v

    @field_validator("kphi_N_per_cm_n2")
    @classmethod
    def _plausible_kphi(cls, v: Optional[float], info: ValidationInfo) -> Optional[float]:
        if v is not None:
            n = info.data.get("n")
            if n is None:  # n itself invalid (reported on its own): the fixed range only
                check_plausible(v, "bekker_kphi_N_per_cm_n2")
            else:
                check_plausible_kphi(v, n)
        return v

    @field_validator("reece_k1_kPa", "reece_k2_kN_per_m3")
    @classmethod
    def _plausible_reece(cls, v: Optional[float], info: ValidationInfo) -> Optional[float]:
        if v is not None:
            check_plausible(v, str(info.field_name))
        return v

    @field_validator("cohesion_N_per_cm2")
    @classmethod
    def _plausible_cohesion(cls, v: float) -> float:
        check_plausible(v, "cohesion_N_per_cm2")
        return v

    @model_validator(mode="after")
    def _wong(self) -> "SoilConfig":
        if self.shear_law == "wong" and (self.wong_K_w_cm is None or self.wong_K_r is None):
            raise ValueError("shear_law 'wong' needs wong_K_w_cm and wong_K_r")
        return self

    @model_validator(mode="after")
    def _pressure_sinkage(self) -> "SoilConfig":
        bekker = (self.kc_N_per_cm_n1, self.kphi_N_per_cm_n2)
        dim = (self.reece_k1_kPa, self.reece_k2_kN_per_m3)
        prime = (self.reece_kc_prime, self.reece_kphi_prime)
        if self.pressure_sinkage_law == "bekker":
            if None in bekker:
                raise ValueError("pressure_sinkage_law 'bekker' needs kc_N_per_cm_n1 and "
                                 "kphi_N_per_cm_n2")
            if any(v is not None for v in dim + prime):
                raise ValueError("reece_* moduli need pressure_sinkage_law: reece")
            if not (bekker[0] > 0.0 or bekker[1] > 0.0):
                raise ValueError("kc_N_per_cm_n1 and kphi_N_per_cm_n2 are both 0: kc/b + kphi "
                                 "must be > 0")
            return self
        if any(v is not None for v in bekker):
            raise ValueError("pressure_sinkage_law 'reece' takes reece_* moduli, not "
                             "kc_N_per_cm_n1 / kphi_N_per_cm_n2")
        given_dim = [v is not None for v in dim]
        given_prime = [v is not None for v in prime]
        if not ((all(given_dim) and not any(given_prime))
                or (all(given_prime) and not any(given_dim))):
            raise ValueError("pressure_sinkage_law 'reece' needs either reece_k1_kPa and "
                             "reece_k2_kN_per_m3, or reece_kc_prime and reece_kphi_prime")
        if given_prime[0]:  # the dimensionless form: bound the moduli it gives
            for name, form, value, quantity in (
                    ("reece_kc_prime", "k1 = c kc'", self.reece_k1_Pa, "reece_k1_kPa"),
                    ("reece_kphi_prime", "k2 = gamma_s kphi'", self.reece_k2_N_per_m3,
                     "reece_k2_kN_per_m3")):
                low, high, unit = PLAUSIBLE_RANGES[quantity]
                if not low <= value / 1.0e3 <= high:
                    raise ValueError(f"{name}: {form} = {value / 1.0e3:g} {unit} is not "
                                     f"plausible: expected {low:g}-{high:g} {unit}")
        if not (self.reece_k1_Pa > 0.0 or self.reece_k2_N_per_m3 > 0.0):
            raise ValueError("Reece moduli give k1 + k2 b = 0: the soil carries no pressure")
        return self

    @computed_field
    @property
    def density_kg_per_m3(self) -> float:
        """Soil density [kg/m^3]."""
        return self.density_g_per_cm3 * G_PER_CM3

    @computed_field
    @property
    def kc_SI(self) -> Optional[float]:
        """Bekker kc [N/m^(n+1)] (None for the Reece law)."""
        if self.kc_N_per_cm_n1 is None:
            return None
        return per_cm_power_to_per_m_power(self.kc_N_per_cm_n1, self.n + 1.0)

    @computed_field
    @property
    def kphi_SI(self) -> Optional[float]:
        """Bekker kphi [N/m^(n+2)] (None for the Reece law)."""
        if self.kphi_N_per_cm_n2 is None:
            return None
        return per_cm_power_to_per_m_power(self.kphi_N_per_cm_n2, self.n + 2.0)

    @computed_field
    @property
    def reece_k1_Pa(self) -> Optional[float]:
        """Reece k1 [Pa] of p = (k1 + k2 b)(z/b)^n (None for the Bekker law)."""
        if self.reece_k1_kPa is not None:
            return self.reece_k1_kPa * 1.0e3
        if self.reece_kc_prime is not None:
            return self.cohesion_N_per_cm2 * N_PER_CM2 * self.reece_kc_prime
        return None

    @computed_field
    @property
    def reece_k2_N_per_m3(self) -> Optional[float]:
        """Reece k2 [N/m^3] of p = (k1 + k2 b)(z/b)^n (None for the Bekker law)."""
        if self.reece_k2_kN_per_m3 is not None:
            return self.reece_k2_kN_per_m3 * 1.0e3
        if self.reece_kphi_prime is not None:
            return self.density_g_per_cm3 * G_PER_CM3 * GRAVITY * self.reece_kphi_prime
        return None

    @computed_field
    @property
    def cohesion_Pa(self) -> float:
        """Cohesion [Pa]."""
        return self.cohesion_N_per_cm2 * N_PER_CM2

    @computed_field
    @property
    def friction_angle_rad(self) -> float:
        """Internal friction angle [rad]."""
        return self.friction_angle_deg * DEG

    @computed_field
    @property
    def shear_modulus_m(self) -> float:
        """Janosi-Hanamoto K [m]."""
        return self.shear_modulus_cm * CM

    @computed_field
    @property
    def stiffness_N_per_m3(self) -> float:
        """Elastic soil stiffness Cb [N/m^3] (:data:`NO_REBOUND_STIFFNESS_N_PER_M3` when not given)."""
        if self.stiffness_N_per_cm3 is None:
            return NO_REBOUND_STIFFNESS_N_PER_M3
        return self.stiffness_N_per_cm3 * N_PER_CM3

    @computed_field
    @property
    def shearing_offset_m(self) -> float:
        """AS2TM shearing offset [m]."""
        return self.shearing_offset_cm * CM

    @computed_field
    @property
    def wong_K_w_m(self) -> Optional[float]:
        """Wong humped law K_w [m] (None unless given)."""
        return None if self.wong_K_w_cm is None else self.wong_K_w_cm * CM
