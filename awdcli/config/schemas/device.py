"""Visco-lock device schema (thesis appendix A.2 parts 1, 2, 3 and 5).

Derived geometry: each inner plate runs between two outer plates held apart by a spacer, so
there are two shear surfaces per inner plate and the gap per shear surface is
(spacer thickness - inner plate thickness) / 2 (VC: (0.9398 - 0.5588) / 2 = 0.1905 mm).
The filling ratio is a fraction (printed under [%] as 0.86).

Geometry checks (at load time): the inner plates must fit the housing (plate diameter
``2 r_out`` at most the housing inner diameter), the plate stack (outer plates and spacers,
``N_outer t_outer + N_spacer t_spacer``) must fit the housing's inner length (length less
two end walls), every inner plate runs between two outer plates
(``N_outer = N_inner + 1``), and there is one spacer fewer than inner plates
(``N_spacer = N_inner - 1``, as the VC and LSD I of A.2; LSD I's stack then fills its housing
exactly).  A failed check is an input error, unless the file's ``notes``
name the field (for example ``"housing.inner_diameter_m: ..."``): then it is a warning, for
a library file whose source data are themselves inconsistent (LSD II in A.2).

Reading: the steel specific heat printed as 4340 J/(kg K) is read as 434 J/(kg K) (one digit
too many in the OCR; 434 is the value of carbon steel) and written so in the library files.
"""

from __future__ import annotations

import warnings
from typing import Literal, Optional

from pydantic import Field, computed_field, model_validator

from awdcli.config.schemas.base import Fraction, Model, NonNegative, Positive, PositiveInt
from awdcli.config.units import DEG
from awdcli.errors import DataWarning


class InnerPlateConfig(Model):
    """Inner (tabbed) plates, part 1."""

    thickness_m: Positive
    outer_radius_m: Positive
    slot_inner_radius_m: Positive
    slot_width_m: Positive
    tab_angle_deg: Positive = Field(lt=90, description="tab angle 2*gamma [deg]")
    edge_height_m: NonNegative = Field(description="tab edge height [m]")
    n_tabs: PositiveInt = Field(description="number of tabs of one plate [-]")
    mass_kg: Positive = Field(description="mass of one plate [kg]")
    coulomb_friction: Positive = Field(description="Coulomb friction coefficient plate to plate [-]")
    count: PositiveInt = Field(description="number of inner plates [-]")

    @computed_field
    @property
    def tab_angle_rad(self) -> float:
        """Tab angle 2*gamma [rad]."""
        return self.tab_angle_deg * DEG


class OuterPlateConfig(Model):
    """Outer (perforated) plates, part 2."""

    thickness_m: Positive
    inner_radius_m: Positive
    hole_diameter_m: Positive
    n_holes: PositiveInt = Field(description="number of holes of one plate [-]")
    mass_kg: Positive
    count: PositiveInt = Field(description="number of outer plates [-]")


class SpacerConfig(Model):
    """Spacers, part 3."""

    thickness_m: Positive
    mass_kg: Positive
    count: PositiveInt = Field(description="number of spacers [-]")


class HousingConfig(Model):
    """Housing, hub and heat transfer, part 5."""

    length_m: Positive
    outer_diameter_m: Positive
    inner_diameter_m: Positive
    end_wall_thickness_m: Positive
    effective_area_factor: Fraction = Field(description="effective area factor of the plates K_a (eq. 5.11) [-]")
    hub_outer_diameter_m: Positive
    hub_inner_diameter_m: Positive
    filling_ratio: Fraction = Field(description="fluid filling ratio (fraction of the free volume) [-]")
    mass_kg: Positive = Field(description="mass of housing and hub [kg]")
    conduction_coefficient_W_per_m2K: Positive
    convection_coefficient_W_per_m2K: Positive
    pressure_rating_Pa: Positive = Field(
        100.0e5,
        description="pressure rating of the housing, absolute [Pa]: a run whose bulk pressure exceeds it "
        "records a limit event (default 100 bar, assumed; not thesis data)",
    )

    @model_validator(mode="after")
    def _diameters(self) -> "HousingConfig":
        if not self.outer_diameter_m > self.inner_diameter_m:
            raise ValueError("outer_diameter_m must exceed inner_diameter_m")
        if not self.hub_outer_diameter_m > self.hub_inner_diameter_m:
            raise ValueError("hub_outer_diameter_m must exceed hub_inner_diameter_m")
        return self


