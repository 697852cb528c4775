"""Build a :class:`Drivetrain` from the vehicle configuration and a layout.

``build_drivetrain(vehicle_cfg, layout, devices, fluids)`` returns the parameter tuples of the
compiled kernel (:func:`awdcli.drivetrain.kernel.derivs`), the state and channel names, the
indices of the wheel speeds in the state, an initial state for a vehicle speed, the mode
projection and the clutch switch functions (eq. 4.82-4.83).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from awdcli.drivetrain import kernel as K
from awdcli.drivetrain import modes
from awdcli.drivetrain.engine import ClutchParams, EngineParams
from awdcli.drivetrain.layout import LayoutSpec, normalise_layout
from awdcli.drivetrain.topology import (
    N_CENTRE, N_DIFF_F, N_DIFF_R, N_ENGINE, N_GB_IN, N_GB_OUT, N_NODES,
    N_PINION_F, N_PINION_R, N_SHAFTS, N_WHEEL, NODE_NAMES, SHAFT_NAMES, UNIT_POSITIONS,
    NetworkParams, build_network,
)
from awdcli.visco import unit as visco_unit
from awdcli.visco.unit import CHANNEL_NAMES as VISCO_CHANNELS

WHEELS = ("FL", "FR", "RL", "RR")
RPM = np.pi / 30.0


@dataclass(frozen=True)
class DrivetrainSpec:
    """Plain SI description of a driveline (what the builder reads from a vehicle file).

    Every inertia of appendix A.1.9 is here; :func:`lumped_inertias` places them on the
    network's bodies. Units are in the field names: speeds [rad/s], torques [N m], inertias
    [kg m^2], stiffness ``shaft_k`` [N m/rad], damping ``shaft_c`` and ``*_Nms`` [N m s/rad],
    ``shaft_offset`` (initial twist) and ``shaft_backlash`` (total free play) [rad], ratios and
    efficiencies [-]. The engine table gives the net full-load torque (eq. 4.78 with friction
    ``engine_friction_Nm + engine_friction_Nms * w``). ``governor_droop`` [-]: the combustion
    torque falls linearly to zero between the governed speed and (1 + droop) times it.
    ``idle_band_radps``: the idle governor opens the throttle fully this far below idle.
    ``brake_creep_radps``: stick band of the brakes (:func:`kernel.brake_torque`);
    ``loss_creep_radps``: speed below which mesh-loss torques fade linearly to zero (both keep
    the torques continuous at standstill; choose them above h T / J for the fixed step h).
    """

    engine_speed_radps: tuple
    engine_torque_Nm: tuple
    idle_speed_radps: float
    governed_speed_radps: float
    engine_inertia_kgm2: float
    engine_friction_Nm: float
    engine_friction_Nms: float
    clutch_clamp_force_N: float
    clutch_mu_kinetic: float
    clutch_mu_static: float
    clutch_surfaces: float
    clutch_r_inner_m: float
    clutch_r_outer_m: float
    clutch_damping_t_Nms: float
    clutch_inertia_kgm2: float
    gear_ratios: tuple
    gear_efficiencies: tuple
    gearbox_inertia_kgm2: float
    transfer_ratio: float
    transfer_efficiency: float
    axle_ratio_front: float
    axle_ratio_rear: float
    final_efficiency: float
    inertia_gb_to_centre_kgm2: float
    inertia_centre_kgm2: float
    inertia_front_prop_kgm2: float
    inertia_rear_prop_kgm2: float
    inertia_front_diff_kgm2: float
    inertia_rear_diff_kgm2: float
    inertia_axles_kgm2: tuple  # FL, FR, RL, RR
    wheel_inertia_kgm2: float
    shaft_k: tuple  # SHAFT_NAMES order [N m/rad]
    shaft_c: tuple  # [N m s/rad]
    shaft_offset: tuple  # [rad]
    shaft_backlash: tuple  # [rad]
    governor_droop: float = 0.02
    idle_band_radps: float = 20.0
    brake_creep_radps: float = 2.0
    loss_creep_radps: float = 2.0


def spec_from_vehicle(vehicle, transfer_range: str | None = None) -> DrivetrainSpec:
    """Read a :class:`DrivetrainSpec` from a validated ``VehicleConfig`` (SI fields).

    ``transfer_range`` ("high"/"low") overrides the range selected in the vehicle file.
    """
    e, c, g, t, a = vehicle.engine, vehicle.clutch, vehicle.gearbox, vehicle.transfer_case, vehicle.axle_differentials
    i = vehicle.inertias
    sh = [getattr(vehicle.shafts, n) for n in SHAFT_NAMES]
    rng = transfer_range or t.range
    tr = t.high_ratio if rng == "high" else t.low_ratio
    return DrivetrainSpec(
        engine_speed_radps=tuple(float(s) * RPM for s in e.torque_curve.speed_rpm),
        engine_torque_Nm=tuple(float(v) for v in e.torque_curve.torque_Nm),
        idle_speed_radps=float(e.idle_speed_rpm) * RPM,
        governed_speed_radps=float(e.governed_speed_rpm) * RPM,
        engine_inertia_kgm2=float(e.inertia_kgm2),
        engine_friction_Nm=float(e.friction_torque_Nm),
        engine_friction_Nms=float(e.friction_viscous_Nms_per_rad) + float(c.damping_engine_side_Nms_per_rad),
        clutch_clamp_force_N=float(c.clamp_force_N),
        clutch_mu_kinetic=float(c.kinetic_friction),
        clutch_mu_static=float(c.static_friction),
        clutch_surfaces=float(c.friction_surfaces),
        clutch_r_inner_m=float(c.inner_radius_m),
        clutch_r_outer_m=float(c.outer_radius_m),
        clutch_damping_t_Nms=float(c.damping_transmission_side_Nms_per_rad),
        clutch_inertia_kgm2=float(c.transmission_inertia_kgm2),
        gear_ratios=tuple(float(r) for r in g.ratios),
        gear_efficiencies=tuple(float(r) for r in g.efficiencies),
        gearbox_inertia_kgm2=float(g.inertia_kgm2),
        transfer_ratio=float(tr),
        transfer_efficiency=float(t.efficiency),
        axle_ratio_front=float(a.front_ratio),
        axle_ratio_rear=float(a.rear_ratio),
        final_efficiency=float(a.efficiency),
        inertia_gb_to_centre_kgm2=float(i.gb_to_centre_kgm2),
        inertia_centre_kgm2=float(i.centre_differential_kgm2),
        inertia_front_prop_kgm2=float(i.front_prop_kgm2),
        inertia_rear_prop_kgm2=float(i.rear_prop_kgm2),
        inertia_front_diff_kgm2=float(i.front_differential_kgm2),
        inertia_rear_diff_kgm2=float(i.rear_differential_kgm2),
        inertia_axles_kgm2=(float(i.axle_FL_kgm2), float(i.axle_FR_kgm2), float(i.axle_RL_kgm2), float(i.axle_RR_kgm2)),
        wheel_inertia_kgm2=float(vehicle.tyre.wheel_inertia_kgm2),
        shaft_k=tuple(float(s.stiffness_Nm_per_rad) for s in sh),
        shaft_c=tuple(float(s.damping_Nms_per_rad) for s in sh),
        shaft_offset=tuple(float(s.initial_offset_rad) for s in sh),
        shaft_backlash=tuple(float(s.backlash_rad) for s in sh),
    )


def lumped_inertias(spec: DrivetrainSpec) -> np.ndarray:
    """Body inertias of the network [kg m^2] with the small shaft inertias lumped.

    Axle shaft -> its wheel; propeller shaft -> its axle pinion; gearbox-to-centre shaft ->
    gearbox output; clutch output plate and gearbox inertia -> gearbox input. Differential
    inertias turn with their carriers; side gears and centre outputs are massless.
    """
    J = np.zeros(N_NODES)
    J[N_ENGINE] = spec.engine_inertia_kgm2
    J[N_GB_IN] = spec.gearbox_inertia_kgm2 + spec.clutch_inertia_kgm2
    J[N_GB_OUT] = spec.inertia_gb_to_centre_kgm2
    J[N_CENTRE] = spec.inertia_centre_kgm2
    J[N_PINION_F] = spec.inertia_front_prop_kgm2
    J[N_DIFF_F] = spec.inertia_front_diff_kgm2
    J[N_PINION_R] = spec.inertia_rear_prop_kgm2
    J[N_DIFF_R] = spec.inertia_rear_diff_kgm2
    for k in range(4):
        J[N_WHEEL[k]] = spec.wheel_inertia_kgm2 + spec.inertia_axles_kgm2[k]
    return J


def _channel_names() -> list[str]:
    names = [""] * K.N_CHANNELS
    fixed = {
        K.CH_ENGINE_SPEED_RPM: "engine_speed_rpm", K.CH_ENGINE_TORQUE: "engine_torque_Nm",
        K.CH_ENGINE_FRICTION: "engine_friction_torque_Nm", K.CH_CLUTCH_TORQUE: "clutch_torque_Nm",
        K.CH_CLUTCH_CAP_STATIC: "clutch_static_capacity_Nm",
        K.CH_CLUTCH_CAP_KINETIC: "clutch_kinetic_capacity_Nm", K.CH_CLUTCH_LOCKED: "clutch_locked",
        K.CH_CLUTCH_SLIP: "clutch_slip_speed_radps", K.CH_CLUTCH_MARGIN: "clutch_stick_margin_Nm",
        K.CH_GEARBOX_LOSS: "gearbox_loss_torque_Nm", K.CH_INPUT_POWER: "input_power_W",
        K.CH_LOSS_POWER: "driveline_loss_power_W", K.CH_STORED_ENERGY: "driveline_energy_J",
        K.CH_THROTTLE_EFF: "throttle_effective", K.CH_GEAR: "gear",
        K.CH_GB_OUT_SPEED: "gearbox_output_speed_radps", K.CH_CENTRE_SPEED: "centre_carrier_speed_radps",
        K.CH_ENGINE_NET_POWER: "engine_power_W", K.CH_BRAKE_POWER: "brake_power_W",
    }
    for k, v in fixed.items():
        names[k] = v
    for i, w in enumerate(WHEELS):
        names[K.CH_OMEGA + i] = f"omega_{w}_radps"
        names[K.CH_DRIVE_TORQUE + i] = f"drive_torque_{w}_Nm"
    for s, n in enumerate(SHAFT_NAMES):
        names[K.CH_SHAFT + s] = f"shaft_torque_{n}_Nm"
    for p, pos in enumerate(UNIT_POSITIONS):
        base = K.CH_UNIT + K.N_UNIT_CH * p
        names[base + K.UNIT_CH_TORQUE] = f"device_torque_{pos}_Nm"
        names[base + K.UNIT_CH_DW] = f"device_speed_difference_{pos}_radps"
        names[base + K.UNIT_CH_POWER] = f"device_power_{pos}_W"
        for k, vname in enumerate(VISCO_CHANNELS):
            names[base + K.UNIT_CH_VISCO + k] = _device_channel(vname, pos)
    return names


_SUFFIXES = ("_Nm", "_C", "_Pa", "_rad", "_N", "_W", "_K", "_radps")


def _device_channel(vname: str, pos: str) -> str:
    """``core_temp_C`` at ``centre`` -> ``device_core_temp_centre_C`` (interface naming)."""
    if vname == "torque_Nm":
        return f"device_unit_torque_{pos}_Nm"
    for suf in _SUFFIXES:
        if vname.endswith(suf):
            return f"device_{vname[: -len(suf)]}_{pos}{suf}"
    return f"device_{vname}_{pos}"


CHANNEL_NAMES = tuple(_channel_names())


@dataclass
class Drivetrain:
    """A built driveline: parameter tuples for :func:`kernel.derivs` plus bookkeeping.

    Attributes
    ----------
    layout : LayoutSpec
    eng, clu, net, drv, units : the kernel's parameter tuples
    n_gears : int, number of forward gears
    state_names : list of str, one per state entry
    wheel_state : (4,) int, index of each wheel's speed (FL, FR, RL, RR) in the state
    channel_names : tuple of str, names of the kernel's output channels (index = CH_*)
    unit_positions : tuple of str, positions that hold a torque unit
    """

    layout: LayoutSpec
    eng: EngineParams
    clu: ClutchParams
    net: NetworkParams
    drv: K.DriveParams
    units: K.CharacteristicUnits
    visco: tuple | None
    n_gears: int
    state_names: list = field(default_factory=list)
    wheel_state: np.ndarray = None
    channel_names: tuple = CHANNEL_NAMES
    unit_positions: tuple = ()
    unit_x0: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def n_state(self) -> int:
        return len(self.state_names)

    @property
    def n_massive(self) -> int:
        return int(self.net.massive_nodes.shape[0])

    def shaft_state(self, name: str) -> int:
        """Index of a shaft's twist in the state."""
        return self.n_massive + SHAFT_NAMES.index(name)

    def node_state(self, node: int) -> int:
        """Index of a massive body's speed in the state."""
        return int(np.nonzero(self.net.massive_nodes == node)[0][0])

    def derivs(self, x, throttle=0.0, clutch_cmd=1.0, gear=1, clutch_locked=True,
               brake_Nm=None, tyre_Nm=None):
        """Python wrapper of the kernel: returns (dx, channels) as new arrays."""
        self.check_gear(gear)
        dx = np.zeros(self.n_state)
        ch = np.zeros(K.N_CHANNELS)
        b = np.zeros(4) if brake_Nm is None else np.asarray(brake_Nm, dtype=float)
        tq = np.zeros(4) if tyre_Nm is None else np.asarray(tyre_Nm, dtype=float)
        K.derivs(np.asarray(x, dtype=float), float(throttle), float(clutch_cmd), int(gear),
                 bool(clutch_locked), b, tq, self.eng, self.clu, self.net, self.drv, self.units,
                 self.visco, dx, ch)
        return dx, ch

    def channels(self, x, **inputs) -> dict:
        """Named output channels for state x (see :meth:`derivs` for the inputs)."""
        _, ch = self.derivs(x, **inputs)
        return {n: float(v) for n, v in zip(self.channel_names, ch)}

    def check_gear(self, gear: int) -> None:
        if not 0 <= int(gear) <= self.n_gears:
            raise ValueError(f"gear must be 0 (neutral) .. {self.n_gears}, got {gear}")

    def body_speeds(self, x, gear: int, clutch_locked: bool) -> np.ndarray:
        """Speeds of every body implied by the massive coordinates of a mode [rad/s]."""
        m = 2 * int(gear) + int(bool(clutch_locked))
        nm = int(self.net.nqm[m])
        q = self.net.Pm[m, :nm, :] @ np.asarray(x, float)[: self.n_massive]
        return self.net.G[m, :, :nm] @ q

    def project(self, x, gear: int, clutch_locked: bool) -> np.ndarray:
        """Project the body speeds onto the constraints of a mode, conserving momentum.

        q = M^-1 G^T J w (the plastic-impact rule when a clutch sticks or a gear engages);
        twists and unit states are unchanged. Returns a new array.
        """
        self.check_gear(gear)
        x = np.array(x, dtype=float)
        modes.project_speeds(x, int(gear), bool(clutch_locked), self.net)
        return x

    def initial_state(self, wheel_speed_radps, gear: int = 1, clutch_locked: bool = True,
                      engine_speed_radps: float | None = None) -> np.ndarray:
        """State with all wheels at the given spin speed(s) [rad/s], shafts untwisted.

        The driveline speeds follow from the wheels through the constraints of the mode; an
        engine that is not coupled (clutch slipping or neutral) runs at ``engine_speed_radps``
        (default: idle).
        """
        self.check_gear(gear)
        ws = np.broadcast_to(np.asarray(wheel_speed_radps, dtype=float), (4,))
        m = 2 * int(gear) + int(bool(clutch_locked))
        nm = int(self.net.nqm[m])
        nq = nm + int(self.net.nq0[m])
        G = self.net.G[m, :, :nq]
        # wheels at the given speeds, every present shaft untwisting (w_a = w_b)
        rows = [1e3 * G[n] for n in N_WHEEL]
        rhs = [1e3 * v for v in ws]
        for s in range(N_SHAFTS):
            if self.net.shaft_present[s]:
                rows.append(G[self.net.shaft_a[s]] - G[self.net.shaft_b[s]])
                rhs.append(0.0)
        q, *_ = np.linalg.lstsq(np.array(rows), np.array(rhs), rcond=None)
        w = G @ q
        x = np.zeros(self.n_state)
        x[: self.n_massive] = w[self.net.massive_nodes]
        if not clutch_locked or gear == 0:
            e = self.eng.idle_speed_radps if engine_speed_radps is None else float(engine_speed_radps)
            x[self.node_state(N_ENGINE)] = e
            if clutch_locked:  # neutral with the clutch engaged: the gearbox input turns with it
                x[self.node_state(N_GB_IN)] = e
        # the initial offset of A.1.9 is the twist at the start (a preload)
        x[self.n_massive: self.n_massive + N_SHAFTS] = np.asarray(self.net.shaft_offset)
        x[self.n_massive + N_SHAFTS:] = self.unit_x0
        return x

    @property
    def kernel_args(self) -> tuple:
        """(eng, clu, net, drv, units, visco): the parameter arguments of the compiled kernel."""
        return (self.eng, self.clu, self.net, self.drv, self.units, self.visco)

    # clutch switch conditions (eq. 4.82-4.83)
    def clutch_slip_speed(self, x) -> float:
        """Engine minus gearbox input speed [rad/s]: the slip -> stick event crosses zero."""
        return float(modes.slip_speed(np.asarray(x, dtype=float), self.net))

    def clutch_stick_margin(self, x, throttle, clutch_cmd, gear, brake_Nm=None, tyre_Nm=None) -> float:
        """Static capacity minus |torque the stuck clutch would transmit| [N m] (eq. 4.83).

        Evaluated in the stuck mode at state x (projected onto it): >= 0 means the clutch can
        be (or stay) stuck; a sign change to negative is the stick -> slip event.
        """
        self.check_gear(gear)
        b = np.zeros(4) if brake_Nm is None else np.asarray(brake_Nm, dtype=float)
        tq = np.zeros(4) if tyre_Nm is None else np.asarray(tyre_Nm, dtype=float)
        return float(modes.clutch_margin(np.asarray(x, dtype=float), float(throttle), float(clutch_cmd),
                                         int(gear), b, tq, *self.kernel_args))

    def next_clutch_locked(self, x_prev, x, locked: bool, throttle, clutch_cmd, gear,
                           brake_Nm=None, tyre_Nm=None) -> bool:
        """Clutch mode after a step from x_prev to x (the fixed-step form of the events).

        Stuck stays stuck while the margin is >= 0; slipping sticks when the slip speed has
        crossed (or reached) zero and the margin of the stuck mode is >= 0.
        """
        self.check_gear(gear)
        b = np.zeros(4) if brake_Nm is None else np.asarray(brake_Nm, dtype=float)
        tq = np.zeros(4) if tyre_Nm is None else np.asarray(tyre_Nm, dtype=float)
        return bool(modes.next_clutch_locked(np.asarray(x_prev, dtype=float), np.asarray(x, dtype=float),
                                             bool(locked), float(throttle), float(clutch_cmd), int(gear),
                                             b, tq, *self.kernel_args))

    def update_unit_modes(self, x, channels) -> bool:
        """Switch the visco-lock units' discrete hump modes after an accepted step (in place).

        ``channels`` are the kernel channels at x (they hold each unit's speed difference).
        Returns True when a mode changed.
        """
        return bool(modes.update_unit_modes(x, np.asarray(channels, dtype=float), self.net,
                                            self.units, self.visco))


