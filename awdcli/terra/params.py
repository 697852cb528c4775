"""Parameter sets of the tyre-soil model (SI, NamedTuples for compiled code).

``SoilParams`` and ``TyreParams`` hold one soil and one tyre; ``TerraOptions`` the model
options.  ``soil_from_config`` / ``tyre_from_config`` / ``options_from_config`` build them
from the pydantic configuration (:mod:`awdcli.config`).

The four AS2TM soil coefficients of appendix A.3 (the thesis gives no equation for them):

* ``compaction_capability`` [-] (clay 1.0, loam 0.9, sand 0.4) is used: the fraction of
  the peak ground pressure of a pass that the rut keeps as pre-compaction pressure for the
  next wheel (multi-pass, eq. 3.20-3.21, 3.31); 1.0 keeps all of it, a loose sand (0.4)
  partly flows back.
* ``rolling_resistance_correction`` [-] (0.078, 0.144, 0.230) is declared data, applied
  only when the soil file sets ``rolling_resistance_correction_mode: additive``: then
  ``F_Rc = c_rr F_z`` is added to the external rolling resistance (losses the compaction
  integral does not capture: bulldozing, soil flow).  Not applied by default: with it the
  rigid 4x4's motion efficiency (eq. 6.32) is 0.69 on clay and 0.48 on loam where the thesis
  states 0.90 and 0.756, and the vehicle cannot hold 40 km/h on sand where the thesis drives
  its step steer and lane change at 60 km/h; without it the model gives 0.895 and 0.717 and
  reaches 95 km/h on sand (docs/soils.md).  Here the soil tuple carries the coefficient in
  effect (0 when not applied).
* Both (the correction when applied) are used by the elastic-tyre and rigid-wheel models, not by the Wong-Reece option
  (``TerraOptions.wong_reece``), which reproduces the classical rigid-wheel analysis on
  virgin soil and leaves no pre-compaction in its rut.
* ``slippery_coefficient`` [-] and ``shearing_offset_m`` [m] are carried as declared data
  and not used by any equation.  Read as an adhesion reduction (0.8 on sand) and as a
  shear displacement taken up before shear builds (5 cm on sand), they would leave the
  reference tyre on dry sand with a negative net tractive force at every slip below 0.3,
  contradicting the "relatively good shear strength" of dry sand in ch. 4.4.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from awdcli.kernels import kernel_inline
from awdcli.terra.soil import (SHEAR_JANOSI_HANAMOTO, SHEAR_WONG_HUMPED, SINKAGE_BEKKER,
                               SINKAGE_REECE, sinkage_modulus)


class SoilParams(NamedTuple):
    """One soil [SI]."""

    n: float                    #: sinkage exponent [-]
    kc: float                   #: cohesive modulus [N/m^(n+1)]
    kphi: float                 #: frictional modulus [N/m^(n+2)]
    c: float                    #: cohesion [Pa]
    phi: float                  #: internal friction angle [rad]
    k_shear: float              #: Janosi-Hanamoto shear deformation modulus K [m]
    cb: float                   #: elastic soil stiffness C_B [N/m^3]
    damping: float              #: soil damping coefficient b [N s/m] (eq. 4.20)
    shear_law: int = SHEAR_JANOSI_HANAMOTO  #: 0 Janosi-Hanamoto (3.9), 1 Wong humped (3.10)
    kr: float = 0.5             #: residual/peak shear ratio K_r of eq. 3.10 [-]
    kw: float = 0.025           #: displacement at peak shear K_w of eq. 3.10 [m]
    compaction_capability: float = 1.0  #: share of the peak pressure the rut keeps [-]
    slippery_coefficient: float = 0.0   #: declared data, not applied [-]
    rolling_resistance_correction: float = 0.0  #: extra rolling resistance F_Rc / F_z [-]
    shearing_offset: float = 0.0  #: declared data, not applied [m]
    density: float = 2000.0     #: bulk density [kg/m^3]
    sinkage_law: int = SINKAGE_BEKKER  #: 0 Bekker (eq. 3.1), 1 Reece (k1 + k2 b)(z/b)^n
    k1: float = 0.0             #: Reece k1 [Pa] (law 1)
    k2: float = 0.0             #: Reece k2 [N/m^3] (law 1)


class TyreParams(NamedTuple):
    """One tyre [SI]."""

    radius: float               #: free (unloaded) radius R [m]
    width: float                #: contact width b [m]
    rolling_radius: float       #: dynamic rolling radius r_d [m]
    inflation_pressure: float   #: inflation pressure [Pa]
    a1: float = 10e3            #: carcass stiffness at zero pressure [N/m] (see tyre_law)
    a2: float = 0.040           #: rim-bottoming deflection [m]
    b1: float = 250e3           #: air stiffness at the maximum pressure [N/m]
    b2: float = 3000e3          #: bottoming stiffness [N/m]
    b3: float = 0.23            #: pressure exponent [-]
    max_pressure: float = 4e5   #: maximum inflation pressure p_max [Pa]
    profile_factor: float = 0.85  #: positive (lug) share of the tread eps_p [-]
    lug_height: float = 0.01    #: profile depth h_L [m]
    mu: float = 0.9             #: tyre-soil friction coefficient (eq. 3.51) [-]
    internal_rr_factor: float = 0.2  #: flexing loss factor k_i: F_Ri = k_i Fz f / R [-]
    inertia: float = 1.0        #: spin inertia [kg m^2] (used by the vehicle, not here)


#: Warm-start slots of the position-driven equilibrium (:data:`TerraOptions.warm`, one row per
#: wheel): ``WARM_ON`` 1 while the caller allows warm starts, ``WARM_VALID`` 1 when the row
#: holds a solution, ``WARM_S`` its sinkage below the rut bottom [m], ``WARM_SLOPE`` the
#: slope d(soil force - tyre force)/d(sinkage) there [N/m].
WARM_ON = 0
WARM_VALID = 1
WARM_S = 2
WARM_SLOPE = 3
N_WARM = 4
#: Rows of :data:`TerraOptions.warm` made by :func:`make_options` (the four wheels).
N_WARM_SLOTS = 4
#: default regulariser delta of the slip sinkage, eq. 3.48 (keeps z_s finite at |i| = 1) [-]
SLIP_SINKAGE_DELTA = 0.25
#: default width of the rigid/elastic blend in ln(p_rig / (p_i + p_c)): the weight goes from
#: rigid to elastic while the pressure ratio grows from 0.95 to 1.05 [-]
MODE_BAND = 0.1


#: The contact's work space (``TerraOptions.scratch``): its scalars, and the values stored for
#: each Gauss node of the loading and the elastic zone (:mod:`awdcli.terra.contact`).
N_CONTACT_SCALARS = 7
N_CONTACT_NODE_VALUES = 5


@kernel_inline
def contact_scratch_size(n_nodes, n_nodes_el):
    """Length of ``TerraOptions.scratch`` that stores the node values of ``n_nodes`` loading-zone
    and ``n_nodes_el`` elastic-zone Gauss points (a shorter one makes the contact recompute
    them)."""
    return N_CONTACT_SCALARS + N_CONTACT_NODE_VALUES * (n_nodes + n_nodes_el)


class TerraOptions(NamedTuple):
    """Model options.

    ``warm`` is scratch, not an option: one row of warm-start slots per wheel (``WARM_*``)
    for :func:`awdcli.terra.contact.wheel_position_warm`.  :func:`make_options` gives every
    options tuple its own rows; warm starts stay off until a caller switches them on
    (:func:`awdcli.terra.contact.warm_start`).  ``scratch`` is the work space of one wheel's
    evaluation (its values mean nothing between calls); :func:`make_options` sizes it for the
    nodes, the default (one array shared by tuples built without it) holds only the scalars,
    with which the contact recomputes its node values instead of storing them.
    """

    rigid: bool = False         #: rigid wheel (3.11-3.16) instead of the elastic tyre
    wong_reece: bool = False    #: Wong-Reece pressure distribution (rigid wheel only)
    c1: float = 0.43            #: theta_m = (c1 + c2 i) theta_1 (Wong-Reece, sand) [-]
    c2: float = 0.32            #: slip coefficient of theta_m [-]
    multipass: bool = True      #: use the rut state of the wheel ahead (rut integrated directly, not eq. 3.49-3.50)
    slip_sinkage: bool = True   #: slip sinkage (3.48)
    v_eps: float = 0.05         #: speed regularisation at standstill [m/s]
    nodes: np.ndarray = np.zeros(0)    #: Gauss-Legendre nodes on [0, 1]
    weights: np.ndarray = np.zeros(0)  #: Gauss-Legendre weights on [0, 1]
    warm: np.ndarray = np.zeros((0, N_WARM))  #: warm-start scratch, one row per wheel
    rebound: bool = True        #: elastic rebound behind the bottom (eq. 3.19, 3.27-3.28); False: the contact ends at bottom dead centre (the thesis's rigid wheel, eq. 3.11)
    slip_sinkage_delta: float = SLIP_SINKAGE_DELTA  #: regulariser delta of eq. 3.48 [-]
    mode_switch: bool = False   #: rigid/elastic switch of 3.2.3 (blended, :mod:`awdcli.terra.tyre_mode`)
    mode_band: float = MODE_BAND  #: width of the mode blend in ln(p_rig / (p_i + p_c)) [-]
    curved_contact: bool = False  #: curved-contact correction of the tyre reaction (3.2.3.2)
    nodes_el: np.ndarray = np.zeros(0)    #: Gauss-Legendre nodes on [0, 1] of the elastic zone behind the bottom
    weights_el: np.ndarray = np.zeros(0)  #: their weights [-]
    scratch: np.ndarray = np.zeros(N_CONTACT_SCALARS)  #: work space of the contact


def gauss_nodes(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on the unit interval (``n`` points, both [-])."""
    if n < 2:
        raise ValueError("quadrature needs at least 2 points")
    x, w = np.polynomial.legendre.leggauss(int(n))
    return np.ascontiguousarray(0.5 * (x + 1.0)), np.ascontiguousarray(0.5 * w)


