"""Parameter set of the vehicle body, suspension and steering (thesis appendix A.1.2-A.1.7).

Everything is SI and in ISO 8855 vehicle axes (x forward, y left, z up) with the wheel order
FL, FR, RL, RR.  ``make_params`` builds the tuple from plain SI numbers; ``from_config`` reads
a vehicle configuration (``awdcli.config.VehicleConfig``).

Readings of the appendix
------------------------
* Mass: the gross mass (2950 kg) and the axle loads (1200 / 1750 kg, 40:60) are kept; the
  unsprung masses of A.1.4 (218.82 kg front, 211.25 kg rear) are read per axle, i.e. half of
  each per wheel, and the sprung mass is the remainder (2950 - 430.07 = 2519.93 kg).  The
  sprung mass carries the rest of each axle load, so its centre of gravity lies
  ``a_s = L * (rear axle load - rear unsprung) / sprung mass`` behind the front axle.  The
  static corner loads then add up to the weight with the 40:60 split.
* Products of inertia: the vehicle configuration gives them in ISO body axes and
  ``from_config`` uses them as given.  The thesis works in SAE J670e axes (x forward,
  y right, z down); :func:`sae_products_to_iso` converts values known to be in those axes
  (the sign of ``Ixy`` and ``Ixz`` flips, ``Iyz`` stays).  The inertia tensor is
  ``J = [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]`` with
  ``Ixy = int(x y dm)`` etc. (eq. 3.80), which gives eq. 4.4-4.6 for ``Ixy = Iyz = 0``.
* Roll centres (A.1.4, 394.42 mm front, 372.53 mm rear): the lateral tyre force (its body-y
  component) reaches the sprung mass at the roll-centre height of its axle (Panhard rod /
  A-frame of the live axles); the couple between the hub height and the roll centre loads
  the axle's two unsprung masses vertically, +/- couple / track.  Longitudinal forces act at
  the hub as in eq. 4.42-4.45.  ``lateral_at_roll_centre=False`` gives the thesis's own
  reading (every tyre force at the hub, eq. 4.38-4.41).
* Horizontal inertia of the unsprung masses: eq. 4.7-4.8 accelerate the sprung mass only.
  The axles are carried horizontally by their links, so with ``carry_unsprung=True`` (the
  default) each unsprung mass moves with its body attachment point in the road plane and
  its inertia enters the body equations (:mod:`awdcli.vehicle.chassis`): the whole 2950 kg
  accelerates, and the axles add to the yaw inertia.  ``carry_unsprung=False`` is the
  thesis's sprung-only form.
* Design (static) position: the sprung CG at ``cg_height_m`` (A.1.3: 0.98277 m) above the
  ground and the hubs at the unsprung CG heights of A.1.4; the spring preload equals the
  static sprung corner load, so the spring deflection from its free length is load / rate.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from awdcli.errors import InputError

G_MPS2 = 9.80665
"""Standard gravity [m/s^2]."""


class VehicleParams(NamedTuple):
    """Vehicle body, suspension and steering parameters (SI, ISO axes, wheels FL, FR, RL, RR).

    Attributes
    ----------
    g_mps2 : gravity [m/s^2]
    sprung_mass_kg : sprung mass [kg]
    inertia_kgm2 : (9,) inertia tensor of the sprung mass about its CG, body axes, row-major
        [kg m^2]
    inertia_inv : (9,) inverse of ``inertia_kgm2`` [1/(kg m^2)]
    wheelbase_m : [m]
    a_m, b_m : sprung CG to front / rear axle, horizontal [m]
    track_front_m, track_rear_m : [m]
    cg_height_m : sprung CG height above the ground at the design position [m]
    corner_x_m, corner_y_m, corner_z_m : (4,) hub attachment points relative to the sprung
        CG in body axes at the design position [m]
    hub_height_m : (4,) hub height above the ground at the design position [m]
    roll_centre_z_m : (4,) roll-centre height of each wheel's axle relative to the sprung CG,
        body axes [m]
    unsprung_mass_kg : (4,) per wheel [kg]
    spring_rate_Npm : (4,) [N/m]
    spring_preload_N : (4,) spring force at the design position [N]
    damper_front_v_mps, damper_front_F_N : damper table, compression speed [m/s] against the
        force pushing body and wheel apart [N] (piecewise linear, end slopes extrapolated)
    damper_rear_v_mps, damper_rear_F_N : the same for the rear axle
    air_density_kgpm3 : [kg/m^3]
    drag_coefficient : [-]
    frontal_area_m2 : [m^2]
    ackermann_proportion : proportion of Ackermann P_A of eq. 4.76 [-]
    max_steer_rad : steering lock: the largest road-wheel angle (the inner wheel's) [rad]
    lateral_at_roll_centre : apply lateral forces at the roll centres (see module docstring)
    carry_unsprung : add the unsprung masses' road-plane inertia to the body (module docstring)
    scratch : (N_SCRATCH,) work space of the chassis kernels (the ``SCRATCH_*`` offsets; its
        values mean nothing between calls)
    """

    g_mps2: float
    sprung_mass_kg: float
    inertia_kgm2: np.ndarray
    inertia_inv: np.ndarray
    wheelbase_m: float
    a_m: float
    b_m: float
    track_front_m: float
    track_rear_m: float
    cg_height_m: float
    corner_x_m: np.ndarray
    corner_y_m: np.ndarray
    corner_z_m: np.ndarray
    hub_height_m: np.ndarray
    roll_centre_z_m: np.ndarray
    unsprung_mass_kg: np.ndarray
    spring_rate_Npm: np.ndarray
    spring_preload_N: np.ndarray
    damper_front_v_mps: np.ndarray
    damper_front_F_N: np.ndarray
    damper_rear_v_mps: np.ndarray
    damper_rear_F_N: np.ndarray
    air_density_kgpm3: float
    drag_coefficient: float
    frontal_area_m2: float
    ackermann_proportion: float
    max_steer_rad: float
    lateral_at_roll_centre: bool
    carry_unsprung: bool
    scratch: np.ndarray


#: Offsets into ``VehicleParams.scratch``: the views of each chassis kernel
#: (:mod:`awdcli.vehicle.chassis`), disjoint so that a kernel may call another.
SCRATCH_CARRIED = 0  # carried_body_accelerations: 6x6 system, 3x3 projector, 2 x 3x6
SCRATCH_LOADED = SCRATCH_CARRIED + 87  # chassis_derivatives_loaded: R and the corner loads
SCRATCH_KINEMATICS = SCRATCH_LOADED + 51  # chassis_hub_kinematics: R
SCRATCH_ENERGY = SCRATCH_KINEMATICS + 9  # chassis_energy: R, Z, dZ
SCRATCH_PLAIN = SCRATCH_ENERGY + 17  # chassis_derivatives: no axle torque, no extra load
N_SCRATCH = SCRATCH_PLAIN + 7


def inertia_tensor(ixx: float, iyy: float, izz: float, ixy: float, ixz: float, iyz: float) -> np.ndarray:
    """Inertia tensor from moments and products of inertia (eq. 3.80), ISO body axes.

    Parameters
    ----------
    ixx, iyy, izz : moments of inertia [kg m^2]
    ixy, ixz, iyz : products of inertia ``int(x y dm)`` etc. in ISO axes [kg m^2]

    Returns
    -------
    (3, 3) array [kg m^2]
    """
    return np.array(
        [[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]], dtype=np.float64
    )


def sae_products_to_iso(ixy: float, ixz: float, iyz: float) -> tuple[float, float, float]:
    """Products of inertia from SAE J670e axes (y right, z down) to ISO 8855 axes [kg m^2]."""
    return -ixy, -ixz, iyz


def _table(v: Any, f: Any, name: str) -> tuple[np.ndarray, np.ndarray]:
    v = np.asarray(v, dtype=np.float64).ravel()
    f = np.asarray(f, dtype=np.float64).ravel()
    if v.size < 2 or v.size != f.size:
        raise InputError("damper table needs at least two (velocity, force) points of equal count", field=name)
    if not np.all(np.diff(v) > 0):
        raise InputError("damper table velocities must increase strictly", field=name)
    if not (np.all(np.isfinite(v)) and np.all(np.isfinite(f))):
        raise InputError("damper table values must be finite", field=name)
    return v, f


def make_params(
    *,
    total_mass_kg: float,
    front_axle_load_kg: float,
    rear_axle_load_kg: float,
    wheelbase_m: float,
    track_front_m: float,
    track_rear_m: float,
    cg_height_m: float,
    ixx_kgm2: float,
    iyy_kgm2: float,
    izz_kgm2: float,
    ixy_kgm2: float = 0.0,
    ixz_kgm2: float = 0.0,
    iyz_kgm2: float = 0.0,
    unsprung_front_axle_kg: float,
    unsprung_rear_axle_kg: float,
    hub_height_front_m: float,
    hub_height_rear_m: float,
    roll_centre_front_m: float,
    roll_centre_rear_m: float,
    spring_rate_front_Npm: float,
    spring_rate_rear_Npm: float,
    damper_front: tuple[Any, Any],
    damper_rear: tuple[Any, Any],
    air_density_kgpm3: float,
    drag_coefficient: float,
    frontal_area_m2: float,
    ackermann_proportion: float,
    max_steer_rad: float,
    lateral_at_roll_centre: bool = True,
    carry_unsprung: bool = True,
    g_mps2: float = G_MPS2,
) -> VehicleParams:
    """Build :class:`VehicleParams` from SI values (products of inertia in ISO axes).

    The sprung mass is ``total - unsprung front axle - unsprung rear axle``; its CG sits
    where the sprung part of the axle loads puts it (module docstring).  Parameters are in
    [kg], [m], [kg m^2], [N/m], [kg/m^3], [m^2], [rad]; damper tables are
    ``(velocity [m/s], force [N])`` pairs with compression positive.

    Raises
    ------
    InputError
        For masses, lengths or rates that are not positive, axle loads that do not add up to
        the total mass, a sprung mass that is not positive, or a bad damper table.
    """
    positive = {
        "total_mass_kg": total_mass_kg, "wheelbase_m": wheelbase_m, "track_front_m": track_front_m,
        "track_rear_m": track_rear_m, "cg_height_m": cg_height_m, "ixx_kgm2": ixx_kgm2,
        "iyy_kgm2": iyy_kgm2, "izz_kgm2": izz_kgm2, "unsprung_front_axle_kg": unsprung_front_axle_kg,
        "unsprung_rear_axle_kg": unsprung_rear_axle_kg, "hub_height_front_m": hub_height_front_m,
        "hub_height_rear_m": hub_height_rear_m, "spring_rate_front_Npm": spring_rate_front_Npm,
        "spring_rate_rear_Npm": spring_rate_rear_Npm, "front_axle_load_kg": front_axle_load_kg,
        "rear_axle_load_kg": rear_axle_load_kg, "max_steer_rad": max_steer_rad,
    }
    for name, val in positive.items():
        if not (np.isfinite(val) and val > 0):
            raise InputError(f"must be > 0, got {val}", field=name)
    for name, val in {"air_density_kgpm3": air_density_kgpm3, "drag_coefficient": drag_coefficient,
                      "frontal_area_m2": frontal_area_m2, "ackermann_proportion": ackermann_proportion}.items():
        if not (np.isfinite(val) and val >= 0):
            raise InputError(f"must be >= 0, got {val}", field=name)
    if abs(front_axle_load_kg + rear_axle_load_kg - total_mass_kg) > 1e-6 * total_mass_kg + 1e-9:
        raise InputError(
            f"axle loads {front_axle_load_kg} + {rear_axle_load_kg} kg do not add up to "
            f"the total mass {total_mass_kg} kg",
            field="front_axle_load_kg",
        )
    sprung_front = front_axle_load_kg - unsprung_front_axle_kg
    sprung_rear = rear_axle_load_kg - unsprung_rear_axle_kg
    if sprung_front <= 0 or sprung_rear <= 0:
        raise InputError("unsprung mass exceeds its axle load", field="unsprung_front_axle_kg")
    m_s = sprung_front + sprung_rear
    a = wheelbase_m * sprung_rear / m_s
    b = wheelbase_m - a
    if hub_height_front_m >= cg_height_m or hub_height_rear_m >= cg_height_m:
        raise InputError("hub height must be below the sprung CG height", field="cg_height_m")

    J = inertia_tensor(ixx_kgm2, iyy_kgm2, izz_kgm2, ixy_kgm2, ixz_kgm2, iyz_kgm2)
    if np.any(np.linalg.eigvalsh(J) <= 0):
        raise InputError("inertia tensor is not positive definite", field="ixx_kgm2")
    J_inv = np.linalg.inv(J)

    hub = np.array([hub_height_front_m, hub_height_front_m, hub_height_rear_m, hub_height_rear_m])
    rc = np.array([roll_centre_front_m, roll_centre_front_m, roll_centre_rear_m, roll_centre_rear_m])
    k = np.array([spring_rate_front_Npm] * 2 + [spring_rate_rear_Npm] * 2, dtype=np.float64)
    preload = g_mps2 * np.array([sprung_front / 2, sprung_front / 2, sprung_rear / 2, sprung_rear / 2])
    dfv, dff = _table(*damper_front, "damper_front")
    drv, drf = _table(*damper_rear, "damper_rear")
    return VehicleParams(
        g_mps2=float(g_mps2),
        sprung_mass_kg=float(m_s),
        inertia_kgm2=J.ravel().copy(),
        inertia_inv=J_inv.ravel().copy(),
        wheelbase_m=float(wheelbase_m),
        a_m=float(a),
        b_m=float(b),
        track_front_m=float(track_front_m),
        track_rear_m=float(track_rear_m),
        cg_height_m=float(cg_height_m),
        corner_x_m=np.array([a, a, -b, -b], dtype=np.float64),
        corner_y_m=np.array([track_front_m / 2, -track_front_m / 2, track_rear_m / 2, -track_rear_m / 2]),
        corner_z_m=hub - cg_height_m,
        hub_height_m=hub.astype(np.float64),
        roll_centre_z_m=(rc - cg_height_m).astype(np.float64),
        unsprung_mass_kg=np.array([unsprung_front_axle_kg / 2] * 2 + [unsprung_rear_axle_kg / 2] * 2),
        spring_rate_Npm=k,
        spring_preload_N=preload.astype(np.float64),
        damper_front_v_mps=dfv,
        damper_front_F_N=dff,
        damper_rear_v_mps=drv,
        damper_rear_F_N=drf,
        air_density_kgpm3=float(air_density_kgpm3),
        drag_coefficient=float(drag_coefficient),
        frontal_area_m2=float(frontal_area_m2),
        ackermann_proportion=float(ackermann_proportion),
        max_steer_rad=float(max_steer_rad),
        lateral_at_roll_centre=bool(lateral_at_roll_centre),
        carry_unsprung=bool(carry_unsprung),
        scratch=np.zeros(N_SCRATCH),
    )


def from_config(vehicle_cfg: Any, *, lateral_at_roll_centre: bool = True,
                carry_unsprung: bool = True) -> VehicleParams:
    """Build :class:`VehicleParams` from an ``awdcli.config.VehicleConfig``.

    Uses the SI fields of the configuration: axle loads and unsprung masses per axle
    (``mass``), dimensions, inertia (ISO axes, as the schema documents), C.G. height, spring
    rates, damper tables, unsprung C.G. heights (design hub heights), roll-centre heights,
    aero, Ackermann proportion and lock.

    Parameters
    ----------
    vehicle_cfg : VehicleConfig
    lateral_at_roll_centre, carry_unsprung : see the module docstring

    Returns
    -------
    VehicleParams
    """
    m = vehicle_cfg.mass
    d = vehicle_cfg.dimensions
    i = vehicle_cfg.inertia
    sf = vehicle_cfg.suspension.front
    sr = vehicle_cfg.suspension.rear
    a = vehicle_cfg.aero
    st = vehicle_cfg.steering
    return make_params(
        total_mass_kg=m.front_axle_load_kg + m.rear_axle_load_kg,
        front_axle_load_kg=m.front_axle_load_kg,
        rear_axle_load_kg=m.rear_axle_load_kg,
        wheelbase_m=d.wheelbase_m,
        track_front_m=d.track_front_m,
        track_rear_m=d.track_rear_m,
        cg_height_m=i.cg_height_m,
        ixx_kgm2=i.Ixx_kgm2,
        iyy_kgm2=i.Iyy_kgm2,
        izz_kgm2=i.Izz_kgm2,
        ixy_kgm2=i.Ixy_kgm2,
        ixz_kgm2=i.Ixz_kgm2,
        iyz_kgm2=i.Iyz_kgm2,
        unsprung_front_axle_kg=m.unsprung_mass_front_kg,
        unsprung_rear_axle_kg=m.unsprung_mass_rear_kg,
        hub_height_front_m=sf.unsprung_cg_height_m,
        hub_height_rear_m=sr.unsprung_cg_height_m,
        roll_centre_front_m=sf.roll_centre_height_m,
        roll_centre_rear_m=sr.roll_centre_height_m,
        spring_rate_front_Npm=sf.spring_rate_N_per_m,
        spring_rate_rear_Npm=sr.spring_rate_N_per_m,
        damper_front=(sf.damper.velocity_mps, sf.damper.force_N),
        damper_rear=(sr.damper.velocity_mps, sr.damper.force_N),
        air_density_kgpm3=a.air_density_kg_per_m3,
        drag_coefficient=a.drag_coefficient,
        frontal_area_m2=a.frontal_area_m2,
        ackermann_proportion=st.ackermann_proportion,
        max_steer_rad=st.max_road_wheel_angle_rad,
        lateral_at_roll_centre=lateral_at_roll_centre,
        carry_unsprung=carry_unsprung,
    )