def unit_positions(layout: LayoutSpec) -> tuple:
    """Positions (centre, front, rear) at which the layout places a torque unit."""
    out = []
    for name, pos in zip(UNIT_POSITIONS, (layout.centre, layout.front, layout.rear)):
        if not pos.has_unit:
            continue
        if name == "centre" and layout.drive != "awd":
            continue
        if name == "front" and not layout.front_driven:
            continue
        if name == "rear" and not layout.rear_driven:
            continue
        out.append(name)
    return tuple(out)


def build_from_spec(spec: DrivetrainSpec, layout="O-O-O", unit_models=None, unit_params=None,
                    unit_temp_K: float = 293.15) -> Drivetrain:
    """Build a :class:`Drivetrain` from a :class:`DrivetrainSpec`.

    Parameters
    ----------
    spec : DrivetrainSpec
    layout : str, mapping or LayoutSpec
    unit_models : dict position -> (K [N m/(rad/s)^m], m [-]): torque units by their
        characteristic (eq. 6.11), for every position the layout places a unit at
    unit_params : dict position -> :class:`awdcli.visco.params.UnitParams`: full visco-lock
        units (used when ``unit_models`` is not given)
    unit_temp_K : initial core and housing temperature of the visco-lock units [K]
    """
    lay = normalise_layout(layout)
    ng = len(spec.gear_ratios)
    ratio = np.concatenate([[1.0], np.asarray(spec.gear_ratios, float)])
    eff = np.concatenate([[1.0], np.asarray(spec.gear_efficiencies, float)])
    net = build_network(lay, lumped_inertias(spec), spec.shaft_k, spec.shaft_c, spec.shaft_offset,
                        spec.shaft_backlash, ratio, eff, spec.transfer_ratio, spec.axle_ratio_front,
                        spec.axle_ratio_rear)
    net = net._replace(scratch=np.zeros(K.scratch_size(net.G.shape[2], net.unit_a.shape[0])))
    speed, torque = np.asarray(spec.engine_speed_radps, float), np.asarray(spec.engine_torque_Nm, float)
    if speed.ndim != 1 or speed.size < 1 or torque.shape != speed.shape or np.any(np.diff(speed) <= 0.0):
        raise ValueError("the engine's full-load table needs one torque per speed and strictly "
                         f"increasing speeds, got {speed.size} speeds and {torque.size} torques")
    eng = EngineParams(
        speed_radps=speed,
        torque_Nm=torque,
        idle_speed_radps=float(spec.idle_speed_radps), idle_band_radps=float(spec.idle_band_radps),
        governed_speed_radps=float(spec.governed_speed_radps),
        cutoff_speed_radps=float(spec.governed_speed_radps) * (1.0 + spec.governor_droop),
        friction_torque_Nm=float(spec.engine_friction_Nm), friction_coeff_Nms=float(spec.engine_friction_Nms),
        inertia_kgm2=float(spec.engine_inertia_kgm2),
    )
    clu = ClutchParams(
        clamp_force_N=spec.clutch_clamp_force_N, mu_kinetic=spec.clutch_mu_kinetic,
        mu_static=spec.clutch_mu_static, n_surfaces=float(spec.clutch_surfaces),
        r_inner_m=spec.clutch_r_inner_m, r_outer_m=spec.clutch_r_outer_m,
        transmission_damping_Nms=spec.clutch_damping_t_Nms,
    )
    positions = unit_positions(lay)
    nu = len(positions)
    visco = None
    n_unit_state = 0
    if unit_models is not None or nu == 0:
        models = unit_models or {}
        missing = [p for p in positions if p not in models]
        if missing:
            raise ValueError(f"layout needs a torque unit model at {', '.join(missing)}")
        Ks = np.array([float(models[p][0]) for p in positions])
        ms = np.array([float(models[p][1]) for p in positions])
    else:
        missing = [p for p in positions if not unit_params or p not in unit_params]
        if missing:
            raise ValueError(f"layout needs visco-lock unit parameters at {', '.join(missing)}")
        visco = tuple(unit_params[p] for p in positions)
        n_unit_state = visco_unit.N_UNIT_STATE
        Ks = np.zeros(nu)
        ms = np.ones(nu)
    units = K.CharacteristicUnits(K=Ks, m=ms,
                                  state_off=np.arange(nu, dtype=np.int64) * n_unit_state)
    drv = K.DriveParams(
        brake_creep_radps=float(spec.brake_creep_radps), transfer_eff=float(spec.transfer_efficiency),
        final_eff_front=float(spec.final_efficiency), final_eff_rear=float(spec.final_efficiency),
        loss_creep_radps=float(spec.loss_creep_radps), engagement_floor=1e-3,
        n_unit_state=n_unit_state,
    )
    names = [f"omega_{NODE_NAMES[n]}_radps" for n in net.massive_nodes]
    names += [f"twist_{s}_rad" for s in SHAFT_NAMES]
    unit_x0 = []
    if visco is not None:
        for p, up in zip(positions, visco):
            names += [f"unit_{p}_{v}" for v in ("core_K", "housing_K", "plate_position", "mode",
                                                  "work_J", "heat_out_J")][: n_unit_state]
            unit_x0.append(visco_unit.initial_state(up, float(unit_temp_K)))
    wheel_state = np.array([int(np.nonzero(net.massive_nodes == n)[0][0]) for n in N_WHEEL], dtype=np.int64)
    dt = Drivetrain(layout=lay, eng=eng, clu=clu, net=net, drv=drv, units=units, visco=visco,
                    n_gears=ng, state_names=names, wheel_state=wheel_state, unit_positions=positions,
                    unit_x0=np.concatenate(unit_x0) if unit_x0 else np.zeros(0))
    return dt