def make_options(rigid: bool = False, wong_reece: bool = False, c1: float = 0.43,
                 c2: float = 0.32, multipass: bool = True, slip_sinkage: bool = True,
                 v_eps: float = 0.05, quadrature_points: int = 12, rebound: bool = True,
                 slip_sinkage_delta: float = SLIP_SINKAGE_DELTA, mode_switch: bool = False,
                 mode_band: float = MODE_BAND, curved_contact: bool = False,
                 elastic_quadrature_points: int | None = None) -> TerraOptions:
    """Build :class:`TerraOptions` with ``quadrature_points`` Gauss points in the loading zone
    (entry to bottom; also the Wong-Reece contact) and ``elastic_quadrature_points`` in the
    elastic zone behind the bottom (None: as many as in the loading zone).

    The default 12 + 12 points keep every force of a wheel within 0.035 % of its load and its
    sinkage within 0.02 mm of a 64 + 64-point quadrature on the library soils (loads 2-12 kN,
    slips -0.3 to 0.9, ruts, slip angles; ``tests/test_terra_quadrature.py``). Fewer points
    make the contact cheaper (10 + 6: two thirds of the node work, forces within 0.07 %) but
    move the handling results more than the forces suggest: the yaw-rate gain of a ramp
    steer on clay by 0.27 % with 6 points behind the bottom (docs/model.md, section 3).

    ``c1``, ``c2`` [-] the Wong-Reece coefficients of theta_m = (c1 + c2 i) theta_1;
    ``v_eps`` [m/s] the speed regularisation at standstill; ``rebound`` False ends the
    contact at bottom dead centre (no elastic zone behind it; with ``rigid`` the thesis's
    rigid wheel of eq. 3.11); ``slip_sinkage_delta`` [-] the regulariser of eq. 3.48
    (``z_s = (1 - eps_p) h_L |i| / (1 - |i| + delta)``, > 0); ``mode_switch`` the
    rigid/elastic switch of 3.2.3 for the elastic tyre, blended over ``mode_band`` [-] (> 0)
    in ln(p_rig / (p_i + p_c)); ``curved_contact`` the curved-contact correction of the tyre
    reaction (both :mod:`awdcli.terra.tyre_mode`).
    """
    if not (mode_band > 0.0 and math.isfinite(mode_band)):
        raise ValueError(f"mode_band must be > 0, got {mode_band}")
    if not (slip_sinkage_delta > 0.0 and math.isfinite(slip_sinkage_delta)):
        raise ValueError(f"slip_sinkage_delta must be > 0, got {slip_sinkage_delta}")
    for name, val in (("c1", c1), ("c2", c2)):
        if not (0.0 <= val <= 1.0):
            raise ValueError(f"{name} must lie in [0, 1], got {val}")
    x, w = gauss_nodes(quadrature_points)
    xe, we = gauss_nodes(quadrature_points if elastic_quadrature_points is None
                         else elastic_quadrature_points)
    return TerraOptions(rigid=bool(rigid), wong_reece=bool(wong_reece), c1=float(c1),
                        c2=float(c2), multipass=bool(multipass), slip_sinkage=bool(slip_sinkage),
                        v_eps=float(v_eps), nodes=x, weights=w,
                        warm=np.zeros((N_WARM_SLOTS, N_WARM)), rebound=bool(rebound),
                        slip_sinkage_delta=float(slip_sinkage_delta),
                        mode_switch=bool(mode_switch), mode_band=float(mode_band),
                        curved_contact=bool(curved_contact), nodes_el=xe, weights_el=we,
                        scratch=np.zeros(contact_scratch_size(x.size, xe.size)))


