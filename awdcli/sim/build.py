"""Assembly of a case into the compiled model: parameter tuples, channel layout, initial state.

:func:`build_model` reads a resolved :class:`awdcli.config.CaseConfig` and one manoeuvre
stage and returns a :class:`Model` with the :class:`awdcli.sim.model.SimParams` tuple, the
state names, the channel layout and the initial continuous and discrete states (the chassis
in its design state; :func:`awdcli.sim.run.prepare` then applies the static equilibrium of
:mod:`awdcli.sim.equilibrium`).

Choices documented here:

* hitch point (drawbar pull, 6.2.1: "the drawbar hitch was set at a low level to minimise
  load transfer"): on the vehicle centre line, ``dimensions.hitch_behind_rear_axle_m`` behind
  the rear axle and ``dimensions.hitch_height_m`` above the ground (design position);
* brakes: the brake command times the axle's maximum brake torque, shared equally by the
  axle's two wheels;
* inflation pressures per axle from the vehicle file (front and rear tyres are two
  parameter sets of the tyre model);
* initial state of a moving start: the chassis at equilibrium at the initial speed, wheels
  rolling at ``v / r_d`` (free rolling), the driveline on the constraints of the held gear
  with the clutch stuck and shafts untwisted; a standing start (zero initial speed) has the
  engine at idle and the clutch slipping in the start gear (it sticks when the driver's
  clutch command and the slip allow, :mod:`awdcli.sim.modes`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from awdcli.drivetrain.builder import build_drivetrain
from awdcli.drivetrain.topology import N_ENGINE, N_GB_IN
from awdcli.errors import InputError
from awdcli.sim.driver import N_DRIVER_STATE, initial_driver_state
from awdcli.sim.stage import LAUNCH_ENGAGE_S, Stage
from awdcli.sim import channels as C
from awdcli.sim.model import (
    CONTACT_TERRA,
    DD_CLUTCH_LOCKED,
    DD_DT_GEAR,
    DD_PREV_SLIP,
    IX_DRIVER,
    IX_DT,
    IX_TRAVEL,
    N_DD,
    SimParams,
    _W_DT,
)
from awdcli.terra.params import options_from_config, soil_from_config, tyre_from_config
from awdcli.vehicle.chassis import N_CHASSIS_STATE, design_state
from awdcli.vehicle.params import from_config as vehicle_from_config


_CHASSIS_NAMES = [
    "x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad", "u_mps", "v_mps", "w_mps",
    "p_radps", "q_radps", "r_radps",
    "hub_height_FL_m", "hub_height_FR_m", "hub_height_RL_m", "hub_height_RR_m",
    "hub_speed_FL_mps", "hub_speed_FR_mps", "hub_speed_RL_mps", "hub_speed_RR_mps",
]


@dataclass
class Model:
    """A case ready to integrate.

    Attributes
    ----------
    P : SimParams
    x0 : ndarray, initial continuous state
    dd0 : ndarray, initial discrete state
    state_names : list of str
    spec : channels.ChannelSpec (column names and unit factors)
    n_ch : int, length of a channel row
    stage : Stage
    drivetrain : the built drivetrain (awdcli.drivetrain.builder.Drivetrain)
    """

    P: SimParams
    x0: np.ndarray
    dd0: np.ndarray
    state_names: list
    spec: C.ChannelSpec
    n_ch: int
    stage: Stage
    drivetrain: object
    extra: dict = field(default_factory=dict)


def channel_layout(dt) -> tuple[C.ChannelSpec, list[int]]:
    """Channel layout of the assembled model and the columns kept in the output table."""
    vehicle = C.vehicle_channel_names()
    taken = {n for n, _ in vehicle}
    extra = []
    renamed = set()
    for n in dt.channel_names:
        name = n
        if n in taken:
            name = f"driveline_{n}"
            renamed.add(name)
        extra.append((name, 1.0))
    spec = C.channel_spec(extra)
    keep = list(range(len(spec.names)))
    present = set(getattr(dt, "unit_positions", ()))
    drop = set()
    for j, name in enumerate(spec.names):
        if name.startswith("device_"):
            pos = None
            for p in ("centre", "front", "rear"):
                if f"_{p}_" in name or name.endswith(f"_{p}"):
                    pos = p
            if pos is not None and pos not in present:
                drop.add(j)
        if name in renamed:
            drop.add(j)
    keep = [j for j in keep if j not in drop]
    return spec, keep


def build_model(case, stage: Stage, *, contact: int = CONTACT_TERRA, contact_k_Npm=None,
                vehicle_params=None) -> Model:
    """Assemble the compiled model of one case and manoeuvre stage.

    Parameters
    ----------
    case : CaseConfig
        Resolved case.
    stage : Stage
        Manoeuvre stage (:class:`awdcli.sim.stage.Stage`).
    contact : int
        ``CONTACT_TERRA`` (tyre-soil model) or ``CONTACT_FRICTIONLESS`` (test contact).
    contact_k_Npm : array (4,), optional
        Spring rates of the frictionless contact [N/m] (default: the tyres' radial stiffness).
    vehicle_params : VehicleParams, optional
        Replaces the vehicle parameters built from the case (tests).

    Raises
    ------
    InputError
        For a configuration the physics packages reject.
    """
    v = case.vehicle
    try:
        veh = vehicle_params if vehicle_params is not None else vehicle_from_config(v)
        soil = soil_from_config(case.soil)
        tyre_f = tyre_from_config(v.tyre, "front")
        tyre_r = tyre_from_config(v.tyre, "rear")
        topt = options_from_config(None, mode_switch=v.tyre.soft_soil_mode == "switch",
                                   curved_contact=bool(v.tyre.curved_contact_correction),
                                   slip_sinkage_delta=float(v.tyre.slip_sinkage_delta))
        dt = build_drivetrain(v, case.layout, case.devices or None, case.fluids or None,
                              transfer_range=stage.transfer_range)
    except ValueError as exc:
        raise InputError(str(exc), field="case") from None
    ws = np.asarray(dt.wheel_state, dtype=np.int64)
    eng_state = int(dt.node_state(N_ENGINE))
    try:
        gb_state = int(dt.node_state(N_GB_IN))
    except IndexError:
        gb_state = -1
    lay = dt.layout
    driven = np.array(
        [1.0 if lay.front_driven else 0.0] * 2 + [1.0 if lay.rear_driven else 0.0] * 2, dtype=np.float64
    )
    b = v.brakes
    brake = np.array(
        [b.max_torque_front_axle_Nm / 2] * 2 + [b.max_torque_rear_axle_Nm / 2] * 2, dtype=np.float64
    )
    dims = v.dimensions
    hitch = np.array(
        [-(veh.b_m + float(dims.hitch_behind_rear_axle_m)), 0.0, float(dims.hitch_height_m - veh.cg_height_m)],
        dtype=np.float64,
    )
    if contact_k_Npm is None:
        contact_k_Npm = [v.tyre.radial_stiffness_front_N_per_m] * 2 + [v.tyre.radial_stiffness_rear_N_per_m] * 2
    P = SimParams(
        veh=veh,
        soil=soil,
        tyre_f=tyre_f,
        tyre_r=tyre_r,
        topt=topt,
        eng=dt.eng,
        clu=dt.clu,
        net=dt.net,
        dtp=dt.drv,
        units=dt.units,
        visco=dt.visco,
        drv=stage.driver,
        n_dt=int(dt.n_state),
        wheel_state=ws,
        engine_state=eng_state,
        gbin_state=gb_state,
        n_massive=int(dt.n_massive),
        brake_max_Nm=brake,
        driven=driven,
        grade=float(stage.grade_rad),
        camber=float(stage.camber_rad),
        hitch=hitch,
        axle_reaction=bool(v.suspension.axle_torque_reaction),
        contact=int(contact),
        contact_k=np.asarray(contact_k_Npm, dtype=np.float64),
        multipass_on=bool(topt.multipass) and contact == CONTACT_TERRA,
        stop_mode=int(stage.stop_mode),
        stop_slip=float(stage.stop_slip),
        stop_after=float(stage.stop_after_s),
        wk=np.empty(_W_DT + int(dt.n_state)),
    )
    spec, keep = channel_layout(dt)
    names = list(_CHASSIS_NAMES) + ["travel_m", "pid_integral_m", "pid_filter_mps", "load_capacity_N", "load_speed_filter_mps"] + list(dt.state_names)
    # initial state
    v0 = float(stage.initial_speed_mps)
    x = np.zeros(IX_DT + P.n_dt)
    x[:N_CHASSIS_STATE] = design_state(veh, v0)
    locked = not stage.launch and v0 > 0.0
    gear = int(stage.gear)
    r_d = 0.5 * (tyre_f.rolling_radius + tyre_r.rolling_radius)
    xdt = dt.initial_state(v0 / r_d, gear=gear, clutch_locked=locked)
    x[IX_DT:] = xdt
    x[IX_TRAVEL] = 0.0
    xd, ddd = initial_driver_state(stage.driver, gear, v0, 0.0, stage.launch, 0.0, LAUNCH_ENGAGE_S)
    x[IX_DRIVER:IX_DRIVER + N_DRIVER_STATE] = xd
    dd = np.zeros(N_DD)
    dd[: len(ddd)] = ddd
    dd[DD_CLUTCH_LOCKED] = 1.0 if locked else 0.0
    dd[DD_DT_GEAR] = float(gear)
    dd[DD_PREV_SLIP] = float(x[IX_DT + eng_state] - (x[IX_DT + gb_state] if gb_state >= 0 else 0.0))
    return Model(P=P, x0=x, dd0=dd, state_names=names, spec=spec, n_ch=len(spec.names), stage=stage,
                 drivetrain=dt, extra={"keep": keep, "contact": contact})
