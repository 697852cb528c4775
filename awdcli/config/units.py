"""Unit conversion factors from the thesis's units to SI.

Library files may keep the units of the thesis (cm, mm, bar, degrees, rpm, km/h, g/cm^3,
N/cm^k, lb); the schemas convert them once, with these factors, into SI fields.
"""

from __future__ import annotations

import math

MM = 1.0e-3  # [m] per mm
CM = 1.0e-2  # [m] per cm
BAR = 1.0e5  # [Pa] per bar
DEG = math.pi / 180.0  # [rad] per degree
RPM = 2.0 * math.pi / 60.0  # [rad/s] per rpm
KMH = 1.0 / 3.6  # [m/s] per km/h
G_PER_CM3 = 1000.0  # [kg/m^3] per g/cm^3
N_PER_CM2 = 1.0e4  # [Pa] per N/cm^2
N_PER_CM3 = 1.0e6  # [N/m^3] per N/cm^3
LB = 0.45359237  # [kg] per pound (mass)
KN_PER_M = 1000.0  # [N/m] per kN/m
CST = 1.0e-6  # [m^2/s] per centistokes
GRAVITY = 9.80665  # standard gravity [m/s^2]


def per_cm_power_to_per_m_power(value: float, power: float) -> float:
    """Convert a modulus in N/cm^power to N/m^power.

    Parameters
    ----------
    value : float
        Modulus [N/cm^power].
    power : float
        Exponent of the length unit [-] (n+1 for Bekker's kc, n+2 for kphi).

    Returns
    -------
    float
        Modulus [N/m^power]: 1 N/cm^k = 100^k N/m^k.
    """
    return value * 100.0**power


def per_m_power_to_per_cm_power(value: float, power: float) -> float:
    """Convert a modulus in N/m^power to N/cm^power (inverse of :func:`per_cm_power_to_per_m_power`).

    Parameters
    ----------
    value : float
        Modulus [N/m^power].
    power : float
        Exponent of the length unit [-].

    Returns
    -------
    float
        Modulus [N/cm^power].
    """
    return value / 100.0**power


#: Plausible magnitudes [low, high] of quantities given in thesis units in files and on the
#: command line.  A value outside its range is most likely typed in another unit (190000
#: for 1.9 bar, in Pa; 0.38 for a radius of 38 cm, in m) and is rejected with the expected
#: unit named.
PLAUSIBLE_RANGES = {
    "inflation_pressure_bar": (0.2, 10.0, "bar"),
    "tyre_radius_cm": (2.0, 200.0, "cm"),  # from lab and rover wheels up
    "tyre_width_cm": (2.0, 200.0, "cm"),
    "tyre_radius_m": (0.02, 2.0, "m"),
    "tyre_width_m": (0.02, 2.0, "m"),
    "soil_density_g_per_cm3": (0.3, 3.0, "g/cm^3"),
    "bekker_kc_N_per_cm_n1": (0.0, 1.0e4, "N/cm^(n+1)"),
    "bekker_kphi_N_per_cm_n2": (0.0, 1.0e4, "N/cm^(n+2)"),
    "cohesion_N_per_cm2": (0.0, 100.0, "N/cm^2"),
    # Reece p = (k1 + k2 b)(z/b)^n: k1 = c kc' up to 10 MPa (c below 1 MPa, kc' below a few
    # hundred), k2 = gamma_s kphi' up to 5e5 kN/m^3 (kphi' of soils below about 3e4); a value
    # in Pa or N/m^3 is 1000 times larger
    "reece_k1_kPa": (0.0, 1.0e4, "kPa"),
    "reece_k2_kN_per_m3": (0.0, 5.0e5, "kN/m^3"),
}

#: Largest plausible frictional term kphi z^n of a soil at a sinkage of
#: :data:`KPHI_REFERENCE_SINKAGE_CM` [N/cm^2] (10 MPa; the clays of Wong's tables, e.g.
#: 1555.95 kN/m^(n+2) with n = 0.13, give about 1.2 MPa).  kphi [N/cm^(n+2)] typed from a
#: table in kN/m^(n+2) is 10^(2n+1) times too large (1585 for n = 1.1, 18 for n = 0.13),
#: which a fixed bound on the number cannot catch for every n; a bound on the pressure it
#: gives can.
KPHI_PRESSURE_MAX_N_PER_CM2 = 1000.0
KPHI_REFERENCE_SINKAGE_CM = 10.0