# --------------------------------------------------------------------------- from_config

def soil_from_config(soil: Any) -> SoilParams:
    """Build :class:`SoilParams` [SI] from a :class:`awdcli.config.schemas.soil.SoilConfig`.

    The humped-law constants default to ``K_w = K`` [m] and ``K_r = 0.5`` [-] when the soil
    file does not give them (they are used only with ``shear_law: wong``).  A soil with
    ``pressure_sinkage_law: reece`` carries ``k1`` [Pa] and ``k2`` [N/m^3] (``kc = kphi = 0``).
    """
    law = SHEAR_WONG_HUMPED if soil.shear_law == "wong" else SHEAR_JANOSI_HANAMOTO
    k_shear = float(soil.shear_modulus_m)
    kw = soil.wong_K_w_m if soil.wong_K_w_m is not None else k_shear
    kr = soil.wong_K_r if soil.wong_K_r is not None else 0.5
    reece = getattr(soil, "pressure_sinkage_law", "bekker") == "reece"
    return SoilParams(
        n=float(soil.n),
        kc=0.0 if reece else float(soil.kc_SI),
        kphi=0.0 if reece else float(soil.kphi_SI),
        c=float(soil.cohesion_Pa),
        phi=float(soil.friction_angle_rad),
        k_shear=k_shear,
        cb=float(soil.stiffness_N_per_m3),
        damping=float(soil.damping_Ns_per_m),
        shear_law=law,
        kr=float(kr),
        kw=float(kw),
        compaction_capability=float(soil.compaction_capability),
        slippery_coefficient=float(soil.slippery_coefficient),
        rolling_resistance_correction=(float(soil.rolling_resistance_correction)
                                       if soil.rolling_resistance_correction_mode == "additive" else 0.0),
        shearing_offset=float(soil.shearing_offset_m),
        density=float(soil.density_kg_per_m3),
        sinkage_law=SINKAGE_REECE if reece else SINKAGE_BEKKER,
        k1=float(soil.reece_k1_Pa) if reece else 0.0,
        k2=float(soil.reece_k2_N_per_m3) if reece else 0.0,
    )