def _unit_params_from_config(vehicle_cfg, layout: LayoutSpec, devices, fluids, model):
    """UnitParams per position from the layout's or the vehicle's default device and fluid."""
    from awdcli.config import load_device, load_fluid
    from awdcli.visco.params import from_config

    out = {}
    for name in unit_positions(layout):
        pos = getattr(layout, name)
        dev = (devices or {}).get(name) or pos.device
        flu = (fluids or {}).get(name) or pos.fluid
        default = getattr(vehicle_cfg.default_devices, pos.unit_type)
        dev = dev if dev is not None else default.device
        flu = flu if flu is not None else default.fluid
        dev_cfg = load_device(dev) if isinstance(dev, str) else dev
        flu_cfg = load_fluid(flu) if isinstance(flu, str) else flu
        out[name] = from_config(dev_cfg, flu_cfg, model)
    return out


def build_drivetrain(vehicle_cfg, layout=None, devices=None, fluids=None, *,
                     transfer_range: str | None = None, unit_models=None,
                     unit_model_level="full", unit_temp_K: float = 293.15) -> Drivetrain:
    """Build the driveline of a vehicle for a layout.

    Parameters
    ----------
    vehicle_cfg : VehicleConfig (validated vehicle file)
    layout : layout code, structured mapping or configuration model (default ``O-O-O``)
    devices, fluids : dict position (centre/front/rear) -> device / fluid configuration or
        library reference of a visco-lock unit (default: the layout's, else the vehicle's
        ``default_devices`` for the unit type)
    transfer_range : "high" or "low" (default: the vehicle file's selection)
    unit_models : dict position -> (K, m) characteristic of eq. 6.11 instead of the full units
    unit_model_level : visco unit model level (newtonian, isothermal, adiabatic, full)
    unit_temp_K : initial unit temperature [K]
    """
    spec = spec_from_vehicle(vehicle_cfg, transfer_range)
    lay = normalise_layout(layout)
    unit_params = None
    if unit_models is None and unit_positions(lay):
        unit_params = _unit_params_from_config(vehicle_cfg, lay, devices, fluids, unit_model_level)
    return build_from_spec(spec, lay, unit_models, unit_params, unit_temp_K)
