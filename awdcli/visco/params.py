"""Parameters of one visco-lock unit (plate pack, housing, fluid), SI.

:class:`UnitParams` is the NamedTuple every compiled kernel of :mod:`awdcli.visco` takes.
It is built by :func:`make_unit` from the appendix A.2 quantities (plate, spacer and
housing geometry, masses) or by :func:`from_config` from the pydantic device and fluid
configurations.  Derived quantities are computed once here:

* gap per shear surface ``S = (spacer thickness - plate thickness) / 2`` (an inner plate
  sits between two outer plates held apart by a spacer; reading notes), e.g. VC
  (0.9398 - 0.5588)/2 mm = 0.1905 mm, LSD II (0.7 - 0.4)/2 mm = 0.15 mm;
* two shear surfaces per inner plate, ``2 N_inner`` in all (needs ``N_outer = N_inner + 1``);
* shear annulus: from the outer plates' inner radius to the inner plates' outer radius
  (the radial overlap of the two plate sets), reduced by the effective area factor K_p
  (eq. 5.11);
* inner plate tabs: ``N_tab`` tabs between the slot inner radius and the plate's outer
  radius; tab width (tangential) ``2 gamma r_mean - d_slot`` with the tab angle
  ``2 gamma`` (24 tabs x 15 deg = 360 deg), tab length (radial) ``r_out - r_slot``;
* core heat capacity of the full level: all plates and spacers (steel) plus the fluid
  (eq. 5.59-5.63); housing heat capacity: housing and hub mass (steel); thermal mass of the
  adiabatic level (eq. 5.20): the same core, "consisting of the inner and outer plates,
  spacers, and the fluid trapped within the gap" (thesis lines 5468-5471), the heat that
  reaches the housing in a 10 s test being negligible (lines 6561-6564; core-to-housing time
  constant LSD II 138.7 J/K / 3.46 W/K = 40 s); the symbol list under eq. 5.20 (line 5478,
  "the steel core including the plates and the drum") adds the drum, an option
  (``adiabatic_drum``);
* conductance core -> housing: conduction coefficient [W/(m^2 K)] times the housing's
  inner wetted area (inner cylinder and two end walls less the hub); housing -> air:
  convection coefficient times the outer surface (cylinder and two end discs)
  (eq. 5.60, 5.61);
* fluid volume ``m_fluid / rho(T_fill)`` and housing void volume ``V_fluid / C_f`` from
  the filling ratio (eq. 5.69, "0.85" read as a fraction); housing volumetric expansion
  ``3 alpha`` (A.2: "line contact to volume 3").

A.2's steel specific heat is printed "4340"; read 434.0 J/(kg K) (the decimal point is
lost: steel is 430-490 J/(kg K)).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from awdcli.visco.rheology import FluidParams, T_NOMINAL_K, volume_ratio

MODEL_NEWTONIAN = 0
"""Model level: Newtonian fluid, isothermal (eq. 5.6-5.10)."""
MODEL_ISOTHERMAL = 1
"""Model level: non-Newtonian fluid, isothermal (eq. 5.12-5.17)."""
MODEL_ADIABATIC = 2
"""Model level: non-Newtonian fluid, adiabatic core (eq. 5.18-5.20)."""
MODEL_FULL = 3
"""Model level: non-Newtonian, two-temperature thermal model, bulk pressure, hump
(eq. 5.21-5.88)."""

MODEL_LEVELS = {
    "newtonian": MODEL_NEWTONIAN,
    "isothermal": MODEL_ISOTHERMAL,
    "adiabatic": MODEL_ADIABATIC,
    "full": MODEL_FULL,
}
"""Model level names (files, command line) -> index."""

SHEAR_LAW_TUNG_LINDEN = 0
"""Viscosity vs shear rate by eq. 5.4 (regular at zero shear), integrated numerically."""
SHEAR_LAW_POWER = 1
"""High-shear-rate power law eq. 5.5, torque in closed form eq. 5.15-5.17."""

STEEL_SPECIFIC_HEAT_JPKGK = 434.0
"""Steel specific heat, A.2 "4340" read as 434.0 [J/(kg K)]."""

ATMOSPHERIC_PA = 101325.0
"""Filling pressure default [Pa]."""

DEFAULT_MAX_TEMP_K = 250.0 + 273.15
"""Fluid's maximum service temperature when none is given [K]: 250 C, the short-term limit
of a polydimethylsiloxane fluid sealed from air (the thesis gives none)."""

DEFAULT_MAX_PRESSURE_PA = 100.0e5
"""Housing's pressure rating when none is given, absolute [Pa]: 100 bar (assumed; the thesis
gives none)."""


class UnitParams(NamedTuple):
    """One visco-lock unit, SI (see the module docstring for the derivations).

    Attributes
    ----------
    n_inner : int
        Number of inner plates [-] (2 shear surfaces each).
    r_in_m, r_out_m : float
        Inner and outer radius of the shear annulus [m].
    gap_m : float
        Nominal gap per shear surface S [m].
    area_factor : float
        Effective area factor K_p, eq. 5.11 [-].
    n_tabs : int
        Tabs per inner plate [-].
    r_slot_m : float
        Slot inner radius (root of the tabs) [m].
    tab_width_m : float
        Tangential tab width (pad length of the slider bearing) [m].
    plate_thickness_m : float
        Inner plate thickness [m].
    edge_height_m : float
        Height of the tab's slotted edge (wedge of the pad bearing) [m].
    coulomb_friction : float
        Plate-to-plate Coulomb friction coefficient eta [-].
    shear_modulus_Pa : float
        Modulus of rigidity of the plate steel [Pa].
    core_heat_capacity_JpK, housing_heat_capacity_JpK : float
        Thermal masses (mc) of core and housing [J/K].
    conductance_core_housing_WpK, conductance_housing_air_WpK : float
        [kA/L] of eq. 5.60 and [hA] of eq. 5.61 [W/K].
    fluid_volume_m3 : float
        Fluid volume at the filling temperature [m^3].
    void_volume_m3 : float
        Housing void volume at the filling temperature [m^3].
    housing_expansion_1pK : float
        Volumetric expansion coefficient of the housing [1/K].
    fill_temp_K, fill_pressure_Pa : float
        Temperature and pressure at filling [K], [Pa].
    vapour_pressure_Pa : float
        Effective vapour (air release) pressure of the fluid/air mixture [Pa].
    ambient_K : float
        Surrounding air temperature [K].
    contact_film_m : float
        Film left at the leading edge when a tab touches the outer plate [m].
    coulomb_smoothing_radps : float
        Width of the tanh sign of the Coulomb torque about dw = 0 [rad/s].
    adiabatic_heat_capacity_JpK : float
        Thermal mass of the adiabatic level, eq. 5.20 [J/K]: plates, spacers and fluid (the
        core of the full level), with ``adiabatic_drum`` also the drum (housing).
    linear_expansion : bool
        Free fluid volume ``V_f (1 + beta dT)`` as eq. 5.68/5.70 write it (True, default)
        or ``V_f exp(beta dT)`` (False).
    max_temp_K : float
        Fluid's maximum service temperature [K] (guard rail, not a model input).
    max_pressure_Pa : float
        Housing's pressure rating, absolute [Pa] (guard rail, not a model input).
    centring_lift : bool
        Add the centring lift of a vapour-limited symmetric texture to the axial force
        (:func:`awdcli.visco.hump.axial_force`); not in the thesis, off by default.
    model : int
        Model level (``MODEL_*``).
    shear_law : int
        ``SHEAR_LAW_TUNG_LINDEN`` or ``SHEAR_LAW_POWER``.
    fluid : FluidParams
        Silicone fluid.
    """

    n_inner: int
    r_in_m: float
    r_out_m: float
    gap_m: float
    area_factor: float
    n_tabs: int
    r_slot_m: float
    tab_width_m: float
    plate_thickness_m: float
    edge_height_m: float
    coulomb_friction: float
    shear_modulus_Pa: float
    core_heat_capacity_JpK: float
    housing_heat_capacity_JpK: float
    conductance_core_housing_WpK: float
    conductance_housing_air_WpK: float
    fluid_volume_m3: float
    void_volume_m3: float
    housing_expansion_1pK: float
    fill_temp_K: float
    fill_pressure_Pa: float
    vapour_pressure_Pa: float
    ambient_K: float
    contact_film_m: float
    coulomb_smoothing_radps: float
    adiabatic_heat_capacity_JpK: float
    linear_expansion: bool
    max_temp_K: float
    max_pressure_Pa: float
    centring_lift: bool
    model: int
    shear_law: int
    fluid: FluidParams


def _model_index(model: int | str) -> int:
    """``MODEL_*`` index of a model level given by name or index [-]."""
    if isinstance(model, str):
        if model not in MODEL_LEVELS:
            raise ValueError(f"model: unknown level {model!r} (expected one of {', '.join(MODEL_LEVELS)})")
        return MODEL_LEVELS[model]
    if model not in MODEL_LEVELS.values():
        raise ValueError(f"model: unknown level index {model!r}")
    return int(model)


def _check(name: str, value: float, ok: bool, problem: str) -> None:
    if not (math.isfinite(float(value)) and ok):
        raise ValueError(f"{name}: {problem}, got {value!r}")


def make_unit(
    fluid: FluidParams,
    *,
    inner_plate_thickness_m: float,
    inner_plate_outer_radius_m: float,
    inner_plate_slot_radius_m: float,
    inner_plate_slot_width_m: float,
    tab_angle_deg: float,
    edge_height_m: float,
    n_tabs: int,
    inner_plate_mass_kg: float,
    coulomb_friction: float,
    n_inner: int,
    outer_plate_inner_radius_m: float,
    outer_plate_mass_kg: float,
    n_outer: int,
    spacer_thickness_m: float,
    spacer_mass_kg: float,
    n_spacers: int,
    fluid_mass_kg: float,
    housing_length_m: float,
    housing_outer_diameter_m: float,
    housing_inner_diameter_m: float,
    area_factor: float,
    hub_outer_diameter_m: float,
    filling_ratio: float,
    housing_mass_kg: float,
    conduction_coefficient_Wpm2K: float,
    convection_coefficient_Wpm2K: float,
    steel_shear_modulus_Pa: float = 1.0e11,
    steel_specific_heat_JpkgK: float = STEEL_SPECIFIC_HEAT_JPKGK,
    steel_linear_expansion_1pK: float = 16.2e-6,
    fill_temp_K: float = T_NOMINAL_K,
    fill_pressure_Pa: float = ATMOSPHERIC_PA,
    vapour_pressure_Pa: float = 0.0,
    ambient_K: float = T_NOMINAL_K,
    contact_film_m: float = 1.0e-6,
    coulomb_smoothing_radps: float = 0.05,
    max_temp_K: float = DEFAULT_MAX_TEMP_K,
    max_pressure_Pa: float = DEFAULT_MAX_PRESSURE_PA,
    centring_lift: bool = False,
    adiabatic_drum: bool = False,
    linear_expansion: bool = True,
    model: int | str = MODEL_FULL,
    shear_law: int = SHEAR_LAW_TUNG_LINDEN,
) -> UnitParams:
    """Build a checked :class:`UnitParams` from appendix A.2 quantities (SI).

    Parameters are the A.2 rows in SI units ([m], [kg], [deg] for the tab angle,
    [W/(m^2 K)], [Pa]); ``filling_ratio`` is a fraction (0, 1).  ``vapour_pressure_Pa``, the
    "effective local vapour pressure of the fluid/air mixture" that limits the suction on side
    2 (eq. 5.58), defaults to 0 Pa: the text lets side 2 drop "below the ambient pressure"
    until the fluid "would flash into vapour" (section 5.4.1), and the vapour pressure of a
    silicone fluid is negligible; the filling pressure (air release at once from a fluid
    saturated with air) is the other reading, selectable here.  ``adiabatic_drum`` adds the
    drum (housing) to the core's thermal mass of the adiabatic level (the reading of eq.
    5.20's symbol list, line 5478; by default the core of the prose, lines 5468-5471:
    plates, spacers and fluid, which the full level's 10 s result confirms); ``linear_expansion`` selects eq. 5.70's ``1 + beta dT`` (default) or
    ``exp(beta dT)``; ``centring_lift`` adds the centring force of
    :func:`awdcli.visco.hump.axial_force` (not in the thesis, off by default);
    ``max_temp_K`` and ``max_pressure_Pa`` are the guard-rail limits.

    Returns
    -------
    UnitParams

    Raises
    ------
    ValueError
        For a non-physical value; the message starts with the field name.
    """
    model = _model_index(model)
    positive = dict(
        inner_plate_thickness_m=inner_plate_thickness_m,
        inner_plate_outer_radius_m=inner_plate_outer_radius_m,
        inner_plate_slot_radius_m=inner_plate_slot_radius_m,
        tab_angle_deg=tab_angle_deg,
        inner_plate_mass_kg=inner_plate_mass_kg,
        outer_plate_inner_radius_m=outer_plate_inner_radius_m,
        outer_plate_mass_kg=outer_plate_mass_kg,
        spacer_thickness_m=spacer_thickness_m,
        fluid_mass_kg=fluid_mass_kg,
        housing_length_m=housing_length_m,
        housing_outer_diameter_m=housing_outer_diameter_m,
        housing_inner_diameter_m=housing_inner_diameter_m,
        area_factor=area_factor,
        housing_mass_kg=housing_mass_kg,
        conduction_coefficient_Wpm2K=conduction_coefficient_Wpm2K,
        convection_coefficient_Wpm2K=convection_coefficient_Wpm2K,
        steel_shear_modulus_Pa=steel_shear_modulus_Pa,
        steel_specific_heat_JpkgK=steel_specific_heat_JpkgK,
        fill_temp_K=fill_temp_K,
        fill_pressure_Pa=fill_pressure_Pa,
        max_temp_K=max_temp_K,
        max_pressure_Pa=max_pressure_Pa,
        contact_film_m=contact_film_m,
        coulomb_smoothing_radps=coulomb_smoothing_radps,
    )
    for name, value in positive.items():
        _check(name, value, value > 0.0, "must be > 0")
    for name, value in dict(
        inner_plate_slot_width_m=inner_plate_slot_width_m,
        edge_height_m=edge_height_m,
        spacer_mass_kg=spacer_mass_kg,
        coulomb_friction=coulomb_friction,
        hub_outer_diameter_m=hub_outer_diameter_m,
        steel_linear_expansion_1pK=steel_linear_expansion_1pK,
        ambient_K=ambient_K,
        vapour_pressure_Pa=vapour_pressure_Pa,
    ).items():
        _check(name, value, value >= 0.0, "must be >= 0")
    for name, value in dict(n_inner=n_inner, n_tabs=n_tabs, n_outer=n_outer).items():
        if int(value) != value or value < 1:
            raise ValueError(f"{name}: must be a positive integer, got {value!r}")
    if n_spacers < 0 or int(n_spacers) != n_spacers:
        raise ValueError(f"n_spacers: must be a non-negative integer, got {n_spacers!r}")
    _check("filling_ratio", filling_ratio, 0.0 < filling_ratio < 1.0, "must be a fraction in (0, 1)")
    _check("area_factor", area_factor, area_factor <= 1.0, "must be in (0, 1]")
    _check(
        "spacer_thickness_m",
        spacer_thickness_m,
        spacer_thickness_m > inner_plate_thickness_m,
        f"must exceed the inner plate thickness {inner_plate_thickness_m!r} m",
    )
    _check(
        "outer_plate_inner_radius_m",
        outer_plate_inner_radius_m,
        outer_plate_inner_radius_m < inner_plate_outer_radius_m,
        f"must be below the inner plate outer radius {inner_plate_outer_radius_m!r} m "
        "(no radial overlap, no shear area)",
    )
    _check(
        "inner_plate_slot_radius_m",
        inner_plate_slot_radius_m,
        inner_plate_slot_radius_m < inner_plate_outer_radius_m,
        "must be below the inner plate outer radius",
    )
    gap = 0.5 * (spacer_thickness_m - inner_plate_thickness_m)
    _check("edge_height_m", edge_height_m, edge_height_m < gap, f"must be below the gap {gap!r} m")
    if shear_law not in (SHEAR_LAW_TUNG_LINDEN, SHEAR_LAW_POWER):
        raise ValueError(f"shear_law: unknown law index {shear_law!r}")

    r_mean = 0.5 * (inner_plate_outer_radius_m + inner_plate_slot_radius_m)
    tab_width = math.radians(tab_angle_deg) * r_mean - inner_plate_slot_width_m
    _check("inner_plate_slot_width_m", tab_width, tab_width > 0.0, "leaves no tab width")
    c_steel = steel_specific_heat_JpkgK
    core_c = (  # eq. 5.20: plates, spacers and fluid
        c_steel * (n_inner * inner_plate_mass_kg + n_outer * outer_plate_mass_kg + n_spacers * spacer_mass_kg)
        + fluid_mass_kg * fluid.specific_heat_JpkgK
    )
    housing_c = c_steel * housing_mass_kg
    d_in, d_out, d_hub, length = (
        housing_inner_diameter_m,
        housing_outer_diameter_m,
        hub_outer_diameter_m,
        housing_length_m,
    )
    area_in = math.pi * d_in * length + 2.0 * 0.25 * math.pi * max(d_in**2 - d_hub**2, 0.0)
    area_out = math.pi * d_out * length + 2.0 * 0.25 * math.pi * d_out**2
    rho_fill = fluid.density_kgpm3 / volume_ratio(fill_temp_K, fluid)
    v_fluid = fluid_mass_kg / rho_fill
    v_void = v_fluid / filling_ratio  # eq. 5.69
    return UnitParams(
        n_inner=int(n_inner),
        r_in_m=float(outer_plate_inner_radius_m),
        r_out_m=float(inner_plate_outer_radius_m),
        gap_m=float(gap),
        area_factor=float(area_factor),
        n_tabs=int(n_tabs),
        r_slot_m=float(inner_plate_slot_radius_m),
        tab_width_m=float(tab_width),
        plate_thickness_m=float(inner_plate_thickness_m),
        edge_height_m=float(edge_height_m),
        coulomb_friction=float(coulomb_friction),
        shear_modulus_Pa=float(steel_shear_modulus_Pa),
        core_heat_capacity_JpK=float(core_c),
        housing_heat_capacity_JpK=float(housing_c),
        conductance_core_housing_WpK=float(conduction_coefficient_Wpm2K * area_in),  # eq. 5.60
        conductance_housing_air_WpK=float(convection_coefficient_Wpm2K * area_out),  # eq. 5.61
        fluid_volume_m3=float(v_fluid),
        void_volume_m3=float(v_void),
        housing_expansion_1pK=float(3.0 * steel_linear_expansion_1pK),  # eq. 5.71: beta_h = 3 alpha
        fill_temp_K=float(fill_temp_K),
        fill_pressure_Pa=float(fill_pressure_Pa),
        vapour_pressure_Pa=float(vapour_pressure_Pa),
        ambient_K=float(ambient_K),
        contact_film_m=float(contact_film_m),
        coulomb_smoothing_radps=float(coulomb_smoothing_radps),
        adiabatic_heat_capacity_JpK=float(core_c + housing_c if adiabatic_drum else core_c),  # eq. 5.20
        linear_expansion=bool(linear_expansion),
        max_temp_K=float(max_temp_K),
        max_pressure_Pa=float(max_pressure_Pa),
        centring_lift=bool(centring_lift),
        model=int(model),
        shear_law=int(shear_law),
        fluid=fluid,
    )


def with_model(p: UnitParams, model: int | str) -> UnitParams:
    """Return ``p`` with another model level (name or ``MODEL_*`` index)."""
    return p._replace(model=_model_index(model))


def from_config(
    device_cfg, fluid_cfg, model: int | str = MODEL_FULL, shift_critical_rate: bool = False, **overrides
) -> UnitParams:
    """Build :class:`UnitParams` from a device and a fluid configuration.

    Parameters
    ----------
    device_cfg : awdcli.config.schemas.device.DeviceConfig
        Validated device (appendix A.2 parts 1, 2, 3, 5; SI fields).
    fluid_cfg : awdcli.config.schemas.fluid.FluidConfig
        Validated fluid (part 4).
    model : int or str
        Model level (``"newtonian"``, ``"isothermal"``, ``"adiabatic"``, ``"full"``).
    shift_critical_rate : bool
        Shift the fluid's critical shear rate with temperature (time-temperature
        superposition, see :mod:`awdcli.visco.rheology`).
    **overrides
        Further keyword arguments of :func:`make_unit` (``ambient_K``,
        ``vapour_pressure_Pa``, ``shear_law`` ...).

    The result is the :class:`UnitParams` of :func:`make_unit`, which raises ValueError
    (message starting with the field name) for a non-physical combination.
    """
    from awdcli.visco.rheology import from_config as fluid_from_config

    d = device_cfg
    ip, op, sp, h, st = d.inner_plate, d.outer_plate, d.spacer, d.housing, d.steel
    kwargs = dict(
        inner_plate_thickness_m=ip.thickness_m,
        inner_plate_outer_radius_m=ip.outer_radius_m,
        inner_plate_slot_radius_m=ip.slot_inner_radius_m,
        inner_plate_slot_width_m=ip.slot_width_m,
        tab_angle_deg=ip.tab_angle_deg,
        edge_height_m=ip.edge_height_m,
        n_tabs=ip.n_tabs,
        inner_plate_mass_kg=ip.mass_kg,
        coulomb_friction=ip.coulomb_friction,
        n_inner=ip.count,
        outer_plate_inner_radius_m=op.inner_radius_m,
        outer_plate_mass_kg=op.mass_kg,
        n_outer=op.count,
        spacer_thickness_m=sp.thickness_m,
        spacer_mass_kg=sp.mass_kg,
        n_spacers=sp.count,
        fluid_mass_kg=d.fluid_mass_kg,
        housing_length_m=h.length_m,
        housing_outer_diameter_m=h.outer_diameter_m,
        housing_inner_diameter_m=h.inner_diameter_m,
        area_factor=h.effective_area_factor,
        hub_outer_diameter_m=h.hub_outer_diameter_m,
        filling_ratio=h.filling_ratio,
        housing_mass_kg=h.mass_kg,
        conduction_coefficient_Wpm2K=h.conduction_coefficient_W_per_m2K,
        convection_coefficient_Wpm2K=h.convection_coefficient_W_per_m2K,
        steel_shear_modulus_Pa=st.shear_modulus_Pa,
        steel_specific_heat_JpkgK=st.specific_heat_J_per_kgK,
        steel_linear_expansion_1pK=st.linear_expansion_per_K,
        max_temp_K=fluid_cfg.max_service_temp_C + 273.15,
        max_pressure_Pa=h.pressure_rating_Pa,
        model=model,
    )
    kwargs.update(overrides)
    return make_unit(fluid_from_config(fluid_cfg, shift_critical_rate=shift_critical_rate), **kwargs)