def tyre_from_config(tyre: Any, axle: str = "front",
                     inflation_pressure_pa: float | None = None) -> TyreParams:
    """Build :class:`TyreParams` from a :class:`awdcli.config.schemas.vehicle.TyreConfig`.

    ``axle`` (``"front"``/``"rear"``) picks the inflation pressure; ``inflation_pressure_pa``
    [Pa] overrides it.
    """
    if axle not in ("front", "rear"):
        raise ValueError(f"axle must be 'front' or 'rear', got {axle!r}")
    p = inflation_pressure_pa
    if p is None:
        p = getattr(tyre, f"inflation_pressure_{axle}_Pa")
    return TyreParams(
        radius=float(tyre.free_radius_m),
        width=float(tyre.contact_width_m),
        rolling_radius=float(tyre.dynamic_radius_m),
        inflation_pressure=float(p),
        a1=float(tyre.carcass_stiffness_N_per_m),
        a2=float(tyre.bottoming_deflection_m),
        b1=float(tyre.air_stiffness_N_per_m),
        b2=float(tyre.bottoming_stiffness_N_per_m),
        b3=float(tyre.b3),
        max_pressure=float(tyre.max_pressure_Pa),
        profile_factor=float(tyre.profile_factor),
        lug_height=float(tyre.profile_depth_m),
        mu=float(tyre.grip_coefficient),
        inertia=float(tyre.wheel_inertia_kgm2),
    )


def options_from_config(block: Any = None, **overrides: Any) -> TerraOptions:
    """Build :class:`TerraOptions` from an optional configuration block plus overrides.

    ``block`` may be any object or dict with some of the :func:`make_options` argument names
    (units as there: ``v_eps`` [m/s], ``c1``, ``c2`` [-]).
    """
    kw: dict[str, Any] = {}
    if block is not None:
        for name in ("rigid", "wong_reece", "c1", "c2", "multipass", "slip_sinkage", "v_eps",
                     "quadrature_points", "rebound", "slip_sinkage_delta", "mode_switch",
                     "mode_band", "curved_contact", "elastic_quadrature_points"):
            val = block.get(name) if isinstance(block, dict) else getattr(block, name, None)
            if val is not None:
                kw[name] = val
    kw.update(overrides)
    return make_options(**kw)


def soil_modulus(soil: SoilParams, width: float) -> float:
    """Modulus k [N/m^(n+2)] of p = k z^n of ``soil`` under a tyre of width ``width`` [m]
    (eq. 3.1 or Reece's law, :func:`awdcli.terra.soil.sinkage_modulus`)."""
    return float(sinkage_modulus(float(width), int(soil.sinkage_law), soil.kc, soil.kphi,
                                 soil.k1, soil.k2, soil.n))