class SteelConfig(Model):
    """Steel properties of plates and housing, part 5."""

    density_kg_per_m3: Positive
    shear_modulus_Pa: Positive
    thermal_conductivity_W_per_mK: Positive
    specific_heat_J_per_kgK: Positive
    linear_expansion_per_K: Positive
    line_contact_to_volume: Positive = Field(description="line contact to volume factor [-]")


class DeviceConfig(Model):
    """A visco-lock device: viscous coupling (vc) or viscous limited-slip differential (lsd)."""

    kind: Literal["device"] = "device"
    name: str
    description: str = ""
    notes: list[str] = Field(default_factory=list, description="documented readings and choices behind the values")
    device_type: Literal["vc", "lsd"]
    inner_plate: InnerPlateConfig
    outer_plate: OuterPlateConfig
    spacer: SpacerConfig
    housing: HousingConfig
    steel: SteelConfig
    fluid_mass_kg: Positive = Field(description="total mass of silicone fluid [kg]")
    default_fluid: Optional[str] = Field(None, description="fluid the device is filled with by default")

    @model_validator(mode="after")
    def _gap(self) -> "DeviceConfig":
        if not self.spacer.thickness_m > self.inner_plate.thickness_m:
            raise ValueError("spacer.thickness_m must exceed inner_plate.thickness_m (no gap)")
        if not self.inner_plate.slot_inner_radius_m < self.inner_plate.outer_radius_m:
            raise ValueError("inner_plate.slot_inner_radius_m must be below inner_plate.outer_radius_m")
        return self

    def geometry_problems(self) -> list[tuple[str, str]]:
        """Geometry checks of the module docstring: ``(field, problem)`` for each that fails."""
        ip, op, sp, h = self.inner_plate, self.outer_plate, self.spacer, self.housing
        out = []
        if 2.0 * ip.outer_radius_m > h.inner_diameter_m * (1.0 + 1e-9):
            out.append(("housing.inner_diameter_m", f"{h.inner_diameter_m:g} m is below the inner plate diameter "
                        f"{2.0 * ip.outer_radius_m:g} m (2 x inner_plate.outer_radius_m)"))
        stack = op.count * op.thickness_m + sp.count * sp.thickness_m
        room = h.length_m - 2.0 * h.end_wall_thickness_m
        if stack > room + 1e-6:
            out.append(("housing.length_m", f"the plate stack ({op.count} outer plates and {sp.count} spacers, "
                        f"{stack * 1e3:.3f} mm) does not fit the housing's inner length {room * 1e3:.3f} mm "
                        "(length less two end walls)"))
        if op.count != ip.count + 1:
            out.append(("outer_plate.count", f"{op.count} outer plates for {ip.count} inner plates "
                        "(each inner plate runs between two outer plates: expected inner count + 1)"))
        if sp.count != ip.count - 1:
            out.append(("spacer.count", f"{sp.count} spacers for {ip.count} inner plates (expected inner count - 1, "
                        "as the VC and LSD I of A.2, whose stack then fills the housing exactly)"))
        return out

    @model_validator(mode="after")
    def _geometry(self) -> "DeviceConfig":
        known = []
        for name, problem in self.geometry_problems():
            if not any(name in note for note in self.notes):
                raise ValueError(f"{name}: {problem}")
            known.append(f"{name}: {problem}")
        if known:
            warnings.warn(f"device {self.name}: inconsistent geometry, acknowledged in its notes: " + "; ".join(known),
                          DataWarning, stacklevel=2)
        return self

    @computed_field
    @property
    def n_shear_surfaces(self) -> int:
        """Number of shear surfaces: two per inner plate [-]."""
        return 2 * self.inner_plate.count

    @computed_field
    @property
    def gap_per_surface_m(self) -> float:
        """Fluid gap per shear surface (spacer - inner plate thickness) / 2 [m]."""
        return (self.spacer.thickness_m - self.inner_plate.thickness_m) / 2.0