def check_plausible_kphi(kphi_N_per_cm_n2: float, n: float) -> None:
    """Raise ``ValueError`` naming the expected unit when Bekker's kphi [N/cm^(n+2)] with the
    exponent ``n`` [-] gives a frictional pressure kphi z^n above
    :data:`KPHI_PRESSURE_MAX_N_PER_CM2` at the sinkage :data:`KPHI_REFERENCE_SINKAGE_CM`; the
    message gives the value read in kN/m^(n+2), the unit of Wong's tables."""
    check_plausible(kphi_N_per_cm_n2, "bekker_kphi_N_per_cm_n2")
    p = kphi_N_per_cm_n2 * KPHI_REFERENCE_SINKAGE_CM ** n  # N/cm^2
    if p > KPHI_PRESSURE_MAX_N_PER_CM2:
        as_kn = kphi_N_per_cm_n2 * 1.0e3 / 100.0 ** (n + 2.0)
        raise ValueError(
            f"{kphi_N_per_cm_n2:g} N/cm^(n+2) with n = {n:g} gives kphi z^n = {p / 100.0:.3g} "
            f"MPa at z = {KPHI_REFERENCE_SINKAGE_CM:g} cm, not plausible for a soil (at most "
            f"{KPHI_PRESSURE_MAX_N_PER_CM2 / 100.0:g} MPa): expected N/cm^(n+2); if it is in "
            f"kN/m^(n+2) (as in Wong's tables) it is {as_kn:.4g} N/cm^(n+2)")


def check_plausible(value: float, quantity: str) -> None:
    """Raise ``ValueError`` naming the expected unit when ``value`` lies outside the plausible
    range of ``quantity`` (a key of :data:`PLAUSIBLE_RANGES`)."""
    low, high, unit = PLAUSIBLE_RANGES[quantity]
    if not (low <= value <= high):
        raise ValueError(f"{value:g} is not a plausible value in {unit}: expected "
                         f"{low:g}-{high:g} {unit} (is it given in another unit?)")


#: Units a value may be written in: name -> (dimension, factor to SI).
UNITS: dict[str, tuple[str, float]] = {
    "m": ("length", 1.0), "cm": ("length", CM), "mm": ("length", MM),
    "Pa": ("pressure", 1.0), "kPa": ("pressure", 1.0e3), "MPa": ("pressure", 1.0e6),
    "bar": ("pressure", BAR), "N/cm^2": ("pressure", N_PER_CM2),
    "N/m^3": ("stiffness", 1.0), "kN/m^3": ("stiffness", 1.0e3), "MN/m^3": ("stiffness", 1.0e6),
    "N/cm^3": ("stiffness", N_PER_CM3),
    "rad": ("angle", 1.0), "deg": ("angle", DEG),
    "kg": ("mass", 1.0), "t": ("mass", 1000.0),
    "N": ("force", 1.0), "kN": ("force", 1.0e3),
    "m/s": ("speed", 1.0), "km/h": ("speed", KMH),
    "kg/m^3": ("density", 1.0), "g/cm^3": ("density", G_PER_CM3),
    "-": ("ratio", 1.0), "%": ("ratio", 0.01),
}

#: Field-name suffixes and the unit they declare (longest suffixes first).
FIELD_SUFFIX_UNITS: tuple[tuple[str, str], ...] = (
    ("_g_per_cm3", "g/cm^3"), ("_N_per_cm2", "N/cm^2"), ("_N_per_cm3", "N/cm^3"),
    ("_kmh", "km/h"), ("_mps", "m/s"), ("_kPa", "kPa"), ("_bar", "bar"), ("_Pa", "Pa"),
    ("_deg", "deg"), ("_rad", "rad"), ("_mm", "mm"), ("_cm", "cm"), ("_kg", "kg"),
    ("_pct", "%"), ("_kN", "kN"), ("_N", "N"), ("_m", "m"),
)


def field_unit(name: str) -> str | None:
    """The unit a field declares by its name (``'cohesion_N_per_cm2' -> 'N/cm^2'``), or None.

    Parameters
    ----------
    name : str
        Field name or dotted path (its last segment counts).
    """
    last = name.rsplit(".", 1)[-1]
    for suffix, unit in FIELD_SUFFIX_UNITS:
        if last.endswith(suffix):
            # '_Ns_per_m' is not metres: a unit after '_per' is a denominator
            return None if last[: -len(suffix)].endswith("_per") else unit
    return None


def convert(value: float, from_unit: str, to_unit: str) -> float:
    """``value`` [from_unit] expressed in ``to_unit``.

    Raises
    ------
    ValueError
        For an unknown unit or units of different dimensions.
    """
    for u in (from_unit, to_unit):
        if u not in UNITS:
            raise ValueError(f"unknown unit {u!r} (known: {', '.join(UNITS)})")
    (dim_a, fa), (dim_b, fb) = UNITS[from_unit], UNITS[to_unit]
    if dim_a != dim_b:
        raise ValueError(f"cannot convert {from_unit} ({dim_a}) to {to_unit} ({dim_b})")
    return value * fa / fb
